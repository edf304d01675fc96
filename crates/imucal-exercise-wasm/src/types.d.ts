// imucal-exercise-wasm's types, generated from the Rust types by ts-rs: do not edit.
// UPDATE_TYPES=1 cargo test -p imucal-exercise-wasm types writes it again.

/**
 * Which input a message is about, so a surface shows it next to that input rather than
 * guessing from the code.
 */
export type About = "file" | "calibration" | "options" | "fit" | "link" | "exercise";

/**
 * How the measured value is held against the limit.
 */
export type Bound = "at_least" | "at_most" | "exactly";

/**
 * A known mistake, recognised when the answer equals what that mistake gives.
 */
export type Cause = "sign" | "swapped" | "g_one" | "g_nine" | "gauss" | "not_undone" | "course_sign" | "radians" | "degrees" | "acc_not_calibrated" | "exercise";

/**
 * The class's results: what `calib exercise grade --json` prints, the report's page and
 * the teacher's view show.
 */
export type ClassReport = { exercise: string, 
/**
 * The quantities asked, in the exercise's order.
 */
quantities: Array<string>, 
/**
 * The number of quantities (the highest score).
 */
total: number, students: Array<StudentReport>, 
/**
 * `histogram[s]`: how many students scored `s`, for `s` from 0 to `total`.
 */
histogram: Array<number>, 
/**
 * The mean score.
 */
mean: number, per_quantity: Array<QuantitySummary>, 
/**
 * The flagged students' names, in the answers' order.
 */
copies: Array<string>, };

/**
 * Why a student is flagged as a copy.
 */
export type Copy = { 
/**
 * The student whose data or answers theirs fit.
 */
of: string, 
/**
 * That student's row.
 */
of_row: number, 
/**
 * How many of the answers fit the other student's data or answers.
 */
matches: number, 
/**
 * How many fit the student's own data (the score).
 */
own: number, };

/**
 * Where a student's data come from.
 */
export type DataSource = { "source": "simulator" } | { "source": "course", file: string, cal: { [key in string]: number }, } | { "source": "recording" };

/**
 * An exercise: what the page shows, what the student answers, how it is checked.
 */
export type Exercise = { id: string, title: Text, statement: Text, experiment: Experiment, data: DataSource, 
/**
 * How PX4's calibration is undone for the lab's own fit: the course's convention unless
 * the exercise says `"px4"`.
 */
undo: Undo, quantities: Array<Quantity>, hints: Array<Text>, 
/**
 * The exercise's own mistakes, checked after the built-in ones.
 */
mistakes: Array<Mistake>, 
/**
 * The embedding course site's origin (`https://course.example.edu`) the page sends the
 * result to with `postMessage`; none: the result is only shown and downloadable.
 */
origin: string | null, };

/**
 * The exercise as read, the student's data, and the verdicts on their answers.
 */
export type ExerciseResult = { exercise: Exercise, data: StudentRecording | null, grade: Grade | null, };

/**
 * The lab's values for a student's data, and what each known mistake gives instead; in
 * JSON as the teacher's view moves it between its workers.
 */
export type Expected = { 
/**
 * The right answers, by quantity name.
 */
values: { [key in string]: number }, 
/**
 * Per mistake, the answers it gives (the same names).
 */
mistakes: Array<[Cause, { [key in string]: number }]>, 
/**
 * Per mistake of the exercise's own (by its id), the answers it gives.
 */
declared: Array<[string, { [key in string]: number }]>, };

/**
 * The experiment of the lecture an exercise belongs to.
 */
export type Experiment = "acc-basic" | "acc-g" | "mag-design" | "gyro-basic";

/**
 * One rule's finding on the recording.
 */
