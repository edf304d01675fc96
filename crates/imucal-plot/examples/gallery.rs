//! Writes every figure with synthetic data as SVG into a folder, to look at them:
//! `cargo run -p imucal-plot --example gallery -- DIR [zh]`.
#![allow(clippy::unwrap_used)]

use imucal_plot::*;
use plotters::prelude::*;
use plotters_svg::SVGBackend;

fn save(
    dir: &std::path::Path,
    name: &str,
    draw: impl FnOnce(&Area<Measured<SVGBackend<'_>, CharWidths>>) -> Result<(), PlotError>,
) {
    let path = dir.join(name);
    let area = Measured::new(SVGBackend::new(&path, (720, 450)), CharWidths).into_drawing_area();
    draw(&area).unwrap();
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| "gallery".into()));
    let lang = Lang::from_tag(&args.next().unwrap_or_default());
    std::fs::create_dir_all(&dir).unwrap();
    let wave = |n: usize, f: f64, a: f64| -> Vec<f64> { (0..n).map(|k| a * (k as f64 * f).sin()).collect() };

    let (before, after) = (wave(10, 1.3, 0.3), wave(10, 2.1, 0.012));
    save(&dir, "residuals.svg", |a| {
        draw_residuals(
            a,
            &Residuals { before: &before, after: &after, px4: None, unit: Unit::MetresPerSecondSquared },
            lang,
        )
    });
    let costs = [0.33756, 0.0312, 0.00213, 0.0010493, 0.0010489, 0.0010489];
    save(&dir, "index.svg", |a| {
        draw_index(
            a,
            &CostHistory {
                costs: &costs,
                before: 0.33756,
                after: 0.0010489,
                px4: Some(0.01),
                unit: Unit::MetresPerSecondSquared,
            },
            lang,
        )
    });
    let n = 40_000;
    let rows = [wave(n, 1e-3, 9.8), wave(n, 1.3e-3, 9.8), wave(n, 0.7e-3, 9.8)];
    let marks: Vec<f64> = (0..10).map(|k| 2000.0 + 3800.0 * k as f64).collect();
    save(&dir, "series.svg", |a| {
        draw_series(
            a,
            &Series {
                index: None,
                rows: [&rows[0], &rows[1], &rows[2]],
                marks: &marks,
                unit: Unit::MetresPerSecondSquared,
            },
            lang,
        )
    });
    let (pitch, roll) = (wave(n, 1e-3, 0.6), wave(n, 0.4e-3, 0.4));
    let g1: Vec<f64> = pitch.iter().map(|p| p * 1.05).collect();
    save(&dir, "attitude.svg", |a| {
        draw_attitude(
            a,
            &Attitude {
                index: None,
                g98: Angles { pitch: &pitch, roll: &roll },
                g1: Some(Angles { pitch: &g1, roll: &roll }),
            },
            lang,
        )
    });
    let sphere = |n: usize, s: [f64; 3], b: [f64; 3]| -> Vec<f64> {
        (0..n)
            .flat_map(|k| {
                let t = k as f64 * 2.399_963;
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
                let c = (1.0 - z * z).sqrt();
                [s[0] * c * t.cos() + b[0], s[1] * c * t.sin() + b[1], s[2] * z + b[2]]
            })
            .collect()
    };
    let (before, after) =
        (sphere(2000, [1.0, 0.95, 1.05], [0.14, 0.03, -0.09]), sphere(2000, [1.0; 3], [0.0; 3]));
    save(&dir, "sphere.svg", |a| {
        draw_cloud(a, &Cloud { before: &before, after: &after, view: View::default() }, lang)
    });
    let poses = sphere(14, [9.8; 3], [0.0; 3]);
    let faces = Faces { counts: [3, 3, 2, 1, 3, 0], target: 3 };
    save(&dir, "coverage.svg", |a| {
        draw_coverage(a, &Coverage { poses: &poses, faces: Some(faces), view: View::default() }, lang)
    });
    eprintln!("wrote {}", dir.display());
}
