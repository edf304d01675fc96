//! Text tables of numeric columns: CSV, semicolon-, tab- or space-separated.
//!
//! - One record per line; blank lines are ignored, and so is everything from `#` or `%`
//!   to the end of a line (shell and MATLAB comments).
//! - The separator is taken from the first line with content: `;` if it has one, else `,`,
//!   else whitespace (tabs and spaces, runs count as one). With `;` a decimal comma
//!   (`9,81`) is accepted, as spreadsheets in many locales write it.
//! - The first line with content may be a header (any cell not a number); later a cell
//!   that is not a number is an error with its line and column. NaN and ±Inf are errors
//!   too: in a text table they are a spreadsheet artefact, not a measurement.
//! - Every line must have the same number of cells: 3, 6 or 9 (one, two or three 3-axis
//!   sensors), or 4, 7 or 10 with a leading time column (imu_tk's `time ax ay az`). The
//!   time column must never decrease; it becomes the samples' timestamps, in the unit its
//!   header names (`…us`, `µs`, `timestamp`: µs; `…ms`: ms; otherwise s) or, without a
//!   header, the one its median step suggests (below 0.5: s; below 500: ms; else µs).
//!
//! A UTF-8 byte-order mark is skipped; other bytes that are not UTF-8 are allowed only in
//! the header (a spreadsheet saved in a local code page).

use crate::lang::Note;
use crate::samples::Samples;