export type Finding = { 
/**
 * 1, 2, … in the order of the module docs.
 */
number: number, rule: Rule, 
/**
 * The rule in both languages.
 */
name: Text, passed: boolean, 
/**
 * What was measured, in `unit` (`None`: nothing to measure, e.g. no points).
 */
measured: number | null, bound: Bound, limit: number, 
/**
 * `""` (a count), `"m/s²"`, `"°"` or `"gauss"`.
 */
unit: string, 
/**
 * What the finding says: the measurement, and for a failure what to do.
 */
note: Note, };

/**
 * A student's verdicts and score.
 */
export type Grade = { exercise: string, student: string, 
/**
 * Answers within tolerance.
 */
score: number, 
/**
 * Quantities asked.
 */
total: number, answers: Array<Verdict>, };

/**
 * `ω = T K (x + b)` for a gyroscope.
 */
export type GyroModel = { 
/**
 * `T` (`transform[row][col]`), unit diagonal.
 */
transform: [[number, number, number], [number, number, number], [number, number, number]], scale: [number, number, number], 
/**
 * `b` in the rates' unit.
 */
bias: [number, number, number], };

/**
 * What a session is simulated with: the accelerometer's `h = T K (x + b)` (the `tri`
 * model: `K` diagonal, `b` in m/s², imu_tk's misalignments `(mis_yz, mis_zy, mis_zx)`) and
 * the gyroscope's `ω = T K (x + b)` (rad/s).
 */
export type ImuSimTruth = { acc_scale: [number, number, number], acc_bias: [number, number, number], acc_misalignment: [number, number, number], gyro: GyroModel, };

/**
 * A mistake the exercise names besides the built-in ones: the one its class keeps making.
 */
export type Mistake = { 
/**
 * Its name in the verdicts and the class's counts (letters, digits, `_`).
 */
id: string, 
/**
 * What the student reads after the answer given.
 */
text: Text, rule: MistakeRule, 
/**
 * The quantities it concerns (every one asked when the file names none).
 */
quantities: Array<string>, };

/**
 * How often a named mistake was made on one quantity.
 */
export type MistakeCount = { cause: Cause, 
/**
 * The exercise's own mistake's id (`cause` is `exercise`).
 */
mistake: string | null, count: number, };

/**
 * How an exercise's own mistake computes the answers it gives from the student's data.
 */
export type MistakeRule = { "g": number } | { "undo": Undo | null } | { "factor": number };

/**
 * A message in both languages with its stable code and the values it quotes, as plain
 * data for reports, JSON and the page (which cannot call [`Bilingual`] methods on a value
 * they receive).
 */
export type Note = { 
/**
 * Stable code, e.g. `"mwlog.truncated_record"`.
 */
code: string, 
/**
 * The input the message is about.
 */
about: About, 
/**
 * English.
 */
en: string, 
/**
 * Simplified Chinese.
 */
zh: string, 
/**
 * The values the sentence quotes, by name (`{"points": 5, "params": 6}`).
 */
params: { [key in string]: Value }, };

/**
 * One quantity to answer.
 */
export type Quantity = { 
/**
 * One of the experiment's [`Experiment::quantities`]; the answer form's input name.
 */
name: string, 
/**
 * Largest accepted |answer − the lab's value|, in the quantity's unit.
 */
tolerance: number, 
/**
 * `pitch`, `roll`: the record, counted from 1 as MATLAB counts columns.
 */
record: number | null, };

/**
 * One quantity over the class.
 */
export type QuantitySummary = { quantity: string, right: number, 
/**
 * Wrong answers (a number, but not the right one; named mistakes included).
 */
wrong: number, 
/**
 * Empty, or not a number.
 */
unanswered: number, 
/**
 * The named mistakes among the wrong answers, the most frequent first.
 */
mistakes: Array<MistakeCount>, };

/**
 * The recording's check: the file's hash, each rule's finding, the verdict.
 */
