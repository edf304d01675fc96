//! PX4 parameter files: where the calibration PX4 already applied comes from, and where a
//! new calibration goes.
//!
//! Accepted lines (one parameter per line; blank lines and `#` comments ignored):
//!
//! - QGroundControl `.params`: `vehicle_id<TAB>component_id<TAB>NAME<TAB>value<TAB>type`,
//!   where type is MAVLink's `MAV_PARAM_TYPE` (6 = INT32, 9 = REAL32; 1–10 accepted).
//! - PX4 shell `param show`: `x + NAME [12,34] : value` (its `Symbols:` and
//!   `N/M parameters used.` lines and the `nsh>` prompt are skipped).
//! - Plain `NAME value` (MAVProxy) and `NAME,value` (Mission Planner, CSV with an optional
//!   `Name,Value` header).
//!
//! A line without a type gets INT32 when its value is written as an integer and REAL32
//! otherwise (PX4's `param show` prints floats with decimals, integers without), so that
//! [`write()`] does not turn an integer parameter into a float one, which PX4 would refuse.

use serde::Serialize;
use std::collections::BTreeMap;
use ts_rs::TS;

/// `MAV_PARAM_TYPE_INT32`.
pub const MAV_PARAM_TYPE_INT32: u8 = 6;
/// `MAV_PARAM_TYPE_REAL32`.
pub const MAV_PARAM_TYPE_REAL32: u8 = 9;
/// Largest `MAV_PARAM_TYPE` (REAL64).
const MAV_PARAM_TYPE_MAX: u8 = 10;
/// MAVLink's `param_id` holds at most 16 characters.
const NAME_MAX: usize = 16;

/// One parameter value with its MAVLink type.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct Param {
    /// The value.
    pub value: f64,
    /// `MAV_PARAM_TYPE` (1–8 integers, 9 REAL32, 10 REAL64).
    pub mav_type: u8,
}

impl Param {
    /// True for the integer types (1–8).
    pub fn is_integer(&self) -> bool {
        self.mav_type < MAV_PARAM_TYPE_REAL32
    }
}

/// Parameters by name, sorted.
#[derive(Debug, Clone, Default, PartialEq, Serialize, TS)]
pub struct ParamSet(pub BTreeMap<String, Param>);

impl ParamSet {
    /// An empty set.
    pub fn new() -> Self {
        ParamSet::default()
    }

