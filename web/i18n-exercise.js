// @ts-check
// The exercise panel's strings, in English and Simplified Chinese, merged into i18n.js's
// dictionary by exercise.js. A file of their own: the panel is loaded only with ?exercise=,
// so a first visit of the lab does not carry them.

export const EXERCISE_DICT = {
  'ex.h': { en: 'Exercise', zh: '练习' },
  'ex.loading': { en: 'Loading the exercise…', zh: '正在载入练习…' },
  'ex.student': { en: 'Student id', zh: '学号' },
  'ex.student_hint': {
    en: 'Your data are made from this id: use the one the course site knows you by.',
    zh: '你的数据由这个编号生成：请使用课程网站上的学号。',
  },
  'ex.start': { en: 'Open my data', zh: '打开我的数据' },
  'ex.hints': { en: 'Hints', zh: '提示' },
  'ex.data_h': { en: 'Your data', zh: '你的数据' },
  'ex.data_note': {
    en: 'Your own recording, made for your id: {bin} (the course logger’s format, read by px4_read_binary_file) and the CAL_* the board applied, {params}.',
    zh: '为你的学号生成的专属记录：{bin}（课程记录器格式，可用 px4_read_binary_file 读取）以及飞控当时应用的 CAL_* 参数 {params}。',
  },
  'ex.data_note_imu': {
    en: 'Your own session, made for your id: {bin}, raw readings at 100 Hz (time in s, the accelerometer in m/s², the gyroscope in rad/s), as tab 5 and calib fit gyro read them.',
    zh: '为你的学号生成的专属记录：{bin}，100 Hz 的原始读数（时间 s、加速度计 m/s²、陀螺仪 rad/s），第 5 个标签页和 calib fit gyro 都能读取。',
  },
  'ex.download_bin': { en: 'Download .{ext}', zh: '下载 .{ext}' },
  'ex.download_params': { en: 'Download .params', zh: '下载 .params' },
  'ex.load': { en: 'Load into the tab', zh: '载入到实验标签页' },
  'ex.loaded': { en: 'Loaded into the tab with its CAL values: {file}.', zh: '已连同 CAL 参数载入实验标签页：{file}。' },
  'ex.loaded_imu': { en: 'Loaded into tab 5: {file}.', zh: '已载入第 5 个标签页：{file}。' },
  'ex.course_file': {
    en: 'This exercise uses the course file {file}: choose it from the course’s data folder.',
    zh: '本练习使用课程文件 {file}：请从课程数据文件夹中选择它。',
  },
  'ex.answers_h': { en: 'Your answers', zh: '你的答案' },
  'ex.record': { en: 'at record {record}', zh: '第 {record} 条记录' },
  'ex.tolerance': { en: '± {tolerance}', zh: '± {tolerance}' },
  'ex.check': { en: 'Check', zh: '检查' },
  'ex.correct': { en: 'correct', zh: '正确' },
  'ex.wrong': { en: 'wrong', zh: '错误' },
  'ex.score': { en: '{score} of {total} correct.', zh: '{total} 个答案中 {score} 个正确。' },
  'ex.download_result': { en: 'Download the result (JSON)', zh: '下载结果（JSON）' },
  'ex.sent': { en: 'The result was sent to the course site ({origin}).', zh: '结果已发送到课程网站（{origin}）。' },
  'ex.not_sent': {
    en: 'This exercise names no course site, so the result is not sent anywhere: download it.',
    zh: '本练习没有指定课程网站，结果不会发送：请下载保存。',
  },
  'ex.bad_json': {
    en: 'The exercise file {url} is not valid JSON: {detail}',
    zh: '练习文件 {url} 不是有效的 JSON：{detail}',
  },
  'ex.fetch': {
    en: 'The exercise {url} could not be loaded ({detail}). Check the address; offline, an exercise opens only once it has been opened online.',
    zh: '无法载入练习 {url}（{detail}）。请检查地址；离线时只能打开以前在线打开过的练习。',
  },
  'ex.none': {
    en: 'The address names no exercise: add ?exercise= and a built-in id (acc-basic, acc-g, mag-design, gyro-basic) or the address of an exercise file.',
    zh: '地址中没有指定练习：请加上 ?exercise= 和内置练习编号（acc-basic、acc-g、mag-design、gyro-basic）或练习文件的地址。',
  },
  'ex.other_origin': {
    en: 'The exercise {url} is on another site: the lab reads exercises only from its own site. Put the JSON file beside the page.',
    zh: '练习 {url} 位于其他网站：实验页面只读取本网站上的练习。请把 JSON 文件放在页面旁边。',
  },
  // The student's own recording (exercise-recording.js).
  'ex.own_note': {
    en: 'This exercise grades your own recording: load the .bin the course logger wrote on your board (drop it here or choose it) and the .params QGroundControl saved from the same board. The recording is checked first: ten distinct poses, each still, every face covered, PX4’s calibration in the .params.',
    zh: '本练习评判你自己的记录：请载入课程记录器在你的飞控上写下的 .bin（拖到这里或选择文件），以及 QGroundControl 从同一块飞控保存的 .params。先检查记录本身：十个不同的姿态、每个都静止、六个面都有、.params 中有 PX4 的标定参数。',
  },
  'ex.own_bin': { en: 'Your recording (.bin):', zh: '你的记录（.bin）：' },
  'ex.own_params': { en: 'The board’s parameters (.params):', zh: '飞控参数（.params）：' },
  'ex.own_live': { en: 'Take the capture from tab 4', zh: '使用第 4 个标签页的采集' },
  'ex.own_no_capture': {
    en: 'Tab 4 holds no capture of this experiment’s sensor yet: capture it there (Connect), then take it here; the .params is still needed.',
    zh: '第 4 个标签页中还没有本实验传感器的采集：请先在那里采集（连接），再在这里使用；仍需要 .params 文件。',
  },
  'ex.own_files': { en: 'Loaded: {files}.', zh: '已载入：{files}。' },
  'ex.rule': { en: 'Rule', zh: '规则' },
  'ex.measured': { en: 'Measured', zh: '测量值' },
  'ex.limit': { en: 'Limit', zh: '限值' },
  'ex.rule_verdict': { en: 'Verdict', zh: '结论' },
  'ex.rule_pass': { en: 'passed', zh: '通过' },
  'ex.rule_fail': { en: 'failed', zh: '未通过' },
  'ex.own_accepted': { en: 'Recording accepted: {passed} of {total} rules passed.', zh: '记录合格：{total} 条规则全部通过（{passed}/{total}）。' },
  'ex.own_down': { en: 'Recording graded down: {passed} of {total} rules passed.', zh: '记录不合格：{total} 条规则中通过 {passed} 条。' },
  'ex.sha256': { en: 'SHA-256 of {file} (the result names the graded file by it):', zh: '{file} 的 SHA-256（结果以此标明所评判的文件）：' },
};
