//! The canonical text of an exercise file ([`Exercise::to_json_text`]): what the page's
//! exercise form downloads and `calib exercise check --print` prints, so that an exercise
//! written on the page is byte for byte what `calib` reads back and writes again.
//!
//! One layout, the built-in files' (`web/exercises/*.json`, which a test holds to it): the
//! reader's key order (`id`, `title`, `statement`, `experiment`, `data`, `undo`,
//! `quantities`, `hints`, `mistakes`, `origin`), two spaces of indent, `title` and
//! `statement` one language a line, `data` on one line for the simulator and one member a
//! line for a course file (its `cal` sorted by name, one a line), one line per quantity
//! (`name`, `record`, `tolerance`), hint and mistake (`id`, `text`, the rule, `quantities`),
//! and a line feed at the end. What the reader takes as its default is left out: `undo`
//! when it is the course's, `hints` and `mistakes` when there are none, `origin` when
//! none is named, and a mistake's `quantities` when they are all the exercise asks, in its
//! order. Text is written as it is (UTF-8, only `"`, `\` and control characters escaped);
//! numbers in the shortest digits that read back to the same value, positional where
//! JavaScript's `String(x)` is (`0.000003`), with an exponent elsewhere (`1e-7`, `1e21`).

use std::fmt::Write as _;

use super::spec::{DataSource, Exercise, Mistake, MistakeRule, Quantity, Text};
use crate::px4::Undo;

/// A JSON string: the text in quotes, `"`, `\` and the control characters escaped.
fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            c if u32::from(c) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A finite number in the shortest digits that read back to `x`: positional from 10⁻⁶ to
/// below 10²¹, as JavaScript's `String(x)` is, with an exponent outside (`1e21`, where
/// JavaScript writes `1e+21`); −0 as 0.
fn number(x: f64) -> String {
    let exp = format!("{x:e}");
    let e: i32 = exp.rsplit_once('e').and_then(|(_, e)| e.parse().ok()).unwrap_or(0);
    if x == 0.0 {
        // −0 too, as JavaScript writes it.
        "0".to_string()
    } else if (-6..21).contains(&e) {
        format!("{x}")
    } else {
        exp
    }
}

/// `{ "en": …, "zh": … }` on one line.
fn text_inline(t: &Text) -> String {
    format!("{{ \"en\": {}, \"zh\": {} }}", string(&t.en), string(&t.zh))
}

/// `{` the language a line `}`, at the top level.
fn text_block(t: &Text) -> String {
    format!("{{\n    \"en\": {},\n    \"zh\": {}\n  }}", string(&t.en), string(&t.zh))
}

/// A list of one-line entries, one a line; `[]` when empty.
fn list(items: impl IntoIterator<Item = String>) -> String {
    let lines: Vec<String> = items.into_iter().map(|i| format!("    {i}")).collect();
    if lines.is_empty() {
        "[]".to_string()
    } else {
        format!("[\n{}\n  ]", lines.join(",\n"))
    }
}

fn undo(u: Undo) -> &'static str {
    match u {
        Undo::Course => "\"course\"",
        Undo::Px4 => "\"px4\"",
    }
}

fn data(d: &DataSource) -> String {
    match d {
        DataSource::Simulator => "{ \"source\": \"simulator\" }".to_string(),
        DataSource::Recording => "{ \"source\": \"recording\" }".to_string(),
        DataSource::Course { file, cal } => {
            let cal = if cal.is_empty() {
                "{}".to_string()
            } else {
                let lines: Vec<String> =
                    cal.iter().map(|(k, v)| format!("      {}: {}", string(k), number(*v))).collect();
                format!("{{\n{}\n    }}", lines.join(",\n"))
            };
            format!(
                "{{\n    \"source\": \"course\",\n    \"file\": {},\n    \"cal\": {cal}\n  }}",
                string(file)
            )
        }
    }
}

fn quantity(q: &Quantity) -> String {
    let record = q.record.map(|r| format!(", \"record\": {r}")).unwrap_or_default();
    format!("{{ \"name\": {}{record}, \"tolerance\": {} }}", string(&q.name), number(q.tolerance))
}