    /// The value of `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0.get(name).map(|p| p.value)
    }

    /// The value and type of `name`.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.0.get(name)
    }

    /// Sets a float (REAL32) parameter, as every `CAL_*OFF`/`*SCALE`/`*ODIAG` is.
    pub fn insert(&mut self, name: &str, value: f64) {
        self.0.insert(name.to_string(), Param { value, mav_type: MAV_PARAM_TYPE_REAL32 });
    }

    /// Sets a parameter with an explicit `MAV_PARAM_TYPE`.
    pub fn insert_typed(&mut self, name: &str, value: f64, mav_type: u8) {
        self.0.insert(name.to_string(), Param { value, mav_type });
    }

    /// REAL32 parameters from `(name, value)` pairs, such as a fit's `px4_params`.
    pub fn from_real32(pairs: &[(String, f64)]) -> Self {
        let mut set = ParamSet::new();
        for (name, value) in pairs {
            set.insert(name, *value);
        }
        set
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl From<BTreeMap<String, f64>> for ParamSet {
    /// All values as REAL32.
    fn from(map: BTreeMap<String, f64>) -> Self {
        ParamSet(
            map.into_iter().map(|(k, value)| (k, Param { value, mav_type: MAV_PARAM_TYPE_REAL32 })).collect(),
        )
    }
}

crate::messages! {
    /// Why a parameter file cannot be read.
    #[derive(Debug, Clone, PartialEq)]
    pub enum ParamsError about Calibration impl Error {
        /// A log (one of the formats the input readers recognise) given as a parameter file.
        BinaryLog {
            /// `MWLOGV01`, `MWLOG`, `MAT` or `tlog`.
            format: &'static str,
        } => "params.binary_log",
            en: "this is a binary log ({format}), not a .params file: load it as the log; \
                the CAL_* values come from a QGroundControl .params file",
            zh: "这是二进制日志（{format}），不是 .params 文件：请把它作为日志载入；\
                CAL_* 数值来自 QGroundControl 的 .params 文件";
        /// Binary data that is no log the lab knows either.
        NotText => "params.not_text",
            en: "this is not a text file (it holds control bytes): a parameter file is text; save it from \
                QGroundControl (Parameters → Tools → Save to file)",
            zh: "这不是文本文件（含有控制字节）：参数文件是文本；请在 QGroundControl 中保存\
                （参数 → 工具 → 保存到文件）";
        /// No parameter in the file.
        Empty => "params.empty",
            en: "the parameter file holds no parameters: save it from QGroundControl \
                (Parameters → Tools → Save to file) or paste the output of `param show CAL_*`",
            zh: "参数文件中没有参数：请在 QGroundControl 中保存（参数 → 工具 → 保存到文件），\
                或粘贴 `param show CAL_*` 的输出";
        /// A line in none of the accepted layouts.
        Malformed {
            /// 1-based line.
            line: usize,
            /// The line, shortened to 60 characters.
            text: String,
        } => "params.malformed",
            en: "line {line} is not a parameter line ({text:?}); expected \
                `1<TAB>1<TAB>NAME<TAB>value<TAB>type` (QGroundControl), `NAME value` or `NAME,value`",
            zh: "第 {line} 行不是参数行（{text:?}）；应为 `1<TAB>1<TAB>名称<TAB>值<TAB>类型`\
                （QGroundControl）、`名称 值` 或 `名称,值`";
        /// A name that cannot be a parameter name.
        BadName {
            /// 1-based line.
            line: usize,
            /// The name as written.
            name: String,
        } => "params.bad_name",
            en: "line {line}: {name:?} is not a parameter name (1–16 letters, digits or _, starting with a letter)",
            zh: "第 {line} 行：{name:?} 不是参数名（1–16 个字母、数字或 _，以字母开头）";
        /// A value that is not a finite number, or a fraction for an integer type.
        BadValue {
            /// 1-based line.
            line: usize,
            /// The parameter.
            name: String,
            /// The value as written.
            text: String,
        } => "params.bad_value",
            en: "line {line}: the value {text:?} of {name} is not a valid number for its type",
            zh: "第 {line} 行：{name} 的值 {text:?} 不是该类型的有效数值";
        /// A `MAV_PARAM_TYPE` outside 1–10, or an id that is not a number.
        BadType {
            /// 1-based line.
            line: usize,
            /// The field as written.
            text: String,
        } => "params.bad_type",
            en: "line {line}: {text:?} is not a valid vehicle id, component id or MAVLink parameter type (1–10)",
            zh: "第 {line} 行：{text:?} 不是有效的飞行器编号、组件编号或 MAVLink 参数类型（1–10）";
        /// The same parameter twice with different values.
        Duplicate {
            /// 1-based line of the second one.
            line: usize,
            /// The parameter.
            name: String,
            /// 1-based line of the first one.
            first_line: usize,
        } => "params.duplicate",
            en: "line {line}: {name} was already set to another value on line {first_line}; keep one of them",
            zh: "第 {line} 行：{name} 已在第 {first_line} 行设为另一个值；请只保留一个";
    }
}

/// The log format of `bytes`, when they are one the input readers recognise.
fn binary_format(bytes: &[u8]) -> Option<&'static str> {
    if crate::io::mwlog::looks_like(bytes) {
        Some(if bytes.get(5..8) == Some(b"V01") { "MWLOGV01" } else { "MWLOG" })
    } else if crate::io::matfile::looks_like(bytes) {
        Some("MAT")
    } else if crate::io::tlog::looks_like_tlog(bytes) {
        Some("tlog")
    } else {
        None
    }
}

