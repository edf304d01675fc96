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
  'res.source_detected': { en: 'detected still periods', zh: '检测到的静止段' },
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
  'err.wasm': {
    en: 'The calibration module (web/pkg/imucal_wasm.js) could not be loaded: {detail}',
    zh: '无法载入标定模块（web/pkg/imucal_wasm.js）：{detail}',
  },
  'err.worker': {
    en: 'The background computation stopped unexpectedly ({detail}). It has been restarted; try again.',
    zh: '后台计算意外中止（{detail}），已重新启动，请重试。',
  },
  'err.read': { en: 'The file could not be read: {detail}', zh: '无法读取文件：{detail}' },
  'err.unknown': { en: 'Unexpected error: {detail}', zh: '意外错误：{detail}' },

  'tab.live': { en: '4 · Live capture', zh: '4 · 实时采集' },
  'live.h': { en: 'Connect Pixhawk (live capture)', zh: '连接 Pixhawk（实时采集）' },
  'live.note': {
    en: 'Plug the Pixhawk into this computer with USB and capture the course\'s data here, instead of flashing the logger model and pulling the SD card. When the capture is complete, it goes straight to tab 1 or tab 3.',
    zh: '用 USB 线把 Pixhawk 接到这台计算机，直接在这里采集课程数据，无需烧写记录模型、取出 SD 卡。采集完成后，数据直接送到第 1 页或第 3 页。',
  },
  'live.unsupported': {
    en: 'This browser has no Web Serial, so it cannot talk to a Pixhawk over USB (Firefox and Safari do not offer it). Use Chrome, Edge or Opera on a computer, or take the file route: record with the course\'s logger model, copy e_acc1_A.bin or e3_m_A.bin from the SD card, and drop it on tab 1 or tab 3.',
    zh: '此浏览器不支持 Web Serial，无法通过 USB 与 Pixhawk 通信（Firefox 和 Safari 不提供该功能）。请在计算机上使用 Chrome、Edge 或 Opera，或者走文件途径：用课程的记录模型记录数据，从 SD 卡复制 e_acc1_A.bin 或 e3_m_A.bin，再拖到第 1 页或第 3 页。',
  },
  'live.insecure': {
    en: 'Web Serial works only on pages served over https or from localhost; this page was opened otherwise. Open it from https:// or http://localhost, or take the file route: drop the SD card\'s e_acc1_A.bin or e3_m_A.bin on tab 1 or tab 3.',
    zh: 'Web Serial 只能在通过 https 或 localhost 打开的页面中使用，而本页不是。请通过 https:// 或 http://localhost 打开，或者走文件途径：把 SD 卡上的 e_acc1_A.bin 或 e3_m_A.bin 拖到第 1 页或第 3 页。',
  },
  'live.sensor': { en: 'What to capture', zh: '采集内容' },
  'live.sensor_acc': { en: 'Accelerometer: the 10 poses of experiment 1', zh: '加速度计：实验 1 的 10 个姿态' },
  'live.sensor_mag': { en: 'Magnetometer: 40 samples on each of the 6 faces (experiment 3)', zh: '磁力计：6 个面各 40 个采样（实验 3）' },
  'live.connect': { en: 'Connect Pixhawk', zh: '连接 Pixhawk' },
  'live.disconnect': { en: 'Disconnect', zh: '断开连接' },
  'live.any': { en: 'List every serial device, not only autopilots', zh: '列出所有串口设备，而不只是飞控' },
  'live.sound': { en: 'Beep on each capture', zh: '每次采集时发出提示音' },
  'live.link_h': { en: 'Link and stream', zh: '连接与数据流' },
  'live.stream_help': {
    en: 'The page asks for HIGHRES_IMU at 250 Hz and sends a ground-station HEARTBEAT once a second. PX4 has already applied its CAL_* parameters to HIGHRES_IMU; SCALED_IMU\'s magnetometer is uncalibrated.',
    zh: '页面请求 250 Hz 的 HIGHRES_IMU，并每秒发送一次地面站 HEARTBEAT。PX4 已对 HIGHRES_IMU 应用了 CAL_* 参数；SCALED_IMU 中的磁力计数据未经标定。',
  },
  'live.stream_none': { en: 'No IMU stream yet.', zh: '尚未收到 IMU 数据流。' },
  'live.stream_uses': { en: 'Using {name}.', zh: '正在使用 {name}。' },
  'live.stream_calibrated': {
    en: 'PX4 has already calibrated it, so the CAL fields of tab 1 (CAL_ACC0_*) or tab 3 (CAL_MAG0_*) must hold the board\'s CAL_* values (QGroundControl → Parameters, or a .params file): the page undoes them before the fit.',
    zh: 'PX4 已对其做过标定，因此第 1 页（CAL_ACC0_*）或第 3 页（CAL_MAG0_*）的 CAL 参数必须填入飞控上的 CAL_* 值（QGroundControl → 参数，或 .params 文件），页面在拟合前先撤销它们。',
  },
  'live.stream_mag_uncal': {
    en: 'Its magnetometer is uncalibrated: the CAL_MAG0_* fields of tab 3 should be the identity (OFF 0, SCALE 1, ODIAG 0). The accelerometer is calibrated: tab 1 needs the board\'s CAL_ACC0_* values.',
    zh: '其中的磁力计数据未经标定：第 3 页的 CAL_MAG0_* 应为单位变换（OFF 为 0，SCALE 为 1，ODIAG 为 0）。加速度计数据已标定：第 1 页需要填入飞控的 CAL_ACC0_* 值。',
  },
  'live.stream_raw': {
    en: 'These are raw sensor counts, not m/s² or gauss: the fit needs HIGHRES_IMU or SCALED_IMU. Check that the autopilot accepts the stream request (MAVLink on USB).',
    zh: '这些是传感器原始计数，不是 m/s² 或高斯：拟合需要 HIGHRES_IMU 或 SCALED_IMU。请检查飞控是否接受数据流请求（USB 上的 MAVLink）。',
  },
  'live.device': { en: 'Device', zh: '设备' },
  'live.device_other': { en: 'serial device', zh: '串口设备' },
  'live.link_state': { en: 'Link', zh: '连接状态' },
  'live.state_connected': { en: 'connected', zh: '已连接' },
  'live.state_closed': { en: 'not connected', zh: '未连接' },
  'live.autopilot': { en: 'Autopilot', zh: '飞控' },
  'live.autopilot_id': { en: 'system {sys}, component {comp}', zh: '系统 {sys}，组件 {comp}' },
  'live.none_yet': { en: 'not heard yet', zh: '尚未收到' },
  'live.rate': { en: 'IMU message rate', zh: 'IMU 消息速率' },
  'live.bytes': { en: 'Bytes received', zh: '已接收字节' },
  'live.frames': { en: 'Good MAVLink frames', zh: '有效 MAVLink 帧' },
  'live.crc': { en: 'CRC errors', zh: 'CRC 错误' },
  'live.dropped': { en: 'Bytes skipped', zh: '跳过的字节' },
  'live.samples': { en: 'IMU samples', zh: 'IMU 采样数' },
  'live.messages': { en: 'Messages', zh: '消息' },
  'live.connected_ap': { en: 'Connected: the autopilot answers (system {sys}, component {comp}).', zh: '已连接：飞控已应答（系统 {sys}，组件 {comp}）。' },
  'live.connected': { en: 'Connected. Waiting for the autopilot…', zh: '已连接，正在等待飞控…' },
  'live.no_data': {
    en: 'Nothing has arrived from the port. Is this the Pixhawk\'s own USB port (not a telemetry radio)? Is another program, such as QGroundControl, using it? Unplug and replug the board, then connect again.',
    zh: '串口没有收到任何数据。这是 Pixhawk 自身的 USB 口（而不是数传电台）吗？是否有其他程序（例如 QGroundControl）占用了它？请重新插拔飞控后再次连接。',
  },
  'live.no_port': {
    en: 'No port was chosen. If the Pixhawk is not in the list, tick "List every serial device" and try again.',
    zh: '没有选择串口。如果列表中没有 Pixhawk，请勾选“列出所有串口设备”后重试。',
  },
  'live.no_port_any': { en: 'No port was chosen. Check the USB cable and try again.', zh: '没有选择串口。请检查 USB 线后重试。' },
  'live.choose_failed': { en: 'The port chooser could not open: {detail}', zh: '无法打开串口选择框：{detail}' },
  'live.open_failed': {
    en: 'The port could not be opened ({detail}). Close QGroundControl or any other program using it, then try again.',
    zh: '无法打开串口（{detail}）。请关闭 QGroundControl 或其他占用该串口的程序后重试。',
  },
  'live.lost': {
    en: 'The Pixhawk was disconnected {detail}. Nothing is lost: the {n} points captured so far are kept. Plug it in and connect again to continue, or download what you have.',
    zh: 'Pixhawk 已断开连接 {detail}。数据没有丢失：已采集的 {n} 个点都已保存。重新插上并连接即可继续，或者下载已有的数据。',
  },
  'live.disconnected': { en: 'Disconnected. The capture ({n} points) is kept.', zh: '已断开连接。采集的数据（{n} 个点）已保存。' },
  'live.save_failed': {
    en: 'The browser refused to store the capture (private window or full storage). It is still here until you close the page: download it to keep it.',
    zh: '浏览器拒绝保存采集数据（隐私窗口或存储空间已满）。关闭页面前数据仍在：请下载保存。',
  },
  'live.resume_busy': { en: 'Disconnect first, then resume the kept capture.', zh: '请先断开连接，再恢复保存的采集。' },
  'live.replay_failed': { en: 'The kept capture could not be replayed: {detail}', zh: '无法重放保存的采集：{detail}' },
  'live.resumed': {
    en: 'Resumed: {n} points from {kb} KB received. Connect the Pixhawk to go on.',
    zh: '已恢复：从已接收的 {kb} KB 数据中得到 {n} 个点。连接 Pixhawk 即可继续。',
  },
  'live.resumed_done': { en: 'Resumed: the capture is complete ({n} points).', zh: '已恢复：采集已完成（{n} 个点）。' },
  'live.poses_h': { en: 'The 10 poses', zh: '10 个姿态' },
  'live.faces_h': { en: 'The 6 faces', zh: '6 个面' },
  'live.idle': { en: 'Choose what to capture, then connect the Pixhawk.', zh: '选择采集内容，然后连接 Pixhawk。' },
  'live.idle_files': { en: 'Live capture is not available in this browser: use the file route.', zh: '此浏览器无法实时采集：请走文件途径。' },
  'live.idle_resume': { en: 'Connect the Pixhawk to go on.', zh: '连接 Pixhawk 即可继续。' },
  'live.waiting_stream': { en: 'Waiting for the IMU stream…', zh: '正在等待 IMU 数据流…' },
  'live.moving': { en: 'Put the board in one of the poses below and hold it still.', zh: '把飞控放成下面的某个姿态，并保持静止。' },
  'live.settling': { en: 'Still… {p} %', zh: '静止中… {p} %' },
  'live.averaging': { en: 'Averaging ({n} samples)… keep still.', zh: '正在求平均（{n} 个采样）… 请保持静止。' },
  'live.awaiting_move': { en: 'Turn the board to the next pose.', zh: '请把飞控转到下一个姿态。' },
  'live.guide_mag': {
    en: 'Turn the board slowly on each face in turn; each bar fills as samples are accepted.',
    zh: '依次让飞控的每个面朝上并缓慢转动；随着采样被接受，对应的进度条逐渐填满。',
  },
  'live.done': { en: 'The capture is complete.', zh: '采集已完成。' },
  'live.captured': { en: 'Point {n} of {total} captured.', zh: '已采集第 {n} 个点（共 {total} 个）。' },
  'live.rejected_close': {
    en: 'Not kept: this pose is too close to point {k}. Choose another pose.',
    zh: '未保留：这个姿态与第 {k} 个点太接近，请换一个姿态。',
  },
  'live.rejected_steady': { en: 'Not kept: the board was not steady. Hold it still.', zh: '未保留：飞控不够稳定，请保持静止。' },
  'live.face_full': { en: 'Face {face} is complete.', zh: '{face} 面已采满。' },
  'live.sent_acc': { en: 'Sent to tab 1.', zh: '已送到第 1 页。' },
  'live.sent_mag': { en: 'Sent to tab 3.', zh: '已送到第 3 页。' },
  'live.redo': { en: 'Point {n} dropped: put the board in that pose again.', zh: '已删除第 {n} 个点：请重新摆放该姿态。' },
  'live.redo_btn': { en: 'Redo', zh: '重做' },
  'live.redo_aria': { en: 'Redo point {n} ({pose})', zh: '重做第 {n} 个点（{pose}）' },
  'live.other_pose': { en: 'Point {n}, not one of the pictured poses', zh: '第 {n} 个点，不属于图示姿态' },
  'live.count_acc': { en: '{n} of {total} points', zh: '{n} / {total} 个点' },
  'live.count_mag': { en: '{n} of {total} samples', zh: '{n} / {total} 个采样' },
  'live.coverage': { en: 'Coverage', zh: '覆盖范围' },
  'live.coverage_acc': { en: '{k} of 6 axis directions reached, {tilted} tilted poses.', zh: '已覆盖 6 个轴向中的 {k} 个，倾斜姿态 {tilted} 个。' },
  'live.coverage_mag': { en: '{k} of 6 faces complete.', zh: '6 个面中已完成 {k} 个。' },
  'live.covered': { en: 'covered', zh: '已覆盖' },
  'live.not_covered': { en: 'not yet', zh: '尚未覆盖' },
  'live.sphere_title': { en: 'Live view (units of g)', zh: '实时视图（以 g 为单位）' },
  'live.sphere_alt': {
    en: 'The live reading and the captured points in 3D, in units of g; drag or use the arrow keys to rotate',
    zh: '实时读数与已采集点的三维视图（以 g 为单位）；拖动或用方向键旋转',
  },
  'live.sphere_live': { en: 'live reading', zh: '实时读数' },
  'live.sphere_points': { en: 'captured points', zh: '已采集的点' },
  'live.sphere_mag': { en: 'accepted samples (÷ mean norm)', zh: '已接受的采样（÷ 平均模长）' },
  'live.actions': { en: 'Capture', zh: '采集' },
  'live.send': { en: 'Send to the calibration tab now', zh: '立即送到标定页' },
  'live.download_bin': { en: 'Download .bin', zh: '下载 .bin' },
  'live.download_csv': { en: 'Download .csv', zh: '下载 .csv' },
  'live.new': { en: 'Start a new capture', zh: '开始新的采集' },
  'live.offers_h': { en: 'An unfinished capture was kept', zh: '保存有未完成的采集' },
  'live.offers_h_done': { en: 'Earlier captures', zh: '之前的采集' },
  'live.offer_acc': { en: 'accelerometer, {n} points', zh: '加速度计，{n} 个点' },
  'live.offer_mag': { en: 'magnetometer, {n} samples', zh: '磁力计，{n} 个采样' },
  'live.offer_unfinished': { en: 'unfinished', zh: '未完成' },
  'live.offer_done': { en: 'complete', zh: '已完成' },
  'live.offer_delivered': { en: 'sent to its tab', zh: '已送到标定页' },
  'live.resume': { en: 'Resume', zh: '恢复' },
  'live.discard': { en: 'Discard', zh: '删除' },
  'pose.0': { en: 'level, top up', zh: '水平放置，正面朝上' },
  'pose.1': { en: 'on its right side', zh: '右侧朝下' },
  'pose.2': { en: 'nose up', zh: '机头朝上' },
  'pose.3': { en: 'on its left side', zh: '左侧朝下' },
  'pose.4': { en: 'nose down', zh: '机头朝下' },
  'pose.5': { en: 'upside down', zh: '倒置（正面朝下）' },
  'pose.6': { en: 'tilted 37°, left side up', zh: '倾斜 37°，左侧抬起' },
  'pose.7': { en: 'tilted 37°, nose up', zh: '倾斜 37°，机头抬起' },
  'pose.8': { en: 'tilted 37°, nose down', zh: '倾斜 37°，机头压低' },
  'pose.9': { en: 'tilted 37°, right side up', zh: '倾斜 37°，右侧抬起' },
  'face.+x': { en: 'nose up', zh: '机头朝上' },
  'face.-x': { en: 'nose down', zh: '机头朝下' },
  'face.+y': { en: 'right side up', zh: '右侧朝上' },
  'face.-y': { en: 'left side up', zh: '左侧朝上' },
  'face.+z': { en: 'upside down', zh: '倒置' },
  'face.-z': { en: 'level, top up', zh: '水平，正面朝上' },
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

/** The text of `key` in the current language, with {name} placeholders filled from `vars`. */
export function t(key, vars) {
  const entry = dict[key];
  let s = entry ? entry[current] ?? entry.en : key;
  if (vars) s = s.replace(/\{(\w+)\}/g, (m, k) => (k in vars ? String(vars[k]) : m));
  return s;
}

/** Picks the current language from a bilingual message {en, zh} (as the core reports them). */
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

/** Applies the dictionary to every data-i18n* element under `root`. */
export function translate(root = document) {
  for (const el of root.querySelectorAll('[data-i18n]')) el.textContent = t(el.dataset.i18n);
  for (const el of root.querySelectorAll('[data-i18n-aria-label]')) el.setAttribute('aria-label', t(el.dataset.i18nAriaLabel));
  for (const el of root.querySelectorAll('[data-i18n-title]')) el.title = t(el.dataset.i18nTitle);
  for (const el of root.querySelectorAll('[data-i18n-placeholder]')) el.placeholder = t(el.dataset.i18nPlaceholder);
}