export type RecordingCheck = { 
/**
 * SHA-256 of the `.bin` as loaded, 64 lowercase hexadecimal digits.
 */
sha256: string, 
/**
 * The `.bin`'s length in bytes.
 */
bytes: number, 
/**
 * Records in the log.
 */
records: number, findings: Array<Finding>, 
/**
 * Findings passed, of `total`.
 */
passed: number, total: number, 
/**
 * Every finding passed.
 */
accepted: boolean, 
/**
 * The first failing finding's note.
 */
reason: Note | null, };

/**
 * [`Out`] with the recording's check.
 */
export type RecordingResult = { recording: RecordingCheck, exercise: Exercise, data: StudentRecording | null, grade: Grade | null, };

/**
 * A rule of [`check_recording`] (the module docs).
 */
export type Rule = "layout" | "points" | "point_means" | "distinct" | "stillness" | "faces" | "samples" | "spacing" | "coverage" | "params";

/**
 * The student's data with the recording itself.
 */
export type StudentRecording = { 
/**
 * The `.bin` (the course logger's MWLOGV01, float32), or the course file as loaded; set
 * as a `Uint8Array` after serialising the rest.
 */
bin: Uint8Array, exercise: string, 
/**
 * The student id as used (surrounding white space removed).
 */
student: string, 
/**
 * [`student_seed`] (simulated data; 0 for a course file); in JSON 16 hexadecimal
 * digits (a JavaScript number cannot hold 64 bits).
 */
seed: string, 
/**
 * The recording's file extension: `"bin"`, or `"csv"` (the whole IMU).
 */
extension: string, 
/**
 * The QGroundControl `.params` file of the board (its CAL_* and IDs); empty for the
 * whole IMU, whose session is raw.
 */
params: string, 
/**
 * The CAL_* of the experiment's sensor the board applied (what the tab's fields take).
 */
cal: Array<[string, number]>, 
/**
 * The simulated board's truth (none for a course file or the whole IMU).
 */
truth: Truth | null, 
/**
 * The whole IMU's simulated truth (`gyro-basic`).
 */
imu_truth: ImuSimTruth | null, };

/**
 * One student's line of the class.
 */
export type StudentReport = { 
/**
 * The row of the answers file (or the result's index), from 1.
 */
row: number, 
/**
 * The flagged copy, if any.
 */
copy: Copy | null, exercise: string, student: string, 
/**
 * Answers within tolerance.
 */
score: number, 
/**
 * Quantities asked.
 */
total: number, answers: Array<Verdict>, };

/**
 * A text in both languages.
 */
export type Text = { en: string, zh: string, };

/**
 * The known answer of a simulation.
 */
export type Truth = { 
/**
 * Diagonal of `K`.
 */
scale: [number, number, number], 
/**
 * `b` in `h = T K (x + b)` (m/s² or gauss).
 */
bias: [number, number, number], 
/**
 * `T` (`transform[row][col]`); `None` is the identity.
 */
transform: [[number, number, number], [number, number, number], [number, number, number]] | null, 
/**
 * What PX4 applied before logging.
 */
cal: { [key in string]: number }, 
/**
 * `‖v‖`: g (m/s²) or the field strength (gauss).
 */
magnitude: number, 
/**
 * σ of the sensor noise per axis, in the unit of `x`.
 */
noise: number, };

/**
 * How to undo PX4's calibration (see the module docs).
 */
export type Undo = "course" | "px4";

/**
 * A value a message quotes: a number or a piece of text.
 */
export type Value = number | string;

/**
 * The verdict on one answer.
 */
export type Verdict = { quantity: string, 
/**
 * The answer as given.
 */
text: string, 
/**
 * The answer as a number (`None`: empty or not a number).
 */
value: number | null, 
/**
 * The lab's value.
 */
expected: number, tolerance: number, correct: boolean, 
/**
 * The likely cause of a wrong answer, when one is known.
 */
cause: Cause | null, 
/**
 * The exercise's own mistake's id, when the cause is one (`cause` is `exercise`).
 */
mistake: string | null, 
/**
 * What the student reads.
 */
note: Note, };
