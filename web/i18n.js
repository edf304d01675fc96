// @ts-check
// Every string the page shows, in English and Simplified Chinese: one entry {en, zh} per key.
// Static text carries data-i18n="key" (textContent), data-i18n-aria-label, data-i18n-title or
// data-i18n-placeholder; dynamic text calls t(key, {name: value}). The result card's and
// the options form's tables are in their own files; the capture tab's and the exercise
// panel's join when they load (addStrings).

import { RESULT_STRINGS } from './i18n-results.js';
import { OPTION_STRINGS } from './i18n-options.js';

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
  'tab.gyro': { en: '5 · Gyroscope and noise (whole IMU)', zh: '5 · 陀螺仪与噪声（整个 IMU）' },
  'tab.flight': { en: '6 · Compass in flight (flight logs)', zh: '6 · 飞行中的罗盘（飞行日志）' },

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
  'cal.from_log': {
    en: 'Values from {log} itself: PX4 calibrated its {topic} with these {prefix}*, and the fit undoes them (PX4\'s exact inverse). Change them only if the board used others.',
    zh: '数值来自 {log} 本身：PX4 用这些 {prefix}* 参数标定了其中的 {topic}，拟合前按 PX4 的精确逆运算撤销它们。只有飞控用了别的参数时才需修改。',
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
  'hint.mag_tab': { en: 'use tab 3, the magnetometer', zh: '请使用第 3 页：磁力计' },
  'hint.acc_tab': { en: 'use tab 1, the accelerometer', zh: '请使用第 1 页：加速度计' },
  'kind.acc': { en: 'accelerometer', zh: '加速度计' },
  'kind.mag': { en: 'magnetometer', zh: '磁力计' },
  'kind.points': { en: 'a set of points', zh: '点集' },
  'kind.attitude': { en: 'a slow-rotation recording', zh: '缓慢转动记录' },
  'kind.stream': { en: 'a continuous accelerometer recording', zh: '连续的加速度计记录' },
  'kind.mismatch': {
    en: 'This file looks like {kind} data; this tab expects {expected}. Check that you chose the right file.',
    zh: '这个文件看起来是{kind}数据，而本页需要{expected}数据。请确认文件是否选对。',
  },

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
  ...RESULT_STRINGS,
  ...OPTION_STRINGS,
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
 * @param {{en?: string, zh?: string, code?: string} | string | null | undefined} msg
 */
export function pick(msg) {
  if (msg == null) return '';
  if (typeof msg === 'string') return msg;
  const text = (current === 'zh' ? msg.zh : msg.en) || msg.en || msg.zh || '';
  const hint = msg.code ? PAGE_HINTS[msg.code] : undefined;
  if (!hint) return text;
  return current === 'zh' ? `${text}（${t(hint)}）` : `${text} (${t(hint)})`;
}

/**
 * What the page adds to a core message that asks for another sensor: the core names no
 * surface, so the page says which tab (as calib says which command).
 * @type {Record<string, string>}
 */
const PAGE_HINTS = {
  'check.acc_looks_like_mag': 'hint.mag_tab',
  'check.mag_looks_like_acc': 'hint.acc_tab',
};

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