fn mistake(m: &Mistake, ex: &Exercise) -> String {
    let rule = match m.rule {
        MistakeRule::G(g) => format!("\"g\": {}", number(g)),
        MistakeRule::Undo(None) => "\"undo\": null".to_string(),
        MistakeRule::Undo(Some(u)) => format!("\"undo\": {}", undo(u)),
        MistakeRule::Factor(f) => format!("\"factor\": {}", number(f)),
    };
    let all = m.quantities.iter().eq(ex.quantities.iter().map(|q| &q.name));
    let quantities = if all {
        String::new()
    } else {
        let names: Vec<String> = m.quantities.iter().map(|n| string(n)).collect();
        format!(", \"quantities\": [{}]", names.join(", "))
    };
    format!("{{ \"id\": {}, \"text\": {}, {rule}{quantities} }}", string(&m.id), text_inline(&m.text))
}

impl Exercise {
    /// The exercise's file in the one layout of the module docs: [`Exercise::from_json`]
    /// reads it back to the same exercise, and this of that is the same text.
    pub fn to_json_text(&self) -> String {
        let mut members = vec![
            ("id", string(&self.id)),
            ("title", text_block(&self.title)),
            ("statement", text_block(&self.statement)),
            ("experiment", string(self.experiment.id())),
            ("data", data(&self.data)),
        ];
        if self.undo != Undo::Course {
            members.push(("undo", undo(self.undo).to_string()));
        }
        members.push(("quantities", list(self.quantities.iter().map(quantity))));
        if !self.hints.is_empty() {
            members.push(("hints", list(self.hints.iter().map(text_inline))));
        }
        if !self.mistakes.is_empty() {
            members.push(("mistakes", list(self.mistakes.iter().map(|m| mistake(m, self)))));
        }
        if let Some(origin) = &self.origin {
            members.push(("origin", string(origin)));
        }
        let lines: Vec<String> = members.into_iter().map(|(k, v)| format!("  \"{k}\": {v}")).collect();
        format!("{{\n{}\n}}\n", lines.join(",\n"))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use std::collections::BTreeMap;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use proptest::prelude::*;

    use super::super::{builtin, json::Json, Experiment, BUILTIN};
    use super::*;

    fn read(text: &str) -> Exercise {
        let tree: Json = serde_json::from_str(text).unwrap();
        Exercise::from_json(&tree).unwrap_or_else(|e| panic!("{e:?} in\n{text}"))
    }

    /// The writer's text reads back to the exercise, and writing that gives the same text.
    fn round_trip(e: &Exercise) -> String {
        let text = e.to_json_text();
        let back = read(&text);
        assert_eq!(&back, e, "read back from\n{text}");
        assert_eq!(back.to_json_text(), text);
        text
    }

    fn both(en: &str, zh: &str) -> Text {
        Text { en: en.to_string(), zh: zh.to_string() }
    }

    #[test]
    fn the_built_in_files_are_the_writers_text() {
        for (id, text) in BUILTIN {
            assert_eq!(
                read(text).to_json_text(),
                text,
                "web/exercises/{id}.json is not in the canonical layout"
            );
        }
    }

    #[test]
    fn numbers_are_written_in_their_shortest_digits() {
        let cases = [
            (0.002, "0.002"),
            (0.000003, "0.000003"),
            (1e-7, "1e-7"),
            (7251.0, "7251"),
            (-0.006, "-0.006"),
            (-0.0, "0"),
            (0.1 + 0.2, "0.30000000000000004"),
            (123456.789, "123456.789"),
            (1e20, "100000000000000000000"),
            (1e21, "1e21"),
            (-2.5e-300, "-2.5e-300"),
            (f64::MAX, "1.7976931348623157e308"),
        ];
        for (x, text) in cases {
            assert_eq!(number(x), text);
            assert_eq!(serde_json::from_str::<f64>(text).unwrap(), x, "{text} reads back");
        }
    }

    #[test]
    fn text_is_escaped_only_where_json_must() {
        assert_eq!(
            string("a \"b\" \\ c\n\td\r\u{8}\u{c}\u{1}\u{1f} 标定 − \u{2028}"),
            "\"a \\\"b\\\" \\\\ c\\n\\td\\r\\b\\f\\u0001\\u001f 标定 − \u{2028}\""
        );
    }

    /// An exercise with every field the reader takes: a course file with CAL values, PX4's
    /// convention, an angle at a record, hints, a mistake of each kind, an origin.
    fn everything() -> Exercise {
        let mut e = read(builtin("acc-g").unwrap());
        e.id = "week_7-course".to_string();
        e.title = both("A \"quoted\" title \\ with a backslash", "带“引号”的标题");
        e.statement = both("Two lines:\nthe second\twith a tab.", "两行：\n第二行。");
        e.data = DataSource::Course {
            file: "e_acc1_A.bin".to_string(),
            cal: BTreeMap::from([
                ("CAL_ACC0_XOFF".to_string(), -0.006),
                ("CAL_ACC0_XSCALE".to_string(), 0.992),
            ]),
        };
        e.undo = Undo::Px4;
        e.quantities.truncate(2);
        e.quantities.push(Quantity { name: "pitch".to_string(), tolerance: 0.5, record: Some(7251) });
        e.hints = vec![both("one", "一")];
        let m = |id: &str, rule, quantities: &[&str]| Mistake {
            id: id.to_string(),
            text: both(&format!("{id} en"), &format!("{id} 中文")),
            rule,
            quantities: quantities.iter().map(|q| q.to_string()).collect(),
        };
        e.mistakes = vec![
            m("not_at_all", MistakeRule::Undo(None), &["K_x", "K_y", "pitch"]),
            m("course_way", MistakeRule::Undo(Some(Undo::Course)), &["K_y"]),
            m("milli", MistakeRule::Factor(1000.0), &["pitch", "K_x"]),
            m("none", MistakeRule::Factor(-1.0), &[]),
        ];
        e.origin = Some("https://course.example.edu:8443".to_string());
        e
    }

    #[test]
    fn every_field_is_written_back_in_the_one_layout() {
        let text = round_trip(&everything());
        let want = r#"{
  "id": "week_7-course",
  "title": {
    "en": "A \"quoted\" title \\ with a backslash",
    "zh": "带“引号”的标题"
  },
  "statement": {
    "en": "Two lines:\nthe second\twith a tab.",
    "zh": "两行：\n第二行。"
  },
  "experiment": "acc-g",
  "data": {
    "source": "course",
    "file": "e_acc1_A.bin",
    "cal": {
      "CAL_ACC0_XOFF": -0.006,
      "CAL_ACC0_XSCALE": 0.992
    }
  },
  "undo": "px4",
  "quantities": [
    { "name": "K_x", "tolerance": 0.002 },
    { "name": "K_y", "tolerance": 0.002 },
    { "name": "pitch", "record": 7251, "tolerance": 0.5 }
  ],
  "hints": [
    { "en": "one", "zh": "一" }
  ],
  "mistakes": [
    { "id": "not_at_all", "text": { "en": "not_at_all en", "zh": "not_at_all 中文" }, "undo": null },
    { "id": "course_way", "text": { "en": "course_way en", "zh": "course_way 中文" }, "undo": "course", "quantities": ["K_y"] },
    { "id": "milli", "text": { "en": "milli en", "zh": "milli 中文" }, "factor": 1000, "quantities": ["pitch", "K_x"] },
    { "id": "none", "text": { "en": "none en", "zh": "none 中文" }, "factor": -1, "quantities": [] }
  ],
  "origin": "https://course.example.edu:8443"
}
"#;
        assert_eq!(text, want);
        // A course file without CAL values, another g, no hints.
        let mut e = read(builtin("acc-basic").unwrap());
        e.data = DataSource::Course { file: "x.mat".to_string(), cal: BTreeMap::new() };
        e.hints.clear();
        e.mistakes = vec![Mistake {
            id: "g_ten".to_string(),
            text: both("g = 10", "g = 10"),
            rule: MistakeRule::G(10.0),
            quantities: vec!["K_x".to_string()],
        }];
        let text = round_trip(&e);
        assert!(text.contains(
            "  \"data\": {\n    \"source\": \"course\",\n    \"file\": \"x.mat\",\n    \"cal\": {}\n  },\n"
        ));
        assert!(text.contains("\"g\": 10, \"quantities\": [\"K_x\"] }\n  ]\n}\n") && !text.contains("hints"));
    }

