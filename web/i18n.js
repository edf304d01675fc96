// @ts-check
// Every string the page shows, in English and Simplified Chinese: one entry {en, zh} per key.
// Static text carries data-i18n="key" (textContent), data-i18n-aria-label, data-i18n-title or
// data-i18n-placeholder; dynamic text calls t(key, {name: value}).

export const dict = {
  'app.title': { en: 'IMU calibration lab', zh: 'IMU 标定实验' },
  'app.subtitle': {
    en: 'Lecture 7 · sensor calibration experiment: Levenberg–Marquardt fit of h = T K (x + b)',
    zh: '第 7 讲 · 传感器标定实验：用 Levenberg–Marquardt 方法拟合 h = T K (x + b)',
  },
  'app.footer': {
    en: 'Runs entirely in your browser: the files you load never leave this computer.',
    zh: '全部计算在浏览器中完成：载入的文件不会离开这台计算机。',
  },
  'ui.skip': { en: 'Skip to content', zh: '跳到正文' },
  'ui.lang_hint': { en: 'Switch the page language', zh: '切换页面语言' },
  'ui.large': { en: 'Large type', zh: '大字号' },
  'ui.tabs': { en: 'Experiments', zh: '实验' },
  'ui.cancel': { en: 'Cancel', zh: '取消' },
  'tab.acc': { en: '1 · Accelerometer (basic)', zh: '1 · 加速度计标定（基础实验）' },
  'tab.g': { en: '2 · g comparison and attitude (analysis)', zh: '2 · g 值对比与姿态（分析实验）' },
  'tab.mag': { en: '3 · Magnetometer (design)', zh: '3 · 磁力计标定（设计实验）' },

  'file.drop': { en: 'Drop a log here or choose a file', zh: '把日志文件拖到这里，或选择文件' },
  'file.loaded': { en: 'Loaded:', zh: '已载入：' },
  'file.sample': { en: 'Load a simulated sample', zh: '载入仿真示例' },
  'file.sample_name': { en: 'simulated sample', zh: '仿真示例' },
  'file.reading': { en: 'Reading the file…', zh: '正在读取文件…' },
  'file.too_big': {
    en: 'The file is larger than {mb} MB; it is used now but not kept for the next visit.',
    zh: '文件大于 {mb} MB：本次可以使用，但不会保存到下次访问。',
  },
  'acc.file_h': { en: 'Accelerometer log', zh: '加速度计日志' },
  'acc.file_hint': { en: 'e_acc1_A.bin (binary logger), .mat or CSV', zh: 'e_acc1_A.bin（二进制日志）、.mat 或 CSV' },
  'acc.cal_h': { en: 'PX4 calibration stored in the log (CAL_ACC0_*)', zh: '日志中已应用的 PX4 标定参数（CAL_ACC0_*）' },
  'acc.cal_note': {
    en: 'The log holds data PX4 already calibrated. Enter the CAL parameters the board used, so the page can undo them before the fit.',
    zh: '日志里的数据已经过 PX4 标定。请填入飞控当时使用的 CAL 参数，页面先撤销这次标定再拟合。',
  },
  'acc.g': { en: 'Local gravity g', zh: '当地重力加速度 g' },
  'acc.series_h': { en: 'Raw time series and feature points', zh: '原始时间序列与特征点' },
  'acc.points_h': { en: 'Feature points found', zh: '找到的特征点' },
  'cal.from_sample': { en: 'Values from the simulated sample {file} (the CAL_* its board applied).', zh: '数值来自模拟样本 {file}（其飞控所用的 CAL_* 参数）。' },
  'cal.from_params': { en: 'Values from {file}.', zh: '数值来自 {file}。' },
  'cal.from_typed': { en: 'Values typed by you.', zh: '数值由你手动填写。' },
  'cal.other_log': {
    en: 'They were set for {other}: check that they are the values the board used for {log}.',
    zh: '这些数值是为 {other} 设置的：请确认它们就是记录 {log} 时飞控使用的值。',
  },
  'cal.board_values': {
    en: '{log} was captured from {stream}, which PX4 had already calibrated: these must be the {prefix}* values the board used.',
    zh: '{log} 采集自 {stream}，PX4 已对其做过标定：这些必须是飞控当时使用的 {prefix}* 参数值。',
  },
  'cal.none': {
    en: 'No {prefix}* values are known for {log}: the fit assumes PX4 applied none (OFF 0, SCALE 1). Enter the board\'s values, or load its .params file.',
    zh: '{log} 没有已知的 {prefix}* 参数：拟合按 PX4 未做标定处理（OFF 为 0，SCALE 为 1）。请填入飞控上的参数值，或载入其 .params 文件。',
  },
  'cal.none_calibrated': {
    en: '{log} was captured from {stream}, which PX4 had already calibrated, and the board\'s {prefix}* values are not known: until you enter them (QGroundControl → Parameters) the fit below is of PX4\'s calibrated data, not of the raw sensor.',
    zh: '{log} 采集自 {stream}，PX4 已对其做过标定，但飞控的 {prefix}* 参数未知：在你填入这些参数（QGroundControl → 参数）之前，下面拟合的是 PX4 标定后的数据，而不是原始传感器数据。',
  },
  'params.routed': {
    en: '{file} is a binary log ({format}), not a .params file: it was loaded as the log instead.',
    zh: '{file} 是二进制日志（{format}），不是 .params 文件：已改为作为日志载入。',
  },
  'params.drop': { en: 'Fill from a QGroundControl .params file', zh: '从 QGroundControl 的 .params 文件填入' },
  'params.filled': { en: 'Filled {n} fields from {file}.', zh: '已从 {file} 填入 {n} 个参数。' },
  'params.none': {
    en: 'No {prefix}* parameter in {file}. Export the parameters from QGroundControl (Parameters → Tools → Save to file).',
    zh: '{file} 中没有 {prefix}* 参数。请在 QGroundControl 中导出参数（参数 → 工具 → 保存到文件）。',
  },

  'hdr.format': { en: 'Format', zh: '格式' },
  'hdr.fields': { en: 'Fields', zh: '字段数' },
  'hdr.type': { en: 'Value type', zh: '数据类型' },
  'hdr.records': { en: 'Records', zh: '记录数' },
  'hdr.clock': { en: 'Board clock', zh: '飞控时钟' },
  'hdr.timestamps': { en: 'Timestamps', zh: '时间戳' },
  'hdr.variable': { en: 'Variable', zh: '变量' },
  'hdr.logged': { en: 'Logged feature points', zh: '日志记录的特征点' },
  'hdr.kind': { en: 'Looks like', zh: '看起来是' },
  'hdr.role': { en: 'Fields {fields}', zh: '字段 {fields}' },
  'hdr.fields_used': { en: 'Used', zh: '使用' },
  'role.accelerometer': { en: 'accelerometer', zh: '加速度计' },
  'role.magnetometer': { en: 'magnetometer', zh: '磁力计' },
  'role.gyroscope': { en: 'gyroscope', zh: '陀螺仪' },
  'role.counts': { en: 'raw counts', zh: '原始计数' },
  'role.logged_points': { en: 'logged feature points', zh: '记录的特征点' },
  'role.time': { en: 'time', zh: '时间' },
  'role.constant': { en: 'constant', zh: '常数' },
  'role.other': { en: 'other', zh: '其他' },
  'opt.fields': { en: 'Fields fitted', zh: '拟合的字段' },
  'opt.points_fields': { en: 'Feature points in fields', zh: '特征点所在字段' },
  'opt.fields_auto': { en: "from the fields' roles", zh: '按字段的类型自动选择' },
  'opt.fields_help': {
    en: 'The file panel says what each field looks like and why; choose here when it guessed wrong.',
    zh: '文件面板会说明每个字段看起来是什么以及原因；判断有误时在此选择。',
  },
  'hdr.yes': { en: 'yes', zh: '有' },
  'hdr.no': { en: 'no', zh: '无' },
  'kind.acc': { en: 'accelerometer', zh: '加速度计' },
  'kind.mag': { en: 'magnetometer', zh: '磁力计' },
  'kind.points': { en: 'a set of points', zh: '点集' },
  'kind.attitude': { en: 'a slow-rotation recording', zh: '缓慢转动记录' },
  'kind.stream': { en: 'a continuous accelerometer recording', zh: '连续的加速度计记录' },
  'kind.mismatch': {
    en: 'This file looks like {kind} data; this tab expects {expected}. Check that you chose the right file.',
    zh: '这个文件看起来是{kind}数据，而本页需要{expected}数据。请确认文件是否选对。',
  },

  'res.h': { en: 'Calibration result', zh: '标定结果' },
  'res.h_mag': { en: 'Calibration result (normalised: target 1)', zh: '标定结果（归一化：目标为 1）' },
  'res.stale': {
    en: 'Stale: this is the last good result; the current input could not be fitted.',
    zh: '已过期：这是上一次成功的结果，当前输入无法拟合。',
  },
  'res.none': { en: 'No result yet: load a log.', zh: '尚无结果：请载入日志。' },
  'res.K': { en: 'Scale factor K', zh: '刻度因子 K' },
  'res.b': { en: 'Bias b', zh: '零偏 b' },
  'res.b_gauss': { en: 'Bias b in gauss (× mean norm)', zh: '零偏 b（高斯，乘以平均模长）' },
  'res.matrix': { en: 'Matrix T K', zh: '矩阵 T K' },
  'res.misalign': { en: 'Misalignment angles', zh: '失准角' },
  'res.axis': { en: 'axis', zh: '轴' },
  'res.value': { en: 'value', zh: '数值' },
  'res.sigma': { en: 'σ', zh: 'σ（标准差）' },
  'res.unit': { en: 'unit', zh: '单位' },
  'res.param': { en: 'parameter', zh: '参数' },
  'res.params_h': { en: 'All parameters with σ', zh: '全部参数及其 σ' },
  'res.cost_before': { en: 'Cost before', zh: '标定前代价函数' },
  'res.cost_after': { en: 'Cost after', zh: '标定后代价函数' },
  'res.cost_px4': { en: 'Cost with PX4\'s own calibration', zh: 'PX4 自带标定的代价函数' },
  'res.rms_before': { en: 'RMS residual before', zh: '标定前残差均方根' },
  'res.rms_after': { en: 'RMS residual after', zh: '标定后残差均方根' },
  'res.iterations': { en: 'Iterations', zh: '迭代次数' },
  'res.termination': { en: 'Termination', zh: '终止原因' },
  'res.points': { en: 'Points fitted', zh: '参与拟合的点数' },
  'res.source': { en: 'Points from', zh: '点的来源' },
  'res.source_logged': { en: 'the logger\'s feature points', zh: '日志记录的特征点' },
  'res.source_detect': { en: 'detected still periods', zh: '检测到的静止段' },
  'res.source_as_is': { en: 'every sample', zh: '全部采样' },
  'res.mean_norm': { en: 'Mean norm (normalisation)', zh: '平均模长（归一化因子）' },
  'res.unident_h': { en: 'Unidentifiable parameters', zh: '不可辨识的参数' },
  'res.unident_none': { en: 'none: every parameter is determined by these points', zh: '无：这些点能确定全部参数' },
  'res.warnings_h': { en: 'Warnings', zh: '警告' },
  'res.truth_h': { en: 'Simulated sample: true values beside the fitted ones', zh: '仿真示例：真值与拟合值对照' },
  'res.truth': { en: 'true', zh: '真值' },
  'res.fitted': { en: 'fitted', zh: '拟合值' },
  'res.verdict': { en: 'Verdict', zh: '结论' },
  'verdict.pass': { en: 'pass', zh: '通过' },
  'verdict.warn': { en: 'usable, read the warnings', zh: '可用，请阅读警告' },
  'verdict.fail': { en: 'do not use', zh: '不可使用' },
  'term.gradient_small': { en: 'gradient below its tolerance (a stationary point)', zh: '梯度小于容差（驻点）' },
  'term.step_small': { en: 'step below its tolerance (parameters stopped moving)', zh: '步长小于容差（参数不再变化）' },
  'term.cost_small': { en: 'cost small enough', zh: '代价函数足够小' },
  'term.rounding_limit': { en: 'no further decrease possible in double precision (converged)', zh: '在双精度下代价已无法再减小（已收敛）' },
  'term.max_iterations': { en: 'maximum number of iterations reached', zh: '达到最大迭代次数' },
  'term.not_finite': { en: 'cost not finite at the start: check the inputs', zh: '初值处代价函数不是有限值：请检查输入' },
  'term.cancelled': { en: 'cancelled', zh: '已取消' },
  'res.truth_mag_note': {
    en: 'Magnetometer: the fit is normalised, so the fitted K is shown × (true field / mean norm) and b in gauss.',
    zh: '磁力计：拟合经过归一化，因此拟合的 K 乘以（真实磁场 / 平均模长）显示，b 以高斯为单位。',
  },
  'res.running': { en: 'Fitting…', zh: '正在拟合…' },
  'res.iter_progress': { en: 'Iteration {i} · cost {cost} · λ {lambda}', zh: '第 {i} 次迭代 · 代价函数 {cost} · λ {lambda}' },
  'res.done': { en: 'Done in {ms} ms.', zh: '完成，用时 {ms} 毫秒。' },
  'res.cancelled': { en: 'Cancelled. The last good result is kept.', zh: '已取消，保留上一次成功的结果。' },
  'res.normalised': { en: 'normalised', zh: '归一化' },
  'res.before': { en: 'before', zh: '标定前' },
  'res.after': { en: 'after', zh: '标定后' },

  'g.h': { en: 'The same points fitted with g = 9.8 and g = 1', zh: '同一组点分别取 g = 9.8 和 g = 1 拟合' },
  'g.note': {
    en: 'Scaling g by α scales K by α and leaves b unchanged: the two columns differ only by the factor 9.8 in K. The points come from the accelerometer log of tab 1 and its CAL fields.',
    zh: 'g 放大 α 倍，K 也放大 α 倍，b 不变：两列只在 K 上相差 9.8 倍。这些点来自第 1 页的加速度计日志及其 CAL 参数。',
  },
  'g.source': { en: 'Points from:', zh: '点的来源：' },
  'g.quantity': { en: 'quantity', zh: '量' },
  'g.ratio': { en: 'ratio K(g = 9.8) / K(g = 1)', zh: '比值 K(g = 9.8) / K(g = 1)' },
  'g.diff': { en: 'difference', zh: '差值' },
  'att.h': { en: 'Attitude from a slow rotation: pitch and roll with both calibrations', zh: '缓慢转动时的姿态：两种标定下的俯仰角与滚转角' },
  'att.file_hint': {
    en: 'accdata.mat or a .bin recorded while the board is rotated slowly; without one, the log of tab 1 is used',
    zh: 'accdata.mat 或缓慢转动飞控时记录的 .bin；未载入时使用第 1 页的日志',
  },
  'att.note': {
    en: 'pitch = asin(a_x / ‖a‖), roll = −asin(a_y / (‖a‖ cos pitch)), with a = K (x + b) as fitted. The course\'s attitude script applies Ka (acc − ba), the opposite sign of b to its own fit; this page applies what it fitted.',
    zh: '俯仰角 = asin(a_x / ‖a‖)，滚转角 = −asin(a_y / (‖a‖ cos 俯仰角))，其中 a = K (x + b) 与拟合一致。课程的姿态脚本使用 Ka (acc − ba)，零偏符号与其拟合模型相反；本页使用拟合时的模型。',
  },
  'att.diff': {
    en: 'Largest difference between the two calibrations: pitch {p}°, roll {r}° over {n} records: the curves coincide.',
    zh: '两种标定的最大差值：俯仰角 {p}°，滚转角 {r}°（共 {n} 条记录）：曲线重合。',
  },
  'att.diff_big': {
    en: 'Largest difference between the two calibrations: pitch {p}°, roll {r}° over {n} records.',
    zh: '两种标定的最大差值：俯仰角 {p}°，滚转角 {r}°（共 {n} 条记录）。',
  },
  'att.using_acc': { en: '(no attitude file: using the log of tab 1)', zh: '（未载入姿态文件：使用第 1 页的日志）' },

  'mag.file_h': { en: 'Magnetometer log', zh: '磁力计日志' },
  'mag.file_hint': { en: 'e3_m_A.bin (binary logger), MagRaw.mat or CSV', zh: 'e3_m_A.bin（二进制日志）、MagRaw.mat 或 CSV' },
  'mag.cal_h': { en: 'PX4 calibration stored in the log (CAL_MAG0_*)', zh: '日志中已应用的 PX4 标定参数（CAL_MAG0_*）' },
  'mag.cal_note': {
    en: 'PX4 applies S (raw − OFF) with S symmetric: SCALE on the diagonal, ODIAG off it. Enter what the board used.',
    zh: 'PX4 的校正为 S (raw − OFF)，S 为对称矩阵：对角线为 SCALE，非对角线为 ODIAG。请填入飞控当时使用的值。',
  },
  'mag.series_h': { en: 'Raw magnetometer samples', zh: '磁力计原始采样' },

  'opt.h': { en: 'Fit options (all experiments)', zh: '拟合选项（适用于全部实验）' },
  'opt.undo': { en: 'Undo PX4\'s calibration', zh: '撤销 PX4 标定的方式' },
  'opt.undo_course': { en: 'Course convention: (x + OFF) ⊘ SCALE', zh: '课程约定：(x + OFF) ⊘ SCALE' },
  'opt.undo_px4': {
    en: 'Exact PX4 inverse: x ⊘ SCALE + OFF (S⁻¹ x + OFF for the magnetometer)',
    zh: 'PX4 的精确逆变换：x ⊘ SCALE + OFF（磁力计为 S⁻¹ x + OFF）',
  },
  'opt.undo_help': {
    en: 'The course scripts use the first; it matches AccRaw.mat exactly. The two differ in the fourth decimal of b.',
    zh: '课程脚本使用第一种，与 AccRaw.mat 完全一致。两种方式得到的零偏在小数点后第四位不同。',
  },
  'opt.model': { en: 'Error model', zh: '误差模型' },
  'opt.model_diag': { en: 'diag: K diagonal, T = I (the course)', zh: 'diag：K 为对角阵，T = I（课程模型）' },
  'opt.model_seed': { en: 'seed: T = I + [ω]×, K diagonal', zh: 'seed：T = I + [ω]×，K 为对角阵' },
  'opt.model_sym': { en: 'sym: symmetric 3×3 matrix (PX4\'s SCALE + ODIAG)', zh: 'sym：对称 3×3 矩阵（PX4 的 SCALE + ODIAG）' },
  'opt.model_help': {
    en: 'A norm cost cannot see a rotation: the seed model\'s three angles are unidentifiable. The symmetric matrix is what the cost can identify.',
    zh: '以模长为代价函数看不到旋转：seed 模型的三个失准角不可辨识。代价函数能辨识的是对称矩阵。',
  },
  'opt.start': { en: 'Starting point', zh: '初值' },
  'opt.start_given': { en: 'given: K = I, b = 0 or the initial p below', zh: '给定：K = I、b = 0，或下方的初始 p' },
  'opt.start_closed': { en: 'closed form: linear least-squares ellipsoid', zh: '闭式解：线性最小二乘椭球' },
  'opt.start_help': {
    en: 'The closed-form start lets LM converge in a few iterations even from poor initial values.',
    zh: '闭式解初值能让 LM 在几次迭代内收敛，即使给定初值很差。',
  },
  'opt.points': { en: 'Points to fit', zh: '参与拟合的点' },
  'opt.points_auto': { en: 'auto', zh: '自动' },
  'opt.points_logged': { en: 'logged feature points (rows 4–6)', zh: '日志记录的特征点（第 4–6 行）' },
  'opt.points_detect': { en: 'detect still periods', zh: '检测静止段' },
  'opt.points_as_is': { en: 'every sample as it is', zh: '全部采样' },
  'opt.points_help': {
    en: 'auto: the logger\'s feature points when the log has them, otherwise every sample.',
    zh: '自动：日志含特征点时使用特征点，否则使用全部采样。',
  },
  'opt.jacobian': { en: 'Jacobian', zh: '雅可比矩阵' },
  'opt.jac_analytic': { en: 'analytic', zh: '解析' },
  'opt.jac_fd': { en: 'finite difference (step dp)', zh: '有限差分（步长 dp）' },
  'opt.init': { en: 'Initial p (comma-separated, empty = default)', zh: '初始 p（逗号分隔，留空为默认）' },
  'opt.pmin': { en: 'Lower bounds p_min (empty = none)', zh: '下界 p_min（留空为无）' },
  'opt.pmax': { en: 'Upper bounds p_max (empty = none)', zh: '上界 p_max（留空为无）' },
  'opt.dp': { en: 'dp: relative finite-difference step', zh: 'dp：有限差分的相对步长' },
  'opt.dp_help': { en: 'As in the course\'s LMFnlsq: negative means relative to |p|.', zh: '与课程的 LMFnlsq 相同：负数表示相对于 |p|。' },
  'opt.maxit': { en: 'Maximum iterations', zh: '最大迭代次数' },
  'opt.tolg': { en: 'Tolerance on the gradient', zh: '梯度容差' },
  'opt.tols': { en: 'Tolerance on the step', zh: '步长容差' },
  'opt.tol_help': {
    en: 'LM stops when the gradient or the step falls below its tolerance, or after the maximum number of iterations.',
    zh: '梯度或步长小于容差，或达到最大迭代次数时，LM 停止。',
  },

  'export.h': { en: 'Export', zh: '导出' },
  'export.csv': { en: 'CSV (residuals)', zh: 'CSV（残差）' },
  'export.png': { en: 'Save PNG', zh: '保存 PNG' },
  'export.none': { en: 'Nothing to export yet: run a fit first.', zh: '暂无可导出的内容：请先完成拟合。' },
  'export.stale': {
    en: 'The result on the page is stale; fix the input so the fit runs again, then export.',
    zh: '页面上的结果已过期；请先修正输入使拟合重新运行，再导出。',
  },

  'plot.series_alt': { en: 'Raw accelerometer time series with the feature points marked', zh: '加速度计原始时间序列，并标出特征点' },
  'plot.series_alt_mag': { en: 'Raw magnetometer samples', zh: '磁力计原始采样' },
  'plot.resid_alt': { en: 'Residual per point before and after calibration', zh: '标定前后每个点的残差' },
  'plot.resid_mag_alt': { en: 'Residual per point: raw, PX4\'s calibration and after LM', zh: '每个点的残差：原始、PX4 自带标定与 LM 标定' },
  'plot.index_alt': { en: 'Cost function per iteration, log scale', zh: '每次迭代的代价函数（对数坐标）' },
  'plot.sphere_alt': {
    en: 'Samples before and after calibration on the unit sphere; drag or use the arrow keys to rotate',
    zh: '标定前后的采样与单位球；拖动或用方向键旋转',
  },
  'plot.sphere_hint': { en: 'Drag, or focus and use the arrow keys, to rotate.', zh: '拖动鼠标，或选中后用方向键旋转。' },
  'plot.att_alt': { en: 'Pitch and roll for g = 9.8 and g = 1', zh: 'g = 9.8 与 g = 1 时的俯仰角和滚转角' },
  'plot.series_title': { en: 'Raw time series', zh: '原始时间序列' },
  'plot.series_title_mag': { en: 'Magnetometer samples', zh: '磁力计采样' },
  'plot.record': { en: 'record index', zh: '记录序号' },
  'plot.sample': { en: 'sample index', zh: '采样序号' },
  'plot.acc_y': { en: 'acceleration (m/s²)', zh: '加速度 (m/s²)' },
  'plot.mag_y': { en: 'magnetic field (gauss)', zh: '磁场 (高斯)' },
  'plot.resid_title': { en: 'Residual per point', zh: '每个点的残差' },
  'plot.point': { en: 'point', zh: '点序号' },
  'plot.resid_y_acc': { en: '‖h‖ − g (m/s²)', zh: '‖h‖ − g (m/s²)' },
  'plot.resid_y_mag': { en: '‖h‖ − 1 (normalised)', zh: '‖h‖ − 1（归一化）' },
  'plot.before': { en: 'before calibration', zh: '标定前' },
  'plot.raw': { en: 'raw (PX4 undone)', zh: '原始（已撤销 PX4 标定）' },
  'plot.after': { en: 'after LM', zh: 'LM 标定后' },
  'plot.px4': { en: 'PX4 calibration', zh: 'PX4 自带标定' },
  'plot.index_title': { en: 'Cost function per iteration', zh: '每次迭代的代价函数' },
  'plot.iteration': { en: 'iteration', zh: '迭代次数' },
  'plot.cost': { en: 'cost (log scale)', zh: '代价函数（对数坐标）' },
  'plot.sphere_title': { en: 'Samples on the unit sphere', zh: '单位球上的采样' },
  'plot.att_title': { en: 'Pitch and roll', zh: '俯仰角与滚转角' },
  'plot.angle': { en: 'angle (°)', zh: '角度 (°)' },
  'plot.pitch98': { en: 'pitch, g = 9.8', zh: '俯仰角，g = 9.8' },
  'plot.roll98': { en: 'roll, g = 9.8', zh: '滚转角，g = 9.8' },
  'plot.pitch1': { en: 'pitch, g = 1', zh: '俯仰角，g = 1' },
  'plot.roll1': { en: 'roll, g = 1', zh: '滚转角，g = 1' },

  'err.number': {
    en: '{field} is not a number ("{value}"). Type a decimal number such as -0.006.',
    zh: '{field} 不是数字（“{value}”）。请输入小数，例如 -0.006。',
  },
  'err.positive': { en: '{field} must be greater than zero.', zh: '{field} 必须大于零。' },
  'err.list': {
    en: '{field} must be numbers separated by commas, e.g. 1, 1, 1, 0, 0, 0.',
    zh: '{field} 必须是用逗号分隔的数字，例如 1, 1, 1, 0, 0, 0。',
  },
  'err.integer': { en: '{field} must be a whole number of at least 1.', zh: '{field} 必须是不小于 1 的整数。' },
  'err.live_offline': {
    en: 'The capture tab is not on this computer yet: open it once while online, and it works offline from then on.',
    zh: '采集页面尚未保存在这台计算机上：请在联网时打开一次，之后即可离线使用。',
  },
  'err.live_module': {
    en: 'The capture tab could not be loaded: {detail}',
    zh: '无法载入采集页面：{detail}',
  },
  'err.wasm': {
    en: 'The calibration module (web/pkg/imucal_wasm.js) could not be loaded: {detail}',
    zh: '无法载入标定模块（web/pkg/imucal_wasm.js）：{detail}',
  },
  'err.worker': {
    en: 'The background computation stopped unexpectedly ({detail}). It has been restarted; try again.',
    zh: '后台计算意外中止（{detail}），已重新启动，请重试。',
  },
  'err.unknown': { en: 'Unexpected error: {detail}', zh: '意外错误：{detail}' },

  'tab.live': { en: '4 · Live capture', zh: '4 · 实时采集' },
  'cal.from_board': { en: 'Values from the board: the CAL_* it applied while {log} was captured.', zh: '数值来自飞控：采集 {log} 时它所用的 CAL_* 参数。' },
  // PX4 ULog and ArduPilot DataFlash files: the topic read and the log's parameters, in the file panel.
  'hdr.topic': { en: 'Flight-log topic', zh: '飞行日志主题' },
  'hdr.ulog_params': { en: 'Parameters in the log', zh: '日志中的参数' },
};

