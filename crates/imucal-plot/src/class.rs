//! A class's figures (an exercise's report and the teacher's view): the score histogram,
//! and per quantity the students who got it right, each named mistake, the other wrong
//! answers and the unanswered, as stacked bars.

use plotters::coord::ranged1d::SegmentedCoord;
use plotters::coord::types::{RangedCoordf64, RangedCoordusize};
use plotters::prelude::*;

use crate::error::PlotError;
use crate::frame::{clear, legend, Corner, Key};
use crate::label::{normal, small, Lang, AFTER, FAINT, TEXT};
use crate::Area;

/// The score histogram: `counts[s]` students scored `s`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Scores<'a> {
    pub counts: &'a [usize],
}

/// One quantity's bar: right, the named mistakes (cause, count), the other wrong answers,
/// the unanswered.
#[derive(Debug, Clone, Default)]
pub struct QuantityBar<'a> {
    pub quantity: &'a str,
    pub right: usize,
    pub mistakes: Vec<(&'a str, usize)>,
    pub other: usize,
    pub unanswered: usize,
}

impl<'a> QuantityBar<'a> {
    /// The bar of a quantity with `wrong` wrong answers, `mistakes` of them named.
    pub fn new(
        quantity: &'a str,
        right: usize,
        wrong: usize,
        unanswered: usize,
        mistakes: Vec<(&'a str, usize)>,
    ) -> QuantityBar<'a> {
        let other = wrong.saturating_sub(mistakes.iter().map(|m| m.1).sum());
        QuantityBar { quantity, right, mistakes, other, unanswered }
    }
}

/// Per quantity, its bar.
#[derive(Debug, Clone, Default)]
pub struct Mistakes<'a> {
    pub bars: Vec<QuantityBar<'a>>,
}

const RIGHT: RGBColor = RGBColor(77, 146, 33);
const WRONG: RGBColor = RGBColor(150, 150, 150);
const EMPTY: RGBColor = RGBColor(225, 225, 225);
/// The named mistakes' colours, by order of first appearance.
const CAUSES: [RGBColor; 8] = [
    RGBColor(214, 96, 77),
    RGBColor(33, 102, 172),
    RGBColor(230, 150, 20),
    RGBColor(118, 42, 131),
    RGBColor(1, 133, 113),
    RGBColor(197, 27, 125),
    RGBColor(140, 81, 10),
    RGBColor(84, 39, 143),
];

/// A segmented x axis of `names` and a y axis of students up to `top`.
fn bars_chart<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    names: &[String],
    top: usize,
    x_desc: &str,
    lang: Lang,
) -> Result<ChartContext<'a, DB, Cartesian2d<SegmentedCoord<RangedCoordusize>, RangedCoordf64>>, PlotError> {
    let top = (top.max(1) as f64 * 1.15).ceil();
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(56)
        .build_cartesian_2d((0..names.len().saturating_sub(1)).into_segmented(), 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc(x_desc)
        .y_desc(lang.pick("students", "学生人数"))
        .x_labels(names.len().max(1))
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => names.get(*i).cloned().unwrap_or_default(),
            _ => String::new(),
        })
        .y_labels(6)
        .y_label_formatter(&|v| if v.fract() == 0.0 { format!("{v:.0}") } else { String::new() })
        .label_style(small().color(&TEXT))
        .axis_desc_style(normal().color(&TEXT))
        .light_line_style(FAINT.mix(0.25))
        .bold_line_style(FAINT.mix(0.6))
        .draw()?;
    Ok(chart)
}

fn segment(i: usize, from: usize, to: usize, color: RGBColor) -> Rectangle<(SegmentValue<usize>, f64)> {
    let mut bar = Rectangle::new(
        [(SegmentValue::Exact(i), from as f64), (SegmentValue::Exact(i + 1), to as f64)],
        color.mix(0.9).filled(),
    );
    bar.set_margin(0, 0, 4, 4);
    bar
}

/// Draws the histogram: one bar per score from 0 to the highest.
pub fn draw_scores<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &Scores<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    clear(area)?;
    let names: Vec<String> = (0..fig.counts.len().max(1)).map(|s| s.to_string()).collect();
    let top = fig.counts.iter().copied().max().unwrap_or(0);
    let mut chart = bars_chart(area, &names, top, lang.pick("score", "得分"), lang)?;
    chart.draw_series(
        fig.counts.iter().enumerate().filter(|(_, &n)| n > 0).map(|(s, &n)| segment(s, 0, n, AFTER)),
    )?;
    area.present()?;
    Ok(())
}

/// Draws one stacked bar per quantity: right at the bottom, then each named mistake (a
/// colour per cause, the same in every bar, in the legend), the other wrong answers, the
/// unanswered.
pub fn draw_mistakes<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &Mistakes<'_>,
    lang: Lang,
) -> Result<(), PlotError> {
    clear(area)?;
    let mut causes: Vec<&str> = Vec::new();
    for bar in &fig.bars {
        for (cause, _) in &bar.mistakes {
            if !causes.contains(cause) {
                causes.push(cause);
            }
        }
    }
    let colour = |cause: &str| {
        let k = causes.iter().position(|c| *c == cause).unwrap_or(0);
        CAUSES[k % CAUSES.len()]
    };
    let names: Vec<String> = fig.bars.iter().map(|b| b.quantity.to_string()).collect();
    let heights = fig
        .bars
        .iter()
        .map(|b| b.right + b.other + b.unanswered + b.mistakes.iter().map(|m| m.1).sum::<usize>());
    let top = heights.max().unwrap_or(0);
    // The legend beside the bars, never over them.
    let (width, _) = area.dim_in_pixel();
    let (left, right) = area.split_horizontally((width as f64 * 0.76) as i32);
    let mut chart = bars_chart(&left, &names, top, lang.pick("quantity", "物理量"), lang)?;
    let mut rects = Vec::new();
    for (i, bar) in fig.bars.iter().enumerate() {
        let mut at = 0;
        let mut push = |n: usize, color: RGBColor| {
            if n > 0 {
                rects.push(segment(i, at, at + n, color));
                at += n;
            }
        };
        push(bar.right, RIGHT);
        for (cause, n) in &bar.mistakes {
            push(*n, colour(cause));
        }
        push(bar.other, WRONG);
        push(bar.unanswered, EMPTY);
    }
    chart.draw_series(rects)?;
    let mut keys = vec![(lang.pick("right", "正确"), Key::Square(RIGHT.filled()))];
    keys.extend(causes.iter().map(|c| (*c, Key::Square(colour(c).filled()))));
    keys.push((lang.pick("other wrong", "其他错误"), Key::Square(WRONG.filled())));
    keys.push((lang.pick("no answer", "未作答"), Key::Square(EMPTY.filled())));
    legend(&right, Corner::UpperLeft, &keys)?;
    area.present()?;
    Ok(())
}