fn valid_name(name: &str) -> bool {
    name.len() <= NAME_MAX
        && name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Name, value text and type (when the line gives one).
type Line<'a> = (&'a str, &'a str, Option<u8>);

/// What one line says: `None` for lines to skip.
fn parse_line(line_no: usize, line: &str) -> Result<Option<Line<'_>>, ParamsError> {
    let malformed = || ParamsError::Malformed { line: line_no, text: crate::lang::excerpt(line, 60) };
    let t = line.trim();
    if t.is_empty() || t.starts_with('#') || t.starts_with("nsh>") || t.starts_with("Symbols:") {
        return Ok(None);
    }
    // `param show` footer: "723/1252 parameters used."
    if t.ends_with("parameters used.") && t.split('/').next().is_some_and(|n| n.trim().parse::<u32>().is_ok())
    {
        return Ok(None);
    }
    let cells: Vec<&str> = t.split('\t').map(str::trim).collect();
    if cells.len() == 5 {
        let bad = |text: &str| ParamsError::BadType { line: line_no, text: crate::lang::excerpt(text, 32) };
        cells[0].parse::<u32>().map_err(|_| bad(cells[0]))?;
        cells[1].parse::<u32>().map_err(|_| bad(cells[1]))?;
        let ty = cells[4]
            .parse::<u8>()
            .ok()
            .filter(|t| (1..=MAV_PARAM_TYPE_MAX).contains(t))
            .ok_or_else(|| bad(cells[4]))?;
        return Ok(Some((cells[2], cells[3], Some(ty))));
    }
    // `param show`: flags (x, +, *), the name, "[index,used]", then " : value".
    if let Some((left, value)) = t.split_once(" : ") {
        let names: Vec<&str> = left
            .split_whitespace()
            .filter(|w| !matches!(*w, "x" | "+" | "*") && !w.starts_with('['))
            .collect();
        return match names.as_slice() {
            [name] => Ok(Some((name, value.trim(), None))),
            _ => Err(malformed()),
        };
    }
    let parts: Vec<&str> =
        if t.contains(',') { t.split(',').map(str::trim).collect() } else { t.split_whitespace().collect() };
    match parts.as_slice() {
        [name, value] => Ok(Some((name, value, None))),
        _ => Err(malformed()),
    }
}

/// The parameter lines of `text` with their 1-based numbers; blank lines, comments,
/// `param show`'s other lines and a CSV header (`Name,Value`) left out.
fn entries(text: &str) -> impl Iterator<Item = Result<(usize, Line<'_>), ParamsError>> {
    let mut first = true;
    text.lines().enumerate().filter_map(move |(i, line)| match parse_line(i + 1, line) {
        Err(e) => Some(Err(e)),
        Ok(None) => None,
        Ok(Some(entry)) => {
            let was_first = std::mem::replace(&mut first, false);
            (!(was_first && entry.0.eq_ignore_ascii_case("name"))).then_some(Ok((i + 1, entry)))
        }
    })
}

/// Reads a parameter file in any of the accepted layouts (they may even be mixed).
///
/// Errors are those of the first bad line; a parameter given again with another value is
/// bad at the line that changes it. The entries are sorted once at the end rather than
/// looked up line by line, so a huge file in any order takes O(n log n).
pub fn read(bytes: &[u8]) -> Result<ParamSet, ParamsError> {
    if let Some(format) = binary_format(bytes) {
        return Err(ParamsError::BinaryLog { format });
    }
    // Text has no control bytes but tab, line breaks and form feed.
    if bytes.iter().take(4096).any(|&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r' | 0x0c)) {
        return Err(ParamsError::NotText);
    }
    let text = String::from_utf8_lossy(bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes));
    let mut params: Vec<(&str, usize, Param)> = Vec::new();
    let mut bad_line = None;
    for entry in entries(&text) {
        match entry.and_then(|(line_no, line)| Ok((line_no, line, param(line_no, line)?))) {
            Ok((line_no, (name, ..), param)) => params.push((name, line_no, param)),
            Err(e) => {
                bad_line = Some(e);
                break;
            }
        }
    }
    // By name, then in file order: a change of value is a neighbour with another value;
    // the first such line in the file is the error, as if read line by line.
    params.sort_unstable_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)));
    let changed = params
        .windows(2)
        .filter_map(|w| match w {
            [a, b] if a.0 == b.0 && a.2.value != b.2.value => Some((b.0, b.1)),
            _ => None,
        })
        .min_by_key(|&(_, line)| line);
    if let Some((name, line)) = changed {
        let first_line = params.iter().find(|p| p.0 == name).map_or(0, |p| p.1);
        return Err(ParamsError::Duplicate { line, name: name.to_string(), first_line });
    }
    // Every changed value was before the first bad line, which is the error otherwise.
    if let Some(e) = bad_line {
        return Err(e);
    }
    // The last of each name (the same value as the others).
    params.dedup_by(|later, kept| {
        let same = later.0 == kept.0;
        if same {
            std::mem::swap(later, kept);
        }
        same
    });
    if params.is_empty() {
        return Err(ParamsError::Empty);
    }
    Ok(ParamSet(params.into_iter().map(|(name, _, p)| (name.to_string(), p)).collect()))
}

