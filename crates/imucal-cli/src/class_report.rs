//! `calib exercise grade … --report DIR`: the class's report as files a teacher opens or
//! uploads: `index.html` (the summary, the two figures inline as SVG, the copies, the
//! per-quantity counts and the students' table; no script), the figures as `scores.svg`
//! and `mistakes.svg` (drawn by `imucal_plot`, the code that draws the teacher's view on the
//! page), the gradebooks `moodle.csv` and `canvas.csv`, and `report.json` (what `--json`
//! prints).

use std::path::Path;

use imucal::exercise::{canvas_csv, moodle_csv, ClassReport, Exercise, StudentReport};
use imucal_plot::{
    draw_mistakes, draw_scores, Area, CharWidths, Lang, Measured, Mistakes, PlotError, QuantityBar, Scores,
};
use plotters::drawing::IntoDrawingArea;
use plotters_svg::SVGBackend;

use crate::messages::CliMessage;
use crate::{io_failure, write, Failure};

/// The figures' size in pixels.
const SIZE: (u32, u32) = (800, 400);

/// The report's two figures' inputs.
pub fn figures(report: &ClassReport) -> (Scores<'_>, Mistakes<'_>) {
    let bars = report
        .per_quantity
        .iter()
        .map(|q| {
            let mistakes = q.mistakes.iter().map(|m| (m.name(), m.count)).collect();
            QuantityBar::new(&q.quantity, q.right, q.wrong, q.unanswered, mistakes)
        })
        .collect();
    (Scores { counts: &report.histogram }, Mistakes { bars })
}

