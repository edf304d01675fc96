//! Every figure drawn into plotters' SVG backend in memory, and read back: the markers are
//! the data (counts, order, and positions that invert to the values through one affine or
//! logarithmic axis), and the axis labels carry their units.
#![allow(clippy::unwrap_used, clippy::panic)]

use imucal_plot::{
    draw_attitude, draw_cloud, draw_coverage, draw_index, draw_mistakes, draw_residuals, draw_scores,
    draw_series, thin, Angles, Attitude, CharWidths, Cloud, CostHistory, Coverage, Faces, Lang, Measured,
    Mistakes, PlotError, QuantityBar, Residuals, Scores, Series, Unit, View,
};
use plotters::prelude::*;
use plotters_svg::SVGBackend;

const BEFORE: &str = "#D6604D";
const AFTER: &str = "#2166AC";
const PX4: &str = "#4D9221";

type Svg<'a> = Measured<SVGBackend<'a>, CharWidths>;

fn svg(draw: impl FnOnce(&DrawingArea<Svg<'_>, plotters::coord::Shift>) -> Result<(), PlotError>) -> String {
    let mut out = String::new();
    {
        let area =
            Measured::new(SVGBackend::with_string(&mut out, (640, 400)), CharWidths).into_drawing_area();
        draw(&area).unwrap();
    }
    assert!(out.starts_with("<svg"), "{out:.200}");
    out
}

/// The tags named `name`, each as its attributes.
fn tags(svg: &str, name: &str) -> Vec<Vec<(String, String)>> {
    let open = format!("<{name} ");
    svg.split(&open)
        .skip(1)
        .map(|rest| {
            let body = &rest[..rest.find('>').unwrap()];
            let mut attrs = Vec::new();
            let mut s = body;
            while let Some(eq) = s.find("=\"") {
                let key = s[..eq].trim().to_string();
                let after = &s[eq + 2..];
                let end = after.find('"').unwrap();
                attrs.push((key, after[..end].to_string()));
                s = &after[end + 1..];
            }
            attrs
        })
        .collect()
}

fn attr<'t>(tag: &'t [(String, String)], key: &str) -> &'t str {
    tag.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str()).unwrap_or("")
}

/// Centres of the circles filled (or, `hollow`, outlined) in `color`.
fn circles(svg: &str, color: &str, hollow: bool) -> Vec<(f64, f64)> {
    let key = if hollow { "stroke" } else { "fill" };
    tags(svg, "circle")
        .iter()
        .filter(|t| attr(t, key) == color)
        .map(|t| (attr(t, "cx").parse().unwrap(), attr(t, "cy").parse().unwrap()))
        .collect()
}

/// The least-squares line `pixel = a value + c` and its largest miss in pixels.
fn affine(values: &[f64], pixels: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let (mv, mp) = (values.iter().sum::<f64>() / n, pixels.iter().sum::<f64>() / n);
    let cov: f64 = values.iter().zip(pixels).map(|(v, p)| (v - mv) * (p - mp)).sum();
    let var: f64 = values.iter().map(|v| (v - mv).powi(2)).sum();
    let a = cov / var;
    let miss = values.iter().zip(pixels).map(|(v, p)| (mp + a * (v - mv) - p).abs()).fold(0.0, f64::max);
    (a, miss)
}

/// Whether `text` is one of the figure's texts (the SVG backend writes each on its own line).
fn has_text(svg: &str, text: &str) -> bool {
    svg.contains(&format!("\n{text}\n"))
}

fn residual_data() -> (Vec<f64>, Vec<f64>) {
    let before = vec![0.21, -0.18, 0.05, 0.3, -0.25, 0.12, -0.02, 0.19, -0.3, 0.08];
    let after = vec![0.011, -0.009, 0.004, -0.013, 0.007, 0.0, -0.006, 0.012, -0.01, 0.003];
    (before, after)
}

