// @ts-check
// The strings of the fit options form: part of i18n.js's one dictionary.

export const OPTION_STRINGS = {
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
  'opt.model_tri': { en: 'tri: T upper-triangular, K diagonal (imu_tk)', zh: 'tri：T 为上三角阵，K 为对角阵（imu_tk）' },
  'opt.model_help': {
    en: 'A norm cost cannot see a rotation: the seed model\'s three angles are unidentifiable. What the cost can identify is the ellipsoid: a symmetric matrix (sym), or the same as an upper-triangular T times a diagonal K (tri).',
    zh: '以模长为代价函数看不到旋转：seed 模型的三个失准角不可辨识。代价函数能辨识的是椭球：对称矩阵（sym），或等价的上三角 T 乘以对角 K（tri）。',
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
};