/// One figure as SVG text.
fn svg(
    name: &str,
    draw: impl FnOnce(&Area<Measured<SVGBackend<'_>, CharWidths>>) -> Result<(), PlotError>,
) -> Result<String, Failure> {
    let mut out = String::new();
    {
        let area = Measured::new(SVGBackend::with_string(&mut out, SIZE), CharWidths).into_drawing_area();
        draw(&area).map_err(|e| {
            Failure::from(CliMessage::Plot { path: name.to_string(), error: e.to_string(), error_zh: e.zh() })
        })?;
    }
    Ok(out)
}

/// `text` safe inside HTML.
fn esc(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The labels of the page, in English or Chinese.
struct Words {
    lang: &'static str,
    class: &'static str,
    students: &'static str,
    mean: &'static str,
    flagged: &'static str,
    scores: &'static str,
    quantities: &'static str,
    copies: &'static str,
    no_copies: &'static str,
    copy_of: &'static str,
    table: &'static str,
    row: &'static str,
    student: &'static str,
    score: &'static str,
    quantity: &'static str,
    right: &'static str,
    wrong: &'static str,
    unanswered: &'static str,
    mistakes: &'static str,
    downloads: &'static str,
    rule: &'static str,
}

const EN: Words = Words {
    lang: "en",
    class: "the class",
    students: "students",
    mean: "mean score",
    flagged: "flagged as copies",
    scores: "Scores",
    quantities: "Per quantity",
    copies: "Copies",
    no_copies: "No student's answers fit another student's data or answers better than their own.",
    copy_of: "answers fit the data or answers of",
    table: "Students",
    row: "row",
    student: "student",
    score: "score",
    quantity: "quantity",
    right: "right",
    wrong: "wrong",
    unanswered: "no answer",
    mistakes: "named mistakes",
    downloads: "Grades for the course platform",
    rule: "A copy: at least half the answers (and two) fit another student's data or equal their answers, and more of them than fit the student's own data.",
};

const ZH: Words = Words {
    lang: "zh",
    class: "全班结果",
    students: "名学生",
    mean: "平均分",
    flagged: "名疑似抄袭",
    scores: "得分分布",
    quantities: "各物理量",
    copies: "疑似抄袭",
    no_copies: "没有学生的答案与他人的数据或答案的吻合程度高于与自己数据的吻合程度。",
    copy_of: "个答案与以下学生的数据或答案相符：",
    table: "学生",
    row: "行",
    student: "学号",
    score: "得分",
    quantity: "物理量",
    right: "正确",
    wrong: "错误",
    unanswered: "未作答",
    mistakes: "已识别的错误",
    downloads: "课程平台的成绩文件",
    rule: "疑似抄袭：至少一半（且至少两个）答案与另一位学生的数据或答案相符，且多于与自己数据相符的答案。",
};

/// One student's row of the table: each quantity's cell is `✓`, the named mistake, `✗`
/// or `–` (no answer), with the verdict's sentence as its title.
fn student_row(s: &StudentReport, w: &Words, zh: bool) -> String {
    let mut cells = String::new();
    for v in &s.grade.answers {
        let mark = match (v.correct, v.cause, v.value) {
            (true, ..) => "✓".to_string(),
            (false, Some(c), _) => v.mistake.clone().unwrap_or_else(|| c.id().to_string()),
            (false, None, Some(_)) => "✗".to_string(),
            (false, None, None) => "–".to_string(),
        };
        let class = if v.correct { "right" } else { "wrong" };
        let note = if zh { &v.note.zh } else { &v.note.en };
        cells += &format!(
            "<td class=\"{class}\" data-quantity=\"{}\" title=\"{}\">{}</td>",
            esc(&v.quantity),
            esc(note),
            esc(&mark)
        );
    }
    let copy = s.copy.as_ref().map_or_else(String::new, |c| {
        format!("{} {} {} ({} {})", c.matches, w.copy_of, esc(&c.of), w.row, c.of_row)
    });
    let flagged = if s.copy.is_some() { " class=\"copy\"" } else { "" };
    format!(
        "<tr{flagged} data-student=\"{}\"><td>{}</td><td>{}</td><td class=\"score\">{}</td>{cells}<td>{copy}</td></tr>\n",
        esc(&s.grade.student),
        s.row,
        esc(&s.grade.student),
        s.grade.score
    )
}

/// The report's page.
fn page(ex: &Exercise, r: &ClassReport, scores: &str, mistakes: &str, zh: bool) -> String {
    let w = if zh { &ZH } else { &EN };
    let title = esc(if zh { &ex.title.zh } else { &ex.title.en });
    let mut out = format!(
        "<!doctype html>\n<html lang=\"{}\"><head><meta charset=\"utf-8\">\n<title>{} · {}</title>\n<style>\
body{{font:14px system-ui,sans-serif;margin:2em;color:#222}}table{{border-collapse:collapse}}\
td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}td.right{{background:#e6f2df}}\
td.wrong{{background:#fbe3de}}tr.copy td:first-child{{border-left:4px solid #c51b7d}}\
figure{{margin:1em 0}}</style></head><body>\n<h1>{title}</h1>\n",
        w.lang,
        esc(&r.exercise),
        w.class
    );
    out += &format!(
        "<p id=\"summary\"><span id=\"count\">{}</span> {} · {} <span id=\"mean\">{:.2}</span>/{} · <span id=\"copies\">{}</span> {}</p>\n",
        r.students.len(),
        w.students,
        w.mean,
        r.mean,
        r.total,
        r.copies.len(),
        w.flagged
    );
    out += &format!("<h2>{}</h2>\n<figure>{scores}</figure>\n", w.scores);
    out += &format!("<h2>{}</h2>\n<figure>{mistakes}</figure>\n", w.quantities);
    out += &format!(
        "<table id=\"per-quantity\"><tr><th>{}</th><th>{}</th><th>{}</th><th>{}</th><th>{}</th></tr>\n",
        w.quantity, w.right, w.wrong, w.unanswered, w.mistakes
    );
    for q in &r.per_quantity {
        let named: Vec<String> =
            q.mistakes.iter().map(|m| format!("{} × {}", m.cause.id(), m.count)).collect();
        out += &format!(
            "<tr data-quantity=\"{0}\"><td>{0}</td><td>{1}</td><td>{2}</td><td>{3}</td><td>{4}</td></tr>\n",
            esc(&q.quantity),
            q.right,
            q.wrong,
            q.unanswered,
            esc(&named.join(", "))
        );
    }
    out += "</table>\n";
    out += &format!("<h2>{}</h2>\n<p>{}</p>\n<ul id=\"copy-list\">\n", w.copies, w.rule);
    for s in r.students.iter().filter(|s| s.copy.is_some()) {
        if let Some(c) = &s.copy {
            out += &format!(
                "<li>{} ({} {}): {} {} {} ({} {})</li>\n",
                esc(&s.grade.student),
                w.row,
                s.row,
                c.matches,
                w.copy_of,
                esc(&c.of),
                w.row,
                c.of_row
            );
        }
    }
    if r.copies.is_empty() {
        out += &format!("<li>{}</li>\n", w.no_copies);
    }
    out += "</ul>\n";
    let heads: String = r.quantities.iter().map(|q| format!("<th>{}</th>", esc(q))).collect();
    out += &format!(
        "<h2>{}</h2>\n<table id=\"class-table\"><tr><th>{}</th><th>{}</th><th>{}</th>{heads}<th>{}</th></tr>\n",
        w.table, w.row, w.student, w.score, w.copies
    );
    for s in &r.students {
        out += &student_row(s, w, zh);
    }
    out += "</table>\n";
    out += &format!(
        "<h2>{}</h2>\n<p><a href=\"moodle.csv\">moodle.csv</a> · <a href=\"canvas.csv\">canvas.csv</a> · <a href=\"report.json\">report.json</a></p>\n</body></html>\n",
        w.downloads
    );
    out
}

/// Writes the report into `dir` (created), naming each file on stderr.
pub fn write_report(dir: &Path, ex: &Exercise, report: &ClassReport, zh: bool) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| io_failure(dir, e, true))?;
    let lang = if zh { Lang::Zh } else { Lang::En };
    let (scores, mistakes) = figures(report);
    let scores = svg("scores.svg", |area| draw_scores(area, &scores, lang))?;
    let mistakes = svg("mistakes.svg", |area| draw_mistakes(area, &mistakes, lang))?;
    let json = serde_json::to_string_pretty(report).map_err(crate::json_failure)?;
    let files = [
        ("index.html", page(ex, report, &scores, &mistakes, zh)),
        ("scores.svg", scores.clone()),
        ("mistakes.svg", mistakes.clone()),
        ("moodle.csv", moodle_csv(report)),
        ("canvas.csv", canvas_csv(report)),
        ("report.json", json + "\n"),
    ];
    for (name, text) in files {
        let path = dir.join(name);
        write(&path, text.as_bytes())?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
