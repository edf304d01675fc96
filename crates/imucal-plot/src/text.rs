//! Text measurement without a font backend: a backend wrapper that delegates every call and
//! answers `estimate_text_size` with a [`TextMeasure`].

use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// Measures a line of text: width and height in the backend's pixels.
pub trait TextMeasure {
    /// `family` and `style` as CSS writes them (`sans-serif`, `normal`), `size` in pixels.
    fn text_size(&self, text: &str, family: &str, style: &str, size: f64) -> (u32, u32);
}

/// An estimate from the characters alone, for plotters-svg, which cannot measure (the
/// viewer lays the text out). plotters-svg writes `font-size` as plotters' size / 1.24, so
/// the estimate is for that size: Latin letters and digits count 0.6 of it, narrow ones
/// 0.3, CJK and other wide characters a whole size; the height is the size. Good enough
/// to place tick labels and legends; the SVG text itself is written as text.
#[derive(Debug, Clone, Copy, Default)]
pub struct CharWidths;

/// plotters-svg's `font-size` is plotters' size divided by this.
const SVG_FONT_SCALE: f64 = 1.24;

impl CharWidths {
    fn width(c: char) -> f64 {
        match c {
            // Hangul, CJK, fullwidth forms: one em.
            '\u{1100}'..='\u{115F}' | '\u{2E80}'..='\u{A4CF}' | '\u{AC00}'..='\u{D7A3}' => 1.0,
            '\u{F900}'..='\u{FAFF}' | '\u{FE30}'..='\u{FE4F}' | '\u{FF00}'..='\u{FF60}' => 1.0,
            'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | ' ' => 0.3,
            'm' | 'w' | 'M' | 'W' => 0.85,
            _ => 0.6,
        }
    }
}

impl TextMeasure for CharWidths {
    fn text_size(&self, text: &str, _family: &str, _style: &str, size: f64) -> (u32, u32) {
        let size = size / SVG_FONT_SCALE;
        let em: f64 = text.chars().map(CharWidths::width).sum();
        ((em * size).ceil() as u32, size.ceil() as u32)
    }
}

/// `backend` with its text measured by `measure`, and optionally laid out at a size of its
/// own; every other call goes to `backend`.
#[derive(Debug)]
pub struct Measured<B, M> {
    backend: B,
    measure: M,
    size: Option<(u32, u32)>,
}

impl<B, M> Measured<B, M> {
    pub fn new(backend: B, measure: M) -> Self {
        Measured { backend, measure, size: None }
    }

    /// The same, laid out at `size` instead of the backend's own: a canvas of CSS size ×
    /// devicePixelRatio pixels whose context is scaled by the ratio is drawn in CSS pixels.
    pub fn with_size(self, size: (u32, u32)) -> Self {
        Measured { size: Some(size), ..self }
    }

    /// The wrapped backend.
    pub fn into_inner(self) -> B {
        self.backend
    }
}

impl<B: DrawingBackend, M: TextMeasure> DrawingBackend for Measured<B, M> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.size.unwrap_or_else(|| self.backend.get_size())
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.fill_polygon(vert, style)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.draw_text(text, style, pos)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        Ok(self.measure.text_size(text, style.family().as_str(), style.style().as_str(), style.size()))
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.backend.blit_bitmap(pos, size, src)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_characters_count_a_whole_size() {
        let m = CharWidths;
        assert_eq!(m.text_size("标定前", "sans-serif", "normal", 12.4), (30, 10));
        let (w, h) = m.text_size("record index", "sans-serif", "normal", 12.4);
        assert!((50..=70).contains(&w), "{w}");
        assert_eq!(h, 10);
    }
}
