// @ts-check
// The teacher view's strings (teach.js, ?teach=), in English and Simplified Chinese, merged
// into i18n.js's dictionary when the view loads.

export const TEACH_DICT = {
  'teach.h': { en: 'The class: {title}', zh: '全班结果：{title}' },
  'teach.loading': { en: 'Loading the exercise…', zh: '正在载入练习…' },
  'teach.drop': {
    en: 'The class’s answers: the answers file (student,K_x,…) or the result files the students downloaded (JSON). They stay in this browser.',
    zh: '全班的答案：答案文件（student,K_x,…）或学生下载的结果文件（JSON）。文件不会离开本浏览器。',
  },
  'teach.course_file': {
    en: 'This exercise uses the course file {file}: choose it first.',
    zh: '本练习使用课程文件 {file}：请先选择该文件。',
  },
  'teach.progress': { en: 'Grading: {done} of {total} students…', zh: '正在评分：{total} 名学生中已完成 {done} 名…' },
  'teach.graded': { en: '{n} students graded in {ms} ms.', zh: '已评分 {n} 名学生，用时 {ms} 毫秒。' },
  'teach.summary': {
    en: '{n} students · mean score {mean} of {total} · {copies} flagged as copies',
    zh: '{n} 名学生 · 平均分 {mean}（满分 {total}）· {copies} 名疑似抄袭',
  },
  'teach.scores_h': { en: 'Scores', zh: '得分分布' },
  'teach.quantities_h': { en: 'Per quantity', zh: '各物理量' },
  'teach.copies_h': { en: 'Copies', zh: '疑似抄袭' },
  'teach.copy_rule': {
    en: 'A copy: at least half the answers (and two) fit another student’s data or equal their answers, and more of them than fit the student’s own data.',
    zh: '疑似抄袭：至少一半（且至少两个）答案与另一位学生的数据或答案相符，且多于与自己数据相符的答案。',
  },
  'teach.copy': {
    en: '{student} (row {row}): {matches} answers fit {of} (row {of_row}), {own} their own data',
    zh: '{student}（第 {row} 行）：{matches} 个答案与 {of}（第 {of_row} 行）相符，与自己的数据相符的有 {own} 个',
  },
  'teach.copy_cell': { en: '{matches} fit {of}', zh: '{matches} 个与 {of} 相符' },
  'teach.no_copies': {
    en: 'No student’s answers fit another student’s data or answers better than their own.',
    zh: '没有学生的答案与他人的数据或答案的吻合程度高于与自己数据的吻合程度。',
  },
  'teach.students_h': { en: 'Students', zh: '学生' },
  'teach.filter': { en: 'Filter', zh: '筛选' },
  'teach.filter_hint': { en: 'student id, or a mistake (sign, g_one…)', zh: '学号，或错误名称（sign、g_one…）' },
  'teach.copies_only': { en: 'copies only', zh: '只看疑似抄袭' },
  'teach.shown': { en: '{shown} of {n} shown', zh: '显示 {n} 名中的 {shown} 名' },
  'teach.page': { en: 'students {from}–{to} of {count} (page {page} of {pages})', zh: '第 {from}–{to} 名，共 {count} 名（第 {page} / {pages} 页）' },
  'teach.prev': { en: '‹ Previous', zh: '‹ 上一页' },
  'teach.next': { en: 'Next ›', zh: '下一页 ›' },
  'teach.row': { en: 'row', zh: '行' },
  'teach.student': { en: 'student', zh: '学号' },
  'teach.score': { en: 'score', zh: '得分' },
  'teach.copy_col': { en: 'copy', zh: '抄袭' },
  'teach.quantity': { en: 'quantity', zh: '物理量' },
  'teach.right': { en: 'right', zh: '正确' },
  'teach.wrong': { en: 'wrong', zh: '错误' },
  'teach.unanswered': { en: 'no answer', zh: '未作答' },
  'teach.mistakes': { en: 'named mistakes', zh: '已识别的错误' },
  'teach.downloads_h': { en: 'Grades for the course platform', zh: '课程平台的成绩文件' },
  'teach.moodle': { en: 'Moodle CSV', zh: 'Moodle CSV' },
  'teach.canvas': { en: 'Canvas CSV', zh: 'Canvas CSV' },
  'teach.json': { en: 'Full report (JSON)', zh: '完整报告（JSON）' },
  'teach.bad_json': { en: '{file} is not valid JSON: {detail}', zh: '{file} 不是有效的 JSON：{detail}' },
  'teach.sort': { en: 'Sort by {column}', zh: '按{column}排序' },
};
