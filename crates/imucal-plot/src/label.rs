//! The figures' few texts in English and Chinese, their units, colours and fonts.

use plotters::style::{FontDesc, FontFamily, FontStyle, RGBColor};

/// The language of a figure's labels.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Lang {
    #[default]
    En,
    Zh,
}

impl Lang {
    /// `zh`, `zh-CN`, `zh_TW.UTF-8`, … are Chinese; anything else English.
    pub fn from_tag(tag: &str) -> Lang {
        if tag.trim().to_ascii_lowercase().starts_with("zh") {
            Lang::Zh
        } else {
            Lang::En
        }
    }

    pub(crate) fn pick(self, en: &'static str, zh: &'static str) -> &'static str {
        match self {
            Lang::En => en,
            Lang::Zh => zh,
        }
    }
}

/// The unit of a figure's vector values (and of its residuals).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Unit {
    /// The accelerometer, target g = 9.8 m/s².
    #[default]
    MetresPerSecondSquared,
    /// The accelerometer fitted to g = 1 (the analysis experiment).
    StandardGravity,
    /// The magnetometer divided by its mean norm, target 1.
    GaussNormalised,
    /// The magnetometer as logged.
    Gauss,
}

impl Unit {
    /// The unit as an axis label writes it.
    pub(crate) fn text(self, lang: Lang) -> &'static str {
        match self {
            Unit::MetresPerSecondSquared => "m/s²",
            Unit::StandardGravity => "g",
            Unit::GaussNormalised => lang.pick("gauss, normalised", "高斯，归一化"),
            Unit::Gauss => lang.pick("gauss", "高斯"),
        }
    }

    /// The residual's symbol: `‖h‖ − g` or `‖h‖ − 1`.
    pub(crate) fn residual(self) -> &'static str {
        match self {
            Unit::MetresPerSecondSquared => "‖h‖ − g",
            _ => "‖h‖ − 1",
        }
    }
}

/// Before the fit.
pub(crate) const BEFORE: RGBColor = RGBColor(214, 96, 77);
/// After the fit.
pub(crate) const AFTER: RGBColor = RGBColor(33, 102, 172);
/// PX4's own calibration.
pub(crate) const PX4: RGBColor = RGBColor(77, 146, 33);
/// x, y, z (and pitch, roll).
pub(crate) const AXES: [RGBColor; 3] = [RGBColor(202, 0, 32), RGBColor(26, 152, 80), RGBColor(5, 113, 176)];
/// The feature points' records on a series.
pub(crate) const MARK: RGBColor = RGBColor(230, 150, 20);
/// Grids, the sphere's wireframe.
pub(crate) const FAINT: RGBColor = RGBColor(200, 200, 200);
pub(crate) const TEXT: RGBColor = RGBColor(40, 40, 40);

/// Tick labels and legends.
pub(crate) fn small() -> FontDesc<'static> {
    FontDesc::new(FontFamily::SansSerif, 12.0, FontStyle::Normal)
}

/// Axis descriptions.
pub(crate) fn normal() -> FontDesc<'static> {
    FontDesc::new(FontFamily::SansSerif, 13.0, FontStyle::Normal)
}

pub(crate) fn before(lang: Lang) -> &'static str {
    lang.pick("before", "标定前")
}

pub(crate) fn after(lang: Lang) -> &'static str {
    lang.pick("after", "标定后")
}

pub(crate) fn px4(lang: Lang) -> &'static str {
    lang.pick("PX4's calibration", "PX4 标定")
}

pub(crate) fn record_index(lang: Lang) -> &'static str {
    lang.pick("record index", "记录序号")
}

impl Unit {
    /// The unit of a cost, a sum of squared residuals.
    pub(crate) fn squared(self, lang: Lang) -> &'static str {
        match self {
            Unit::MetresPerSecondSquared => "(m/s²)²",
            Unit::StandardGravity => "g²",
            Unit::GaussNormalised => lang.pick("gauss², normalised", "高斯²，归一化"),
            Unit::Gauss => lang.pick("gauss²", "高斯²"),
        }
    }
}