let current = 'en';

/** The page language, 'en' or 'zh'. */
export function lang() {
  return current;
}

export function setLang(l) {
  current = l === 'zh' ? 'zh' : 'en';
  document.documentElement.lang = current === 'zh' ? 'zh-CN' : 'en';
}

/** Chooses the language: ?lang= first, then the saved choice, then the browser's languages. */
export function initialLang(saved) {
  const q = new URLSearchParams(location.search).get('lang');
  if (q === 'zh' || q === 'en') return q;
  if (saved === 'zh' || saved === 'en') return saved;
  const langs = navigator.languages && navigator.languages.length ? navigator.languages : [navigator.language || 'en'];
  return langs.some((l) => /^zh\b/i.test(l)) ? 'zh' : 'en';
}

/** Adds the strings of a part of the page loaded later (the capture tab's, web/i18n-live.js). */
export function addStrings(more) {
  Object.assign(dict, more);
}

/** The text of `key` in the current language, with {name} placeholders filled from `vars`. */
export function t(key, vars) {
  const entry = dict[key];
  let s = entry ? entry[current] ?? entry.en : key;
  if (vars) s = s.replace(/\{(\w+)\}/g, (m, k) => (k in vars ? String(vars[k]) : m));
  return s;
}

/**
 * Picks the current language from a bilingual message {en, zh} (as the core reports them).
 * @param {{en?: string, zh?: string} | string | null | undefined} msg
 */