#[test]
fn residual_markers_are_the_residuals() {
    let (before, after) = residual_data();
    let fig = Residuals { before: &before, after: &after, px4: None, unit: Unit::MetresPerSecondSquared };
    let out = svg(|area| draw_residuals(area, &fig, Lang::En));
    let b = circles(&out, BEFORE, true);
    let a = circles(&out, AFTER, false);
    assert_eq!((b.len(), a.len()), (10, 10), "one marker per point");
    // One y axis for both: pixel rows invert to the values through one line, up is larger.
    let values: Vec<f64> = before.iter().chain(&after).copied().collect();
    let rows: Vec<f64> = b.iter().chain(&a).map(|p| p.1).collect();
    let (slope, miss) = affine(&values, &rows);
    assert!(slope < 0.0 && miss <= 1.0, "slope {slope}, miss {miss} px");
    // Points in order along x, before and after of a point in one column.
    assert!(a.windows(2).all(|w| w[0].0 < w[1].0));
    assert!(a.iter().zip(&b).all(|(p, q)| p.0 == q.0));
    for text in ["‖h‖ − g (m/s²)", "point", "before", "after", "1", "10"] {
        assert!(has_text(&out, text), "{text} missing");
    }
}

#[test]
fn magnetometer_residuals_are_thinned_to_an_envelope_that_keeps_the_outliers() {
    let n = 50_000;
    let wave = |k: usize, amp: f64| amp * (k as f64 * 0.01).sin();
    let mut before: Vec<f64> = (0..n).map(|k| wave(k, 0.2)).collect();
    let after: Vec<f64> = (0..n).map(|k| wave(k, 0.02)).collect();
    let px4: Vec<f64> = (0..n).map(|k| wave(k, 0.05)).collect();
    before[31_337] = 0.9;
    let fig = Residuals { before: &before, after: &after, px4: Some(&px4), unit: Unit::GaussNormalised };
    let out = svg(|area| draw_residuals(area, &fig, Lang::En));
    let b = circles(&out, BEFORE, true);
    let a = circles(&out, AFTER, false);
    let triangles = tags(&out, "polygon").iter().filter(|t| attr(t, "fill") == PX4).count();
    for count in [b.len(), a.len(), triangles - 1] {
        assert!((thin::MAX_CURVE / 2..=thin::MAX_CURVE).contains(&count), "{count} markers");
    }
    // The outlier is the highest marker, alone at the top.
    let top = b.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let next = b.iter().map(|p| p.1).filter(|&y| y > top).fold(f64::INFINITY, f64::min);
    assert!(next - top > 50.0, "the outlier stands out: {top} vs {next}");
    assert!(out.contains("‖h‖ − 1 (gauss, normalised)"));
    assert!(out.contains("PX4"));
}

#[test]
fn the_index_figure_has_a_point_per_iteration_on_a_log_scale() {
    let costs = [0.33756, 0.05, 0.004, 0.00106, 0.0010489, 0.0010489, 0.0010489];
    let fig = CostHistory {
        costs: &costs,
        before: 0.33756,
        after: 0.0010489,
        px4: None,
        unit: Unit::MetresPerSecondSquared,
    };
    let out = svg(|area| draw_index(area, &fig, Lang::En));
    let points = circles(&out, AFTER, false);
    assert_eq!(points.len(), costs.len());
    let logs: Vec<f64> = costs.iter().map(|c| c.log10()).collect();
    let rows: Vec<f64> = points.iter().map(|p| p.1).collect();
    let (slope, miss) = affine(&logs, &rows);
    assert!(slope < 0.0 && miss <= 1.0, "log axis: slope {slope}, miss {miss} px");
    let line = tags(&out, "polyline").into_iter().find(|t| attr(t, "stroke") == AFTER).unwrap();
    assert_eq!(attr(&line, "points").split_whitespace().count(), costs.len());
    // Two bars, before and after, whose tops sit where the line's first and last points do.
    let bars: Vec<_> = tags(&out, "rect")
        .into_iter()
        .filter(|t| [BEFORE, AFTER].contains(&attr(t, "fill")))
        .filter(|t| attr(t, "width").parse::<f64>().unwrap() > 10.0) // not the legend's swatch
        .collect();
    assert_eq!(bars.len(), 2);
    let top = |t: &Vec<(String, String)>| attr(t, "y").parse::<f64>().unwrap();
    assert!((top(&bars[0]) - rows[0]).abs() <= 1.0 && (top(&bars[1]) - rows[6]).abs() <= 1.0);
    for text in ["cost ((m/s²)²)", "LM iteration"] {
        assert!(out.contains(text), "{text} missing");
    }
}