    // ---- any exercise the reader accepts: written, read back, the same

    const EXPERIMENTS: [Experiment; 4] =
        [Experiment::AccBasic, Experiment::AccG, Experiment::MagDesign, Experiment::GyroBasic];

    /// Text with something visible in it, and the characters JSON escapes.
    fn any_text() -> impl Strategy<Value = String> {
        let special = prop::sample::select(vec![
            "\"", "\\", "\n", "\t", "\r", "\u{1}", "\u{7f}", "标定", "−", "\u{2028}", "😀",
        ]);
        ("[ -~]{0,6}", special, any::<String>())
            .prop_map(|(a, b, c)| format!("{a}{b}{c}"))
            .prop_filter("visible", |s| !s.trim().is_empty())
    }

    fn any_both() -> impl Strategy<Value = Text> {
        (any_text(), any_text()).prop_map(|(en, zh)| Text { en, zh })
    }

    fn finite() -> impl Strategy<Value = f64> {
        prop_oneof![
            any::<f64>().prop_filter("finite", |x| x.is_finite()),
            (-100_000i64..100_000, 0i32..9).prop_map(|(m, e)| m as f64 / 10f64.powi(e)),
        ]
    }

    fn positive() -> impl Strategy<Value = f64> {
        finite().prop_map(f64::abs).prop_filter("positive", |x| *x > 0.0)
    }

