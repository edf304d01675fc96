//! `calib`'s own messages: what goes wrong around the core (reading and writing files, the
//! exercise's files on the command line), declared like the core's.

imucal::messages! {
    /// A failure or a note of the command line itself.
    #[derive(Debug)]
    pub(crate) enum CliMessage about Fit {
        /// A file could not be read.
        Read { path: String, error: String } => "cli.read" about File,
            en: "cannot read {path}: {error}",
            zh: "无法读取 {path}：{error}",
            params {};
        /// A file could not be written.
        Write { path: String, error: String } => "cli.write" about Options,
            en: "cannot write {path}: {error}",
            zh: "无法写入 {path}：{error}",
            params {};
        /// A result could not be written as JSON.
        Json { error: String } => "cli.json",
            en: "internal error: {error}",
            zh: "内部错误：{error}",
            params {};
        /// A figure could not be drawn; `error` and `error_zh` in both languages.
        Plot { path: String, error: String, error_zh: String } => "cli.plot",
            en: "cannot draw {path}: {error}",
            zh: "无法绘制 {path}：{error_zh}",
            params {};
        /// Above this many points the JSON leaves the per-point arrays out.
        PerPointOmitted { points: usize, max: usize } => "calib.per_point_omitted" about Options,
            let (n, max) = (points, max);
            en: "{n} points: the JSON holds no per-point arrays above {max} points; write them with --per-point FILE.csv",
            zh: "共 {n} 个点：超过 {max} 个点时 JSON 不含逐点数组；请用 --per-point FILE.csv 输出",
            params {};
        /// `calib fit flight` cannot calibrate in flight and runs the norm fit.
        NormFitInstead => "cli.norm_fit_instead",
            en: "running the norm fit instead (calib fit mag)",
            zh: "改为运行模长拟合（calib fit mag）";
        /// Neither a built-in exercise nor a file.
        UnknownExercise { exercise: String, list: String } => "cli.unknown_exercise" about Exercise,
            let name = exercise;
            en: "{name:?} is neither a built-in exercise ({list}) nor an exercise file",
            zh: "{name:?} 既不是内置练习（{list}），也不是练习文件",
            params { "exercise" => exercise.as_str() };
        /// The exercise file is not JSON.
        BadJson { line: usize, column: usize, error: String } => "exercise.bad_json" about Exercise,
            en: "the exercise file is not valid JSON (line {line}, column {column}): {error}",
            zh: "练习文件不是有效的 JSON（第 {line} 行第 {column} 列）：{error}",
            params { "line" => *line, "column" => *column };
    }
}