#[test]
fn long_histories_and_series_are_decimated() {
    let costs: Vec<f64> = (0..5000).map(|k| 1.0 / (1.0 + k as f64)).collect();
    let fig =
        CostHistory { costs: &costs, before: 1.0, after: 2e-4, px4: Some(0.5), unit: Unit::GaussNormalised };
    let out = svg(|area| draw_index(area, &fig, Lang::En));
    let kept = circles(&out, AFTER, false).len();
    assert!((thin::MAX_CURVE / 2..=thin::MAX_CURVE).contains(&kept), "{kept}");
    assert!(out.contains("cost (gauss², normalised)"));

    let n = 200_000;
    let rows: Vec<Vec<f64>> =
        (0..3).map(|r| (0..n).map(|k| (k as f64 * 1e-3 + r as f64).sin()).collect()).collect();
    let marks = [1000.0, 50_000.0, 150_000.0];
    let fig = Series {
        index: None,
        rows: [&rows[0], &rows[1], &rows[2]],
        marks: &marks,
        unit: Unit::MetresPerSecondSquared,
    };
    let out = svg(|area| draw_series(area, &fig, Lang::En));
    let lines: Vec<usize> = tags(&out, "polyline")
        .iter()
        .map(|t| attr(t, "points").split_whitespace().count())
        .filter(|&c| c > 100)
        .collect();
    assert_eq!(lines.len(), 3, "x, y, z");
    assert!(lines.iter().all(|&c| c <= thin::MAX_CURVE));
    let verticals = tags(&out, "polyline")
        .iter()
        .filter(|t| attr(t, "stroke") == "#E69614")
        .filter(|t| {
            let xs: Vec<&str> =
                attr(t, "points").split_whitespace().map(|p| p.split(',').next().unwrap()).collect();
            xs.len() == 2 && xs[0] == xs[1]
        })
        .count();
    assert_eq!(verticals, marks.len() + 1, "a line per feature point, and the legend's");
    for text in ["record index", "m/s²", "feature point", "x", "y", "z"] {
        assert!(has_text(&out, text), "{text} missing");
    }
}

#[test]
fn attitude_draws_g98_solid_and_g1_dashed_in_degrees() {
    let n = 3000;
    let pitch: Vec<f64> = (0..n).map(|k| 0.5 * (k as f64 * 0.003).sin()).collect();
    let roll: Vec<f64> = (0..n).map(|k| -0.3 * (k as f64 * 0.002).cos()).collect();
    let fig = Attitude {
        index: None,
        g98: Angles { pitch: &pitch, roll: &roll },
        g1: Some(Angles { pitch: &pitch, roll: &roll }),
    };
    let out = svg(|area| draw_attitude(area, &fig, Lang::En));
    let long =
        tags(&out, "polyline").iter().filter(|t| attr(t, "points").split_whitespace().count() > 100).count();
    assert_eq!(long, 2, "two solid curves");
    let dashes = tags(&out, "polyline").iter().filter(|t| attr(t, "stroke-width") == "2").count();
    assert!(dashes > 50, "dashed curves: {dashes} dashes");
    // 0.5 rad is 28.6°: the axis reaches past 25 and ticks are degrees, not radians.
    assert!(has_text(&out, "20") && has_text(&out, "-20"), "degree ticks");
    for text in ["angle (degrees)", "pitch (g = 9.8)", "roll (g = 1)", "record index"] {
        assert!(out.contains(text), "{text} missing");
    }
}

#[test]
fn the_cloud_shows_every_point_or_a_decimated_few_thousand() {
    let sphere = |n: usize, r: f64| -> Vec<f64> {
        (0..n)
            .flat_map(|k| {
                let t = k as f64 * 2.399_963; // golden angle
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
                let c = (1.0 - z * z).sqrt();
                [r * c * t.cos() + 0.1, r * c * t.sin(), 0.9 * r * z]
            })
            .collect()
    };
    let (before, after) = (sphere(40, 1.1), sphere(40, 1.0));
    let fig = Cloud { before: &before, after: &after, view: View::default() };
    let out = svg(|area| draw_cloud(area, &fig, Lang::En));
    assert_eq!(circles(&out, BEFORE, false).len(), 40);
    assert_eq!(circles(&out, AFTER, false).len(), 40);
    assert!(out.contains("unit sphere (gauss, normalised)"));

    let (before, after) = (sphere(20_000, 1.1), sphere(20_000, 1.0));
    let turned = Cloud { before: &before, after: &after, view: View { yaw: 1.2, pitch: 0.6 } };
    let out2 = svg(|area| draw_cloud(area, &turned, Lang::Zh));
    assert!(circles(&out2, AFTER, false).len() <= thin::MAX_CLOUD);
    assert!(out2.contains("单位球") && out2.contains("标定后"));
    // Another view is another picture.
    let first = circles(&out2, AFTER, false)[0];
    let same_view = Cloud { view: View::default(), ..turned };
    let out3 = svg(|area| draw_cloud(area, &same_view, Lang::Zh));
    assert_ne!(circles(&out3, AFTER, false)[0], first);
}