    fn data_source() -> impl Strategy<Value = DataSource> {
        prop_oneof![
            Just(DataSource::Simulator),
            Just(DataSource::Recording),
            (any_text(), prop::collection::btree_map("CAL_[A-Z0-9_]{1,12}", finite(), 0..6))
                .prop_map(|(file, cal)| DataSource::Course { file, cal }),
        ]
    }

    fn rule(experiment: Experiment) -> BoxedStrategy<MistakeRule> {
        let factor =
            finite().prop_filter("a mistake", |f| *f != 0.0 && *f != 1.0).prop_map(MistakeRule::Factor);
        let undo =
            prop::sample::select(vec![None, Some(Undo::Course), Some(Undo::Px4)]).prop_map(MistakeRule::Undo);
        match experiment {
            Experiment::AccBasic => prop_oneof![factor, undo, positive().prop_map(MistakeRule::G)].boxed(),
            Experiment::GyroBasic => factor.boxed(),
            _ => prop_oneof![factor, undo].boxed(),
        }
    }

    /// The quantities asked (a shuffled part of the experiment's) with their tolerances.
    fn quantities(experiment: Experiment) -> impl Strategy<Value = Vec<Quantity>> {
        let names: Vec<&'static str> = experiment.quantities().to_vec();
        let n = names.len();
        prop::sample::subsequence(names, 1..=n).prop_shuffle().prop_flat_map(|names| {
            let k = names.len();
            prop::collection::vec((positive(), 1usize..1_000_000_000), k).prop_map(move |values| {
                names
                    .iter()
                    .zip(values)
                    .map(|(name, (tolerance, record))| Quantity {
                        name: name.to_string(),
                        tolerance,
                        record: matches!(*name, "pitch" | "roll").then_some(record),
                    })
                    .collect()
            })
        })
    }

    fn mistakes(experiment: Experiment, asked: Vec<String>) -> impl Strategy<Value = Vec<Mistake>> {
        let n = asked.len();
        let one =
            (any_both(), rule(experiment), prop::sample::subsequence(asked.clone(), 0..=n), any::<bool>());
        prop::collection::vec(one, 0..4).prop_map(move |ms| {
            ms.into_iter()
                .enumerate()
                .map(|(i, (text, rule, part, all))| Mistake {
                    id: format!("own_{i}"),
                    text,
                    rule,
                    quantities: if all { asked.clone() } else { part },
                })
                .collect()
        })
    }

    fn origin() -> impl Strategy<Value = Option<String>> {
        let host = ("https?", "[a-z0-9]{1,8}(\\.[a-z0-9][a-z0-9-]{0,6})?", prop::option::of(any::<u16>()));
        prop::option::of(host.prop_map(|(scheme, host, port)| {
            format!("{scheme}://{host}{}", port.map(|p| format!(":{p}")).unwrap_or_default())
        }))
    }

    fn exercise() -> impl Strategy<Value = Exercise> {
        let head = ("[A-Za-z0-9_-]{1,64}", any_both(), any_both(), data_source(), any::<bool>());
        let tail = (prop::collection::vec(any_both(), 0..3), origin());
        (prop::sample::select(EXPERIMENTS.to_vec()), head, tail).prop_flat_map(
            |(experiment, (id, title, statement, data, px4), (hints, origin))| {
                quantities(experiment).prop_flat_map(move |quantities| {
                    let asked: Vec<String> = quantities.iter().map(|q| q.name.clone()).collect();
                    let e = Exercise {
                        id: id.clone(),
                        title: title.clone(),
                        statement: statement.clone(),
                        experiment,
                        // The whole IMU's session is always simulated.
                        data: match (&data, experiment) {
                            (DataSource::Recording, Experiment::GyroBasic) => DataSource::Simulator,
                            _ => data.clone(),
                        },
                        undo: if px4 { Undo::Px4 } else { Undo::Course },
                        quantities,
                        hints: hints.clone(),
                        mistakes: Vec::new(),
                        origin: origin.clone(),
                    };
                    mistakes(experiment, asked).prop_map(move |mistakes| Exercise { mistakes, ..e.clone() })
                })
            },
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn any_exercise_reads_back_from_its_text(e in exercise()) {
            round_trip(&e);
        }
    }
}