crate::messages! {
    /// Why a text table cannot be read.
    #[derive(Debug, Clone, PartialEq)]
    pub enum CsvError about File impl Error {
        /// No record at all.
        NoData => "csv.no_data",
            en: "the text file has no rows of numbers: export 3 or 6 columns (x, y, z) with one sample per line",
            zh: "文本文件中没有数值行：请导出 3 或 6 列（x, y, z），每行一个样本";
        /// A cell that is not a number, after the first line.
        NotANumber {
            /// 1-based line.
            line: usize,
            /// 1-based column.
            column: usize,
            /// The cell, shortened to 40 characters.
            text: String,
        } => "csv.not_a_number",
            en: "line {line}, column {column}: {text:?} is not a number; only the first line may be a \
                header (comments start with # or %)",
            zh: "第 {line} 行第 {column} 列：{text:?} 不是数字；只有第一行可以是表头（注释以 # 或 % 开头）";
        /// An empty cell between two separators.
        EmptyCell {
            /// 1-based line.
            line: usize,
            /// 1-based column.
            column: usize,
        } => "csv.empty_cell",
            en: "line {line}, column {column} is empty: fill in the value or delete the row",
            zh: "第 {line} 行第 {column} 列为空：请填入数值或删除该行";
        /// NaN or infinity.
        NotFinite {
            /// 1-based line.
            line: usize,
            /// 1-based column.
            column: usize,
            /// The cell as written.
            text: String,
        } => "csv.not_finite",
            en: "line {line}, column {column} is {text:?}, not a finite number: delete or fix that row",
            zh: "第 {line} 行第 {column} 列是 {text:?}，不是有限数值：请删除或修正该行";
        /// A row with another number of cells than the first.
        Ragged {
            /// 1-based line.
            line: usize,
            /// Cells of the first data row.
            expected: usize,
            /// Cells of this row.
            found: usize,
        } => "csv.ragged",
            en: "line {line} has {found} values but the first row has {expected}: every row needs the same columns",
            zh: "第 {line} 行有 {found} 个数值，而第一行有 {expected} 个：每行的列数必须相同";
        /// The rows have another number of columns than 3, 6, 9, 4, 7 or 10.
        ColumnCount {
            /// 1-based line of the first data row.
            line: usize,
            /// Its cells.
            columns: usize,
        } => "csv.column_count",
            en: "line {line} has {columns} columns; a table needs 3, 6 or 9 columns (x, y, z of one, \
                two or three sensors), optionally after a time column (4, 7 or 10): remove the others \
                (index, labels) before loading",
            zh: "第 {line} 行有 {columns} 列；表格需要 3、6 或 9 列（一个、两个或三个传感器的 x, y, z），\
                前面可以再有一列时间（共 4、7 或 10 列）：载入前请删除其他列（序号、标签）";
        /// The first column of a 4-, 7- or 10-column table goes back.
        TimeBackwards {
            /// 1-based line.
            line: usize,
            /// The time on the line before.
            previous: f64,
            /// The time on this line.
            found: f64,
        } => "csv.time_backwards",
            en: "line {line}: the first column ({found}) is smaller than on the line before ({previous}); \
                with 4, 7 or 10 columns the first is time and must never decrease: sort the rows by \
                time or remove that column",
            zh: "第 {line} 行：第一列（{found}）小于上一行（{previous}）；有 4、7 或 10 列时第一列是时间，\
                不能减小：请按时间排序，或删除该列";
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Separator {
    Semicolon,
    Comma,
    Whitespace,
}

impl Separator {
    fn of(line: &str) -> Separator {
        if line.contains(';') {
            Separator::Semicolon
        } else if line.contains(',') {
            Separator::Comma
        } else {
            Separator::Whitespace
        }
    }

    fn cells(self, line: &str) -> Vec<&str> {
        match self {
            Separator::Semicolon => line.split(';').map(str::trim).collect(),
            Separator::Comma => line.split(',').map(str::trim).collect(),
            Separator::Whitespace => line.split_whitespace().collect(),
        }
    }
}

enum Cell {
    Number(f64),
    Empty,
    NotFinite,
    Text,
}

fn cell(text: &str, sep: Separator) -> Cell {
    if text.is_empty() {
        return Cell::Empty;
    }
    let parsed = match sep {
        Separator::Semicolon if text.matches(',').count() == 1 && !text.contains('.') => {
            text.replacen(',', ".", 1).parse::<f64>().ok()
        }
        _ => text.parse::<f64>().ok(),
    };
    match parsed {
        Some(v) if v.is_finite() => Cell::Number(v),
        Some(_) => Cell::NotFinite,
        None => Cell::Text,
    }
}

/// A table read, with what the reader made of its columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The sensor columns; `timestamps_us` from the time column, when there is one.
    pub samples: Samples,
    /// The header's cells, when the first line is a header.
    pub header: Option<Vec<String>>,
    /// How the time column was read (its name, unit and rate).
    pub notes: Vec<Note>,
}

/// Reads a table (module docs): the sensor columns, the time column as timestamps.
pub fn read(bytes: &[u8]) -> Result<Samples, CsvError> {
    read_table(bytes).map(|t| t.samples)
}

/// The unit of a time column: µs per unit, and its name. A header names the unit as a
/// word of its own (`time_us`, `t [ms]`, `timestamp (s)`, `usec`); without one, the median
/// step between records decides (s below 0.5, ms below 500, µs above).
fn time_unit(name: Option<&str>, median_step: f64) -> (f64, &'static str) {
    let n = name.map(|n| n.trim().to_ascii_lowercase()).unwrap_or_default();
    let words: Vec<&str> =
        n.split(|c: char| !c.is_alphanumeric() && c != 'µ').filter(|w| !w.is_empty()).collect();
    let has = |units: &[&str]| words.iter().any(|w| units.contains(w));
    if has(&["us", "µs", "usec", "micros"]) || n == "timestamp" {
        (1.0, "µs")
    } else if has(&["ms", "msec", "millis"]) {
        (1e3, "ms")
    } else if !n.is_empty() || median_step < 0.5 {
        (1e6, "s")
    } else if median_step < 500.0 {
        (1e3, "ms")
    } else {
        (1.0, "µs")
    }
}

/// The error for the first cell of a data line that is not a number.
fn all_numbers(line: usize, cells: &[&str], parsed: &[Cell]) -> Result<(), CsvError> {
    for (j, c) in parsed.iter().enumerate() {
        let column = j + 1;
        match c {
            Cell::Number(_) => {}
            Cell::Empty => return Err(CsvError::EmptyCell { line, column }),
            Cell::NotFinite => {
                return Err(CsvError::NotFinite { line, column, text: crate::lang::excerpt(cells[j], 40) })
            }
            Cell::Text => {
                return Err(CsvError::NotANumber { line, column, text: crate::lang::excerpt(cells[j], 40) })
            }
        }
    }
    Ok(())
}

/// The time column `time` (headed `name`) as µs from the first record or from zero, in the
/// unit [`time_unit`] reads, and the note that says how it was read.
fn time_column(time: &[f64], name: Option<&str>) -> (Vec<u64>, Note) {
    let mut steps: Vec<f64> = time.windows(2).take(10_000).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps.get(steps.len() / 2).copied().unwrap_or(0.0);
    let (us, unit) = time_unit(name, median);
    let t0 = time.first().copied().unwrap_or(0.0).min(0.0);
    let rate = if median > 0.0 { 1e6 / (median * us) } else { f64::NAN };
    let shown = crate::lang::excerpt(name.unwrap_or("time"), 20);
    let note = Note::of(&CsvNote::TimeColumn { name: shown, unit, rate_hz: rate });
    (time.iter().map(|t| ((t - t0) * us).round().max(0.0) as u64).collect(), note)
}

crate::messages! {
    /// How the text reader read a table.
    #[derive(Debug, Clone, PartialEq)]
    enum CsvNote about File {
        /// The first column is time (`name` its header, shortened).
        TimeColumn { name: String, unit: &'static str, rate_hz: f64 } => "csv.time_column",
            let (shown, rate) = (name, rate_hz);
            en: "column 1 ({shown}) is time in {unit}, about {rate:.1} samples per second; the sensor is in the other columns",
            zh: "第 1 列（{shown}）是以 {unit} 计的时间，约每秒 {rate:.1} 个样本；传感器数据在其余各列";
    }
}

/// Reads a table (module docs), with its header and how its time column was read.
pub fn read_table(bytes: &[u8]) -> Result<Table, CsvError> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let mut sep = None;
    let mut fields = 0;
    let mut values = Vec::new();
    let mut seen_content = false;
    let mut header: Option<Vec<String>> = None;
    let mut time: Vec<f64> = Vec::new();
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = i + 1;
        let text = String::from_utf8_lossy(raw);
        let content = text.split(['#', '%']).next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let first = !seen_content;
        seen_content = true;
        let sep = *sep.get_or_insert_with(|| Separator::of(content));
        let cells = sep.cells(content);
        let parsed: Vec<Cell> = cells.iter().map(|c| cell(c, sep)).collect();
        if first && parsed.iter().any(|c| matches!(c, Cell::Text)) {
            header = Some(cells.iter().map(|c| c.to_string()).collect());
            continue;
        }
        all_numbers(line_no, &cells, &parsed)?;
        if fields == 0 {
            if !matches!(parsed.len(), 3 | 4 | 6 | 7 | 9 | 10) {
                return Err(CsvError::ColumnCount { line: line_no, columns: parsed.len() });
            }
            fields = parsed.len();
        } else if parsed.len() != fields {
            return Err(CsvError::Ragged { line: line_no, expected: fields, found: parsed.len() });
        }
        let mut numbers = parsed.iter().filter_map(|c| if let Cell::Number(v) = c { Some(*v) } else { None });
        if fields % 3 == 1 {
            let t = numbers.next().unwrap_or(f64::NAN);
            if let Some(&previous) = time.last() {
                if t < previous {
                    return Err(CsvError::TimeBackwards { line: line_no, previous, found: t });
                }
            }
            time.push(t);
        }
        values.extend(numbers);
    }
    if values.is_empty() {
        return Err(CsvError::NoData);
    }
    let mut notes = Vec::new();
    let timestamps_us = if fields % 3 == 1 {
        let name = header.as_ref().and_then(|h| h.first()).map(String::as_str);
        let (stamps, note) = time_column(&time, name);
        notes.push(note);
        Some(stamps)
    } else {
        None
    };
    let fields = fields - fields % 3;
    Ok(Table { samples: Samples { fields, values, timestamps_us }, header, notes })
}