/// The parameter on a line, checked: a valid name, a finite value, an integer for the
/// integer types.
fn param(line_no: usize, (name, value_text, ty): Line<'_>) -> Result<Param, ParamsError> {
    if !valid_name(name) {
        return Err(ParamsError::BadName { line: line_no, name: crate::lang::excerpt(name, 32) });
    }
    let bad_value = || ParamsError::BadValue {
        line: line_no,
        name: crate::lang::excerpt(name, 32),
        text: crate::lang::excerpt(value_text, 32),
    };
    let value = value_text.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(bad_value)?;
    let mav_type = ty.unwrap_or(if value_text.parse::<i64>().is_ok() {
        MAV_PARAM_TYPE_INT32
    } else {
        MAV_PARAM_TYPE_REAL32
    });
    let param = Param { value, mav_type };
    if param.is_integer() && value.fract() != 0.0 {
        return Err(bad_value());
    }
    Ok(param)
}

/// Writes a QGroundControl `.params` file for vehicle 1, component 1: REAL32 values as the
/// float32 a board stores, in the shortest decimal that reads back to that float (what
/// QGroundControl writes, and what [`crate::mavlink::param::decode_value`] gives for a
/// value read from a board), REAL64 in the shortest form that reads back to the same `f64`,
/// integers without decimals. This is the one writer of the `.params` text: `calib params`,
/// the page's download of a fit, of a board's values and of the values a write replaces.
pub fn write(set: &ParamSet) -> String {
    write_entries(set.0.iter().map(|(name, p)| (name.as_str(), p.value, p.mav_type)))
}

