//! What the in-flight calibration says: why a flight cannot be calibrated ([`FlightError`])
//! and what it noticed and decided ([`FlightNote`]).

use crate::inflight::wmm::WmmError;

crate::messages! {
    /// Why a flight cannot be calibrated against the Earth's field.
    #[derive(Debug, Clone, PartialEq)]
    pub enum FlightError about File impl Error {
        NoAttitude { topic: String } => "flight.no_attitude",
            en: "the log has no attitude ({topic}): without it the Earth's field in the body frame is unknown, so only the norm fit can be run",
            zh: "日志中没有姿态（{topic}）：没有姿态就无法知道机体系下的地磁场，只能进行模长拟合";
        NoFix => "flight.no_fix",
            en: "the log has no GPS fix with a date: give the place and date where it was flown",
            zh: "日志中没有带日期的 GPS 定位：请给出飞行的地点和日期";
        TooFewSamples { kept: usize, total: usize, without_attitude: usize, minimum: usize } => "flight.too_few",
            en: "only {kept} of {total} magnetometer samples have an attitude beside them ({without_attitude} fall in attitude gaps); at least {minimum} are needed: log vehicle_attitude (or ATT) for the whole flight",
            zh: "{total} 个磁力计样本中只有 {kept} 个有对应姿态（{without_attitude} 个落在姿态缺口中）；至少需要 {minimum} 个：请在整个飞行中记录 vehicle_attitude（或 ATT）";
        BadCalibration => "flight.bad_calibration",
            en: "the log's magnetometer calibration cannot be undone (its matrix is singular)",
            zh: "日志中的磁力计校准无法撤销（其矩阵奇异）";
        Field(WmmError),
    }
}

crate::messages! {
    /// What the in-flight calibration noticed and decided.
    #[derive(Debug, Clone, PartialEq)]
    pub enum FlightNote about Fit {
        LeftOut { without_attitude: usize, without_interference: usize, not_finite: usize } => "flight.left_out",
            let (a, i, n) = (without_attitude, without_interference, not_finite);
            en: "samples left out: {a} without an attitude within 0.5 s, {i} without a current or throttle value within 5 s, {n} not finite",
            zh: "被排除的样本：{a} 个在 0.5 s 内没有姿态，{i} 个在 5 s 内没有电流或油门值，{n} 个不是有限数";
        NoInterference => "flight.no_interference",
            en: "the log has no battery current nor throttle: the motors' interference is not fitted",
            zh: "日志中没有电池电流或油门：未拟合电机干扰";
        Throttle { source: String } => "flight.throttle",
            en: "no battery current was logged, so the interference is fitted against the throttle ({source})",
            zh: "日志未记录电池电流，因此按油门（{source}）拟合干扰";
        OrientationKept { configured: String, best: String, ratio: f64 } => "flight.orientation_kept",
            en: "the data fit the mounting {best} best, but only {ratio:.2}× better than the next: the configured {configured} is kept",
            zh: "数据与安装方向 {best} 最吻合，但仅比次优好 {ratio:.2} 倍：保留已配置的 {configured}";
        OrientationWrong { configured: String, best: String, ratio: f64 } => "flight.orientation_wrong",
            en: "the magnetometer is mounted {best}, not {configured} as configured ({ratio:.1}× better than the next rotation): the fits use {best}",
            zh: "磁力计的安装方向是 {best}，而非配置的 {configured}（比次优旋转好 {ratio:.1} 倍）：拟合使用 {best}";
        InternalRotation { best: String } => "flight.internal_rotation",
            en: "the internal magnetometer fits the rotation {best} best: it follows the board's rotation (SENS_BOARD_ROT or AHRS_ORIENTATION), which also turns the IMU, so no rotation is proposed; check how the board is mounted",
            zh: "内置磁力计与旋转 {best} 最吻合：它随飞控板旋转（SENS_BOARD_ROT 或 AHRS_ORIENTATION），该参数也会旋转 IMU，因此不建议旋转；请检查飞控板的安装方向";
        PowerNotUndone => "flight.power_not_undone",
            en: "PX4 had compensated this magnetometer for power (CAL_MAG_COMP_TYP): that is not undone, so the interference found is a correction to it",
            zh: "PX4 已对该磁力计做了功率补偿（CAL_MAG_COMP_TYP）：这部分未被撤销，因此求得的干扰是对其的修正";
        FieldStrength { ratio: f64 } => "flight.field_strength",
            en: "the magnetometer reads {ratio:.3}× the World Magnetic Model's field, outside 1/1.5 … 1.5: wrong units, a strong disturbance near the sensor, or the wrong place or date",
            zh: "磁力计读数为世界地磁模型场强的 {ratio:.3} 倍，超出 1/1.5 … 1.5：单位错误、传感器附近有强干扰，或地点、日期有误";
        Undetermined { parameters: String } => "flight.undetermined",
            en: "no fit determines all its parameters ({parameters} are left undetermined): fly turns, climbs and banks so the vehicle faces more directions",
            zh: "没有一个拟合能确定其全部参数（{parameters} 无法确定）：请飞转弯、爬升和倾斜，使飞行器朝向更多方向";
        PoorFit { rms_percent: f64 } => "flight.poor_fit",
            en: "the calibrated field still differs from the model's by {rms_percent:.1}% RMS: the attitude, the place, or a disturbance does not match",
            zh: "校准后的磁场与模型仍相差 {rms_percent:.1}%（均方根）：姿态、地点或干扰与之不符";
        NoCoverage { percent: f64 } => "flight.no_coverage",
            en: "the flight covers only {percent:.0}% of the attitudes (5% at least, 30% or more is good): the vehicle hardly turned, so the offsets cannot be told from the field; fly turns, climbs and banks, or calibrate on the ground",
            zh: "飞行只覆盖了 {percent:.0}% 的姿态（至少 5%，30% 以上为好）：飞行器几乎没有转动，无法区分偏置与地磁场；请飞转弯、爬升和倾斜，或在地面校准";
        LowCoverage { percent: f64 } => "flight.low_coverage",
            en: "the flight covers {percent:.0}% of the attitudes (30% or more is good): the scales and soft iron are weakly determined",
            zh: "飞行只覆盖了 {percent:.0}% 的姿态（30% 以上为好）：比例因子和软磁参数的约束较弱";
        HeadingError { after_deg: f64 } => "flight.heading_error",
            en: "the heading from the calibrated compass differs from the log's yaw by {after_deg:.1}° RMS (more than 10°)",
            zh: "校准后罗盘航向与日志偏航角相差 {after_deg:.1}°（均方根，超过 10°）";
        Pass { rms_mgauss: f64, heading_deg: f64 } => "flight.pass",
            en: "the compass is calibrated: the field error is {rms_mgauss:.1} mG RMS and the heading agrees with the log's yaw to {heading_deg:.1}° RMS",
            zh: "罗盘已校准：磁场误差均方根为 {rms_mgauss:.1} mG，航向与日志偏航角的均方根差为 {heading_deg:.1}°";
    }
}
