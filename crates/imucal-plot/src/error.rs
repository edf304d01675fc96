//! What can go wrong while drawing a figure.

use plotters::drawing::DrawingAreaErrorKind;

/// A figure that could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A flat x, y, z array whose length is not a multiple of three.
    #[error("{what} holds {len} numbers, which is not x, y, z per point (a multiple of 3)")]
    NotTriples { what: &'static str, len: usize },
    /// Two series that belong together have different lengths.
    #[error("{what} has {found} values but the figure's first series has {expected}; pass series of the same length")]
    Length { what: &'static str, expected: usize, found: usize },
    /// The backend failed (a canvas or file error).
    #[error("drawing failed: {message}")]
    Drawing { message: String },
}

impl PlotError {
    /// A stable code for the page's messages.
    pub fn code(&self) -> &'static str {
        match self {
            PlotError::NotTriples { .. } => "plot.not_triples",
            PlotError::Length { .. } => "plot.length",
            PlotError::Drawing { .. } => "plot.drawing",
        }
    }

    /// The message in Chinese.
    pub fn zh(&self) -> String {
        match self {
            PlotError::NotTriples { what, len } => {
                format!("{what} 含 {len} 个数，不是每点 x、y、z 三个（3 的倍数）")
            }
            PlotError::Length { what, expected, found } => {
                format!("{what} 有 {found} 个值，而图中第一组数据有 {expected} 个；请传入等长的数据")
            }
            PlotError::Drawing { message } => format!("绘图失败：{message}"),
        }
    }
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Drawing { message: e.to_string() }
    }
}

/// Checks that `other` has `expected` values.
pub(crate) fn same_length(what: &'static str, expected: usize, other: &[f64]) -> Result<(), PlotError> {
    if other.len() == expected {
        Ok(())
    } else {
        Err(PlotError::Length { what, expected, found: other.len() })
    }
}

/// Checks that `flat` holds whole x, y, z triples.
pub(crate) fn triples<'a>(what: &'static str, flat: &'a [f64]) -> Result<&'a [f64], PlotError> {
    if flat.len() % 3 == 0 {
        Ok(flat)
    } else {
        Err(PlotError::NotTriples { what, len: flat.len() })
    }
}