/// [`write`] of `(name, value, MAV_PARAM_TYPE)` entries in the order given, without building a
/// set (the page's module writes its files this way and carries no map code for it).
pub fn write_entries<'a>(entries: impl IntoIterator<Item = (&'a str, f64, u8)>) -> String {
    let mut out =
        String::from("# Onboard parameters for Vehicle 1\n#\n# Vehicle-Id Component-Id Name Value Type\n");
    for (name, value, mav_type) in entries {
        let p = Param { value, mav_type };
        let value = if p.is_integer() {
            format!("{}", p.value as i64)
        } else if p.mav_type == MAV_PARAM_TYPE_REAL32 {
            format!("{}", p.value as f32)
        } else {
            format!("{:?}", p.value)
        };
        out.push_str(&format!("1\t1\t{name}\t{value}\t{}\n", p.mav_type));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn reads_qgc_param_show_and_plain_lines() {
        let text = "# Onboard parameters for Vehicle 1\n\
                    #\n\
                    1\t1\tCAL_ACC0_XOFF\t-0.006\t9\n\
                    1\t1\tCAL_ACC0_ID\t1310988\t6\n\
                    nsh> param show CAL_MAG0*\n\
                    Symbols: x = used, + = saved, * = unsaved\n\
                    x + CAL_MAG0_XOFF [412,180] : 0.0640\n\
                    x   CAL_MAG0_ROT [420,188] : 0\n\
                    \x20723/1252 parameters used.\n\
                    CAL_MAG0_YOFF 0.014\n\
                    CAL_MAG0_ZOFF,-0.053\n";
        let p = read(text.as_bytes()).expect("valid");
        assert_eq!(p.len(), 6);
        assert_eq!(p.get("CAL_ACC0_XOFF"), Some(-0.006));
        assert_eq!(p.param("CAL_ACC0_ID").map(|p| p.mav_type), Some(MAV_PARAM_TYPE_INT32));
        assert_eq!(p.param("CAL_MAG0_XOFF"), Some(&Param { value: 0.064, mav_type: MAV_PARAM_TYPE_REAL32 }));
        assert_eq!(p.param("CAL_MAG0_ROT").map(|p| p.mav_type), Some(MAV_PARAM_TYPE_INT32));
        assert_eq!(p.get("CAL_MAG0_YOFF"), Some(0.014));
        assert_eq!(p.get("CAL_MAG0_ZOFF"), Some(-0.053));
        assert_eq!(p.get("CAL_MAG0_XSCALE"), None);
        let csv = read(b"Name,Value\nCAL_ACC0_XSCALE,0.992\n").expect("csv with header");
        assert_eq!(csv.get("CAL_ACC0_XSCALE"), Some(0.992));
    }

    #[test]
    fn malformed_lines_are_errors_with_their_number() {
        let e = |t: &str| read(t.as_bytes()).expect_err(t);
        assert_eq!(e(""), ParamsError::Empty);
        assert_eq!(e("# only comments\n\n"), ParamsError::Empty);
        assert!(matches!(e("A 1\nB 2 3\n"), ParamsError::Malformed { line: 2, .. }));
        assert!(matches!(e("A 1\n1\t1\tB\t2\t99\n"), ParamsError::BadType { line: 2, .. }));
        assert!(matches!(e("x\t1\tB\t2\t9\n"), ParamsError::BadType { line: 1, .. }));
        assert!(matches!(e("A 1\nB x\n"), ParamsError::BadValue { line: 2, .. }));
        assert!(matches!(e("B nan\n"), ParamsError::BadValue { line: 1, .. }));
        assert!(matches!(e("1\t1\tB\t2.5\t6\n"), ParamsError::BadValue { line: 1, .. }));
        assert!(matches!(e("A 1\n9LIVES 2\n"), ParamsError::BadName { line: 2, .. }));
        assert!(matches!(e("A_VERY_LONG_NAME_X 2\n"), ParamsError::BadName { line: 1, .. }));
        assert_eq!(e("A 1\n\nA 2\n"), ParamsError::Duplicate { line: 3, name: "A".into(), first_line: 1 });
        assert_eq!(
            e("Name,Value\nB,1\n# c\nA,1\nA,1\nA,2\n"),
            ParamsError::Duplicate { line: 6, name: "A".into(), first_line: 4 }
        );
        assert_eq!(read(b"A 1\nA 1.0\n").map(|p| p.get("A")), Ok(Some(1.0)));
        // The first change in the file is the error, whichever name sorts first; a bad line
        // after it does not hide it, one before it does.
        assert_eq!(
            e("B 1\nA 1\nB 2\nA 2\n"),
            ParamsError::Duplicate { line: 3, name: "B".into(), first_line: 1 }
        );
        assert!(matches!(e("B 1\nB 2\nC x\n"), ParamsError::Duplicate { line: 2, .. }));
        assert!(matches!(e("B 1\nC x\nB 2\n"), ParamsError::BadValue { line: 2, .. }));
        // A repeat with the same value keeps the last line's type.
        assert_eq!(
            read(b"1\t1\tA\t1\t6\n1\t1\tA\t1\t9\n").map(|p| p.param("A").map(|q| q.mav_type)),
            Ok(Some(9))
        );
    }

    #[test]
    fn a_huge_file_in_reverse_order_is_read_in_n_log_n() {
        // 200,000 names in descending order: inserting each in a sorted vector would move
        // 2·10¹⁰ entries (seconds); read sorts once.
        let names: Vec<String> = (0..200_000).rev().map(|k| format!("P{k:07}")).collect();
        let text: String = names.iter().map(|n| format!("{n} 1.5\n")).collect();
        let set = read(text.as_bytes()).unwrap_or_default();
        assert_eq!(set.len(), names.len());
        assert_eq!(set.0.keys().next().map(String::as_str), Some("P0000000"));
        assert_eq!(set.get("P0199999"), Some(1.5));
    }

    #[test]
    fn write_keeps_types_and_reads_back() {
        let mut p = ParamSet::new();
        p.insert("CAL_ACC0_XSCALE", 0.992);
        p.insert("CAL_ACC0_YOFF", 1.0);
        p.insert_typed("CAL_ACC0_ID", 1310988.0, MAV_PARAM_TYPE_INT32);
        let text = write(&p);
        assert!(text.contains("1\t1\tCAL_ACC0_ID\t1310988\t6\n"), "{text}");
        assert!(text.contains("1\t1\tCAL_ACC0_YOFF\t1\t9\n"), "{text}");
        assert_eq!(read(text.as_bytes()), Ok(p));
        // A fitted value is written as the float32 a board stores, in its shortest form.
        let fitted = ParamSet::from_real32(&[("CAL_ACC0_XSCALE".into(), 0.991_169_073_4)]);
        assert!(write(&fitted).contains("\tCAL_ACC0_XSCALE\t0.9911691\t9\n"), "{}", write(&fitted));
        let mut real64 = ParamSet::new();
        real64.insert_typed("R", 0.991_169_073_4, 10);
        assert!(write(&real64).contains("\tR\t0.9911690734\t10\n"));
    }
}
