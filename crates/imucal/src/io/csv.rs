//! Text tables of 3 or 6 numeric columns: CSV, semicolon-, tab- or space-separated.
//!
//! - One record per line; blank lines are ignored, and so is everything from `#` or `%`
//!   to the end of a line (shell and MATLAB comments).
//! - The separator is taken from the first line with content: `;` if it has one, else `,`,
//!   else whitespace (tabs and spaces, runs count as one). With `;` a decimal comma
//!   (`9,81`) is accepted, as spreadsheets in many locales write it.
//! - The first line with content may be a header (any cell not a number); later a cell
//!   that is not a number is an error with its line and column. NaN and ±Inf are errors
//!   too: in a text table they are a spreadsheet artefact, not a measurement.
//! - Every line must have the same number of cells, 3 or 6.
//!
//! A UTF-8 byte-order mark is skipped; other bytes that are not UTF-8 are allowed only in
//! the header (a spreadsheet saved in a local code page).

use crate::lang::Bilingual;
use crate::samples::Samples;

/// Why a text table cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// No record at all.
    #[error(
        "the text file has no rows of numbers: export 3 or 6 columns (x, y, z) with one sample per line"
    )]
    NoData,
    /// A cell that is not a number, after the first line.
    #[error(
        "line {line}, column {column}: {text:?} is not a number; only the first line may be a \
         header (comments start with # or %)"
    )]
    NotANumber {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The cell, shortened to 40 characters.
        text: String,
    },
    /// An empty cell between two separators.
    #[error("line {line}, column {column} is empty: fill in the value or delete the row")]
    EmptyCell {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// NaN or infinity.
    #[error("line {line}, column {column} is {text:?}, not a finite number: delete or fix that row")]
    NotFinite {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The cell as written.
        text: String,
    },
    /// A row with another number of cells than the first.
    #[error(
        "line {line} has {found} values but the first row has {expected}: every row needs the same columns"
    )]
    Ragged {
        /// 1-based line.
        line: usize,
        /// Cells of the first data row.
        expected: usize,
        /// Cells of this row.
        found: usize,
    },
    /// The rows have neither 3 nor 6 columns.
    #[error(
        "line {line} has {columns} columns; a table needs 3 (x, y, z) or 6 (two vectors) \
         columns: remove the others (time, index) before loading"
    )]
    ColumnCount {
        /// 1-based line of the first data row.
        line: usize,
        /// Its cells.
        columns: usize,
    },
}

impl Bilingual for CsvError {
    fn zh(&self) -> String {
        match self {
            CsvError::NoData => "文本文件中没有数值行：请导出 3 或 6 列（x, y, z），每行一个样本".to_string(),
            CsvError::NotANumber { line, column, text } => format!(
                "第 {line} 行第 {column} 列：{text:?} 不是数字；只有第一行可以是表头（注释以 # 或 % 开头）"
            ),
            CsvError::EmptyCell { line, column } => {
                format!("第 {line} 行第 {column} 列为空：请填入数值或删除该行")
            }
            CsvError::NotFinite { line, column, text } => {
                format!("第 {line} 行第 {column} 列是 {text:?}，不是有限数值：请删除或修正该行")
            }
            CsvError::Ragged { line, expected, found } => {
                format!("第 {line} 行有 {found} 个数值，而第一行有 {expected} 个：每行的列数必须相同")
            }
            CsvError::ColumnCount { line, columns } => format!(
                "第 {line} 行有 {columns} 列；表格需要 3 列（x, y, z）或 6 列（两个向量）：\
                 载入前请删除其他列（时间、序号）"
            ),
        }
    }

    fn params(&self) -> crate::lang::Params {
        match self {
            CsvError::NoData => crate::params! {},
            CsvError::NotANumber { line, column, text } | CsvError::NotFinite { line, column, text } => {
                crate::params! {"line" => *line, "column" => *column, "text" => text.as_str()}
            }
            CsvError::EmptyCell { line, column } => crate::params! {"line" => *line, "column" => *column},
            CsvError::Ragged { line, expected, found } => {
                crate::params! {"line" => *line, "expected" => *expected, "found" => *found}
            }
            CsvError::ColumnCount { line, columns } => {
                crate::params! {"line" => *line, "columns" => *columns}
            }
        }
    }

    fn code(&self) -> &'static str {
        match self {
            CsvError::NoData => "csv.no_data",
            CsvError::NotANumber { .. } => "csv.not_a_number",
            CsvError::EmptyCell { .. } => "csv.empty_cell",
            CsvError::NotFinite { .. } => "csv.not_finite",
            CsvError::Ragged { .. } => "csv.ragged",
            CsvError::ColumnCount { .. } => "csv.column_count",
        }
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

/// Reads a table of 3 or 6 numeric columns.
pub fn read(bytes: &[u8]) -> Result<Samples, CsvError> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let mut sep = None;
    let mut fields = 0;
    let mut values = Vec::new();
    let mut seen_content = false;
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
            continue; // the header
        }
        for (j, c) in parsed.iter().enumerate() {
            let column = j + 1;
            match c {
                Cell::Number(_) => {}
                Cell::Empty => return Err(CsvError::EmptyCell { line: line_no, column }),
                Cell::NotFinite => {
                    return Err(CsvError::NotFinite {
                        line: line_no,
                        column,
                        text: crate::lang::excerpt(cells[j], 40),
                    })
                }
                Cell::Text => {
                    return Err(CsvError::NotANumber {
                        line: line_no,
                        column,
                        text: crate::lang::excerpt(cells[j], 40),
                    })
                }
            }
        }
        if fields == 0 {
            if !matches!(parsed.len(), 3 | 6) {
                return Err(CsvError::ColumnCount { line: line_no, columns: parsed.len() });
            }
            fields = parsed.len();
        } else if parsed.len() != fields {
            return Err(CsvError::Ragged { line: line_no, expected: fields, found: parsed.len() });
        }
        values.extend(parsed.iter().filter_map(|c| if let Cell::Number(v) = c { Some(*v) } else { None }));
    }
    if values.is_empty() {
        return Err(CsvError::NoData);
    }
    Ok(Samples { fields, values, timestamps_us: None })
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
        assert_eq!(e("t,x,y,z\n0,1,2,3\n"), CsvError::ColumnCount { line: 2, columns: 4 });
        assert_eq!(e("ax,ay,az\n"), CsvError::NoData);
        assert_eq!(e(""), CsvError::NoData);
    }

    #[test]
    fn non_utf8_header_is_accepted() {
        // "加速度" in GBK, as a Chinese-locale spreadsheet saves it.
        let mut b = vec![0xbc, 0xd3, 0xcb, 0xd9, 0xb6, 0xc8, b',', b'y', b',', b'z', b'\n'];
        b.extend_from_slice(b"1,2,3\n");
        assert_eq!(read(&b).expect("header in GBK").values, vec![1.0, 2.0, 3.0]);
    }
}