#[test]
fn coverage_shows_poses_and_face_counts_against_the_target() {
    let poses = [9.8, 0.1, 0.2, -9.7, 0.0, 0.3, 0.2, 9.8, 0.0, 0.1, -9.8, 0.2, 0.0, 0.0, 9.81];
    let faces = Faces { counts: [3, 3, 2, 1, 3, 0], target: 3 };
    let fig = Coverage { poses: &poses, faces: Some(faces), view: View::default() };
    let out = svg(|area| draw_coverage(area, &fig, Lang::En));
    assert_eq!(circles(&out, AFTER, false).len(), 5);
    let rects = tags(&out, "rect");
    let full = rects.iter().filter(|t| attr(t, "fill") == PX4).count();
    let short = rects.iter().filter(|t| attr(t, "fill") == BEFORE).count();
    assert_eq!((full, short), (3, 3), "green when full, orange when not");
    for text in ["samples", "face", "+x", "−z"] {
        assert!(has_text(&out, text), "{text} missing");
    }
    let alone = Coverage { faces: None, ..fig };
    let out = svg(|area| draw_coverage(area, &alone, Lang::Zh));
    assert!(out.contains("已采集的姿态"));
}

#[test]
fn chinese_labels_and_bad_inputs() {
    let (before, after) = residual_data();
    let fig = Residuals { before: &before, after: &after, px4: None, unit: Unit::StandardGravity };
    let out = svg(|area| draw_residuals(area, &fig, Lang::Zh));
    for text in ["标定前", "标定后", "特征点", "‖h‖ − 1 (g)"] {
        assert!(out.contains(text), "{text} missing");
    }
    let mut sink = String::new();
    let area = Measured::new(SVGBackend::with_string(&mut sink, (100, 100)), CharWidths).into_drawing_area();
    let short = Residuals { after: &after[..9], ..fig };
    assert!(matches!(
        draw_residuals(&area, &short, Lang::En),
        Err(PlotError::Length { expected: 10, found: 9, .. })
    ));
    let cloud = Cloud { before: &[1.0, 2.0], after: &[], view: View::default() };
    let e = draw_cloud(&area, &cloud, Lang::En).unwrap_err();
    assert!(matches!(e, PlotError::NotTriples { len: 2, .. }) && !e.zh().is_empty());
}

#[test]
fn empty_inputs_draw_empty_axes() {
    let fig = Residuals::default();
    let out = svg(|area| draw_residuals(area, &fig, Lang::En));
    assert!(circles(&out, AFTER, false).is_empty());
    let out = svg(|area| draw_index(area, &CostHistory::default(), Lang::En));
    assert!(out.contains("LM iteration"));
    let out = svg(|area| draw_series(area, &Series::default(), Lang::En));
    assert!(out.contains("record index"));
    svg(|area| draw_attitude(area, &Attitude::default(), Lang::En));
    svg(|area| draw_cloud(area, &Cloud::default(), Lang::En));
    svg(|area| draw_coverage(area, &Coverage::default(), Lang::En));
}