export function pick(msg) {
  if (msg == null) return '';
  if (typeof msg === 'string') return msg;
  return (current === 'zh' ? msg.zh : msg.en) || msg.en || msg.zh || '';
}

/** A bilingual message {en, zh} from a dictionary key, to be stored and re-rendered later. */
export function both(key, vars) {
  const saved = current;
  current = 'en';
  const en = t(key, vars);
  current = 'zh';
  const zh = t(key, vars);
  current = saved;
  return { en, zh };
}

/**
 * Applies the dictionary to every data-i18n* element under `root`.
 * @param {ParentNode} [root]
 */
export function translate(root = document) {
  for (const el of /** @type {NodeListOf<HTMLElement>} */ (root.querySelectorAll('[data-i18n]'))) el.textContent = t(el.dataset.i18n);
  for (const el of /** @type {NodeListOf<HTMLElement>} */ (root.querySelectorAll('[data-i18n-aria-label]'))) el.setAttribute('aria-label', t(el.dataset.i18nAriaLabel));
  for (const el of /** @type {NodeListOf<HTMLElement>} */ (root.querySelectorAll('[data-i18n-title]'))) el.title = t(el.dataset.i18nTitle);
  for (const el of /** @type {NodeListOf<HTMLInputElement>} */ (root.querySelectorAll('[data-i18n-placeholder]'))) el.placeholder = t(el.dataset.i18nPlaceholder);
}