/// Writes `samples` as comma-separated text, one record per line, with an optional header
/// line. Numbers are written in Rust's shortest round-trip form, so [`read`] gives back the
/// same `f64`s; timestamps are not written. Commas in header names are replaced by spaces.
pub fn write(samples: &Samples, header: Option<&[&str]>) -> String {
    let mut out = String::new();
    if let Some(names) = header {
        let names: Vec<String> = names.iter().map(|n| n.replace([',', '\n', '\r'], " ")).collect();
        out.push_str(&names.join(","));
        out.push('\n');
    }
    for record in samples.records() {
        let cells: Vec<String> = record.iter().map(|v| format!("{v:?}")).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
#[allow(clippy::panic)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_time_column_names_its_unit_as_a_word() {
        assert_eq!(time_unit(Some("time_us"), 4000.0).1, "µs");
        assert_eq!(time_unit(Some("t [ms]"), 4.0).1, "ms");
        assert_eq!(time_unit(Some("timestamp"), 4000.0).1, "µs");
        assert_eq!(time_unit(Some("status"), 0.004).1, "s");
        assert_eq!(time_unit(Some("time"), 0.004).1, "s");
        assert_eq!(time_unit(None, 4.0).1, "ms");
    }

    #[test]
    fn separators_header_comments_and_decimal_commas() {
        let want = vec![1.0, -2.5, 3e-3, 4.0, 5.0, 6.0];
        for text in [
            "ax,ay,az\n1,-2.5,3e-3\n4,5,6\n",
            "# exported\n1;-2,5;0,003\r\n\n4;5;6 % last\n",
            "x\ty\tz\n1\t-2.5\t0.003\n4\t5\t6",
            "  1  -2.5   3e-3\n% comment\n 4 5 6\n",
        ] {
            let s = read(text.as_bytes()).unwrap_or_else(|e| panic!("{text:?}: {e}"));
            assert_eq!((s.fields, &s.values), (3, &want), "{text:?}");
        }
    }

    #[test]
    fn errors_name_the_line_and_column() {
        let e = |t: &str| read(t.as_bytes()).expect_err(t);
        assert_eq!(e("1,2,3\n4,x,6\n"), CsvError::NotANumber { line: 2, column: 2, text: "x".into() });
        assert_eq!(e("h1,h2,h3\nh1,h2,h3\n"), CsvError::NotANumber { line: 2, column: 1, text: "h1".into() });
        assert_eq!(e("1,2,3\n4,,6\n"), CsvError::EmptyCell { line: 2, column: 2 });
        assert_eq!(e("1 2 3\n4 NaN 6\n"), CsvError::NotFinite { line: 2, column: 2, text: "NaN".into() });
        assert_eq!(e("1 2 3\n-inf 5 6\n"), CsvError::NotFinite { line: 2, column: 1, text: "-inf".into() });
        assert_eq!(e("1,2,3\n4,5,6,7\n"), CsvError::Ragged { line: 2, expected: 3, found: 4 });
        assert_eq!(e("i,x,y,z,w\n0,1,2,3,4\n"), CsvError::ColumnCount { line: 2, columns: 5 });
        assert_eq!(
            e("t,x,y,z\n0.5,1,2,3\n0.25,1,2,3\n"),
            CsvError::TimeBackwards { line: 3, previous: 0.5, found: 0.25 }
        );
        assert_eq!(e("ax,ay,az\n"), CsvError::NoData);
        assert_eq!(e(""), CsvError::NoData);
    }

    #[test]
    fn a_leading_time_column_becomes_the_timestamps() {
        // imu_tk's layout: time in s, then counts; no header.
        let t = read_table(b"0.00 33000 32000 37000\n0.01 33001 32001 37001\n0.02 33002 32002 37002\n")
            .expect("4 columns");
        assert_eq!((t.samples.fields, t.samples.len()), (3, 3));
        assert_eq!(t.samples.timestamps_us, Some(vec![0, 10_000, 20_000]));
        assert_eq!(t.samples.values[..3], [33000.0, 32000.0, 37000.0]);
        assert_eq!(t.notes[0].code, "csv.time_column");
        assert!(t.notes[0].en.contains("100.0 samples per second"), "{}", t.notes[0].en);
        // A header naming them: time in µs, two vectors.
        let t = read_table(b"timestamp_us,ax,ay,az,gx,gy,gz\n1000,0,0,9.8,0,0,0\n5000,0,0,9.8,0,0,0.1\n")
            .expect("7 columns");
        assert_eq!((t.samples.fields, t.samples.timestamps_us.clone()), (6, Some(vec![1000, 5000])));
        assert_eq!(t.header.as_ref().map(|h| h[0].as_str()), Some("timestamp_us"));
        // Ten columns: time in ms (median step 4), three vectors.
        let row = |k: u32| format!("{},1,2,3,4,5,6,7,8,9\n", 4 * k);
        let text: String = (0..5).map(row).collect();
        let t = read_table(text.as_bytes()).expect("10 columns");
        assert_eq!(t.samples.fields, 9);
        assert_eq!(t.samples.timestamps_us.as_deref().map(|s| s[1]), Some(4000));
        assert!(read(b"1,2,3,4,5,6,7,8,9\n").is_ok());
    }

    #[test]
    fn non_utf8_header_is_accepted() {
        // "加速度" in GBK, as a Chinese-locale spreadsheet saves it.
        let mut b = vec![0xbc, 0xd3, 0xcb, 0xd9, 0xb6, 0xc8, b',', b'y', b',', b'z', b'\n'];
        b.extend_from_slice(b"1,2,3\n");
        assert_eq!(read(&b).expect("header in GBK").values, vec![1.0, 2.0, 3.0]);
    }
}