#[test]
fn the_whole_imu_figures_draw_their_data() {
    let index: Vec<f64> = (0..200).map(f64::from).collect();
    let wave: Vec<f64> = index.iter().map(|k| (k / 20.0).sin()).collect();
    let flat = vec![9.8; 200];
    let fig = imucal_plot::StillSeries {
        index: &index,
        acc: [&wave, &wave, &flat],
        gyro: [&wave, &flat, &wave],
        intervals: &[0.0, 50.0, 120.0, 199.0],
    };
    let out = svg(|a| imucal_plot::draw_still_series(a, &fig, Lang::En));
    assert!(out.contains("gyroscope, as logged") && out.contains("still"), "{out:.300}");

    let (before, after) = ([3.0, 2.5, 4.0], [0.05, 0.02, 0.08]);
    let out = svg(|a| {
        imucal_plot::draw_turn_angles(
            a,
            &imucal_plot::TurnAngles { before: &before, after: &after },
            Lang::Zh,
        )
    });
    assert_eq!(circles(&out, AFTER, false).len(), 3);
    assert_eq!(circles(&out, BEFORE, true).len(), 3);
    assert!(out.contains("残余角"));

    let tau = [0.01, 0.1, 1.0, 10.0];
    let dev: Vec<f64> = tau.iter().map(|t: &f64| 1e-3 / t.sqrt()).collect();
    let axis = imucal_plot::AllanAxis { tau_s: &tau, deviation: &dev, figures: [Some(1e-3), None, None] };
    let out = svg(|a| imucal_plot::draw_allan(a, &[axis, axis, axis], Lang::En));
    assert!(out.contains("cluster time τ (s)") && out.contains("fitted slopes"), "{out:.300}");
    let bad = imucal_plot::AllanAxis { tau_s: &tau, deviation: &dev[..2], ..Default::default() };
    assert!(matches!(svg_err(|a| imucal_plot::draw_allan(a, &[bad], Lang::En)), PlotError::Length { .. }));
}

fn svg_err(
    draw: impl FnOnce(&DrawingArea<Svg<'_>, plotters::coord::Shift>) -> Result<(), PlotError>,
) -> PlotError {
    let mut out = String::new();
    let area = Measured::new(SVGBackend::with_string(&mut out, (640, 400)), CharWidths).into_drawing_area();
    draw(&area).unwrap_err()
}

/// The heights of the bars filled in `color`, in pixels, left to right.
fn bar_heights(svg: &str, color: &str) -> Vec<f64> {
    let mut bars: Vec<(f64, f64)> = tags(svg, "rect")
        .iter()
        .filter(|t| attr(t, "fill") == color)
        .filter(|t| attr(t, "width").parse::<f64>().unwrap() > 10.0) // not the legend's swatch
        .map(|t| (attr(t, "x").parse().unwrap(), attr(t, "height").parse().unwrap()))
        .collect();
    bars.sort_by(|a, b| a.0.total_cmp(&b.0));
    bars.into_iter().map(|b| b.1).collect()
}

#[test]
fn the_score_histogram_has_a_bar_per_score_as_tall_as_its_count() {
    let counts = [1, 0, 4, 2, 8];
    let out = svg(|area| draw_scores(area, &Scores { counts: &counts }, Lang::En));
    let heights = bar_heights(&out, AFTER);
    // No bar for a score nobody got; the others in proportion.
    assert_eq!(heights.len(), 4, "{heights:?}");
    let unit = heights[3] / 8.0;
    for (h, n) in heights.iter().zip([1.0, 4.0, 2.0, 8.0]) {
        assert!((h - n * unit).abs() < 1.5, "{heights:?}");
    }
    assert!(has_text(&out, "score") && has_text(&out, "students"));
    let zh = svg(|area| draw_scores(area, &Scores { counts: &counts }, Lang::Zh));
    assert!(has_text(&zh, "得分"));
}

#[test]
fn the_mistakes_figure_stacks_right_named_and_other_answers() {
    let bars = vec![
        QuantityBar { quantity: "K_x", right: 6, mistakes: vec![("g_one", 2)], other: 1, unanswered: 1 },
        QuantityBar {
            quantity: "b_x",
            right: 3,
            mistakes: vec![("sign", 5), ("g_one", 1)],
            other: 0,
            unanswered: 1,
        },
    ];
    let out = svg(|area| draw_mistakes(area, &Mistakes { bars }, Lang::En));
    let right = bar_heights(&out, "#4D9221");
    assert_eq!(right.len(), 2);
    assert!((right[0] / right[1] - 2.0).abs() < 0.05, "{right:?}");
    for text in ["K_x", "b_x", "g_one", "sign", "right", "other wrong", "no answer"] {
        assert!(has_text(&out, text), "{text}");
    }
}
