//! Reading an exercise from its JSON tree ([`Exercise::from_json`]): every problem an
//! [`ExerciseError`] that names the field by its path (`quantities[2].tolerance`).

use std::collections::BTreeMap;

use crate::exercise::json::Json;
use crate::exercise::spec::{
    DataSource, Exercise, ExerciseError, Experiment, Mistake, MistakeRule, Quantity, Text, EXPERIMENTS,
};
use crate::px4::Undo;

fn bad(field: &str, en: impl Into<String>, zh: impl Into<String>) -> ExerciseError {
    ExerciseError::BadValue { field: field.to_string(), en: en.into(), zh: zh.into() }
}

fn path(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// An object's members, refusing keys outside `allowed` (a misspelt key would otherwise be
/// silently ignored).
fn object<'a>(value: &'a Json, field: &str, allowed: &[&str]) -> Result<&'a [(String, Json)], ExerciseError> {
    let Json::Object(members) = value else {
        return Err(wrong(field, value, ("an object", "对象")));
    };
    if let Some((key, _)) = members.iter().find(|(k, _)| !allowed.contains(&k.as_str())) {
        // A key "" (found by fuzzing) is named too: an empty path would name nothing.
        let key = if key.is_empty() { "(empty)" } else { key };
        return Err(ExerciseError::UnknownField { field: path(field, key), expected: allowed.join(", ") });
    }
    Ok(members)
}

fn wrong(field: &str, value: &Json, expected: (&'static str, &'static str)) -> ExerciseError {
    ExerciseError::WrongType { field: field.to_string(), expected, found: value.kind() }
}

fn member<'a>(value: &'a Json, parent: &str, key: &str) -> Result<&'a Json, ExerciseError> {
    value.get(key).ok_or_else(|| ExerciseError::Missing { field: path(parent, key) })
}

fn text_of(value: &Json, field: &str) -> Result<String, ExerciseError> {
    match value {
        Json::String(s) if !s.trim().is_empty() => Ok(s.clone()),
        Json::String(_) => Err(bad(field, "it is empty; write the text", "内容为空；请填写文字")),
        other => Err(wrong(field, other, ("text", "文本"))),
    }
}

fn string(value: &Json, parent: &str, key: &str) -> Result<String, ExerciseError> {
    text_of(member(value, parent, key)?, &path(parent, key))
}

fn number(value: &Json, field: &str) -> Result<f64, ExerciseError> {
    match value {
        Json::Number(x) if x.is_finite() => Ok(*x),
        other => Err(wrong(field, other, ("a number", "数字"))),
    }
}

fn bilingual(value: &Json, field: &str) -> Result<Text, ExerciseError> {
    object(value, field, &["en", "zh"])?;
    Ok(Text { en: string(value, field, "en")?, zh: string(value, field, "zh")? })
}

/// `host[:port]`: dot-separated labels of letters, digits and `-` (or `[IPv6]`), and a port
/// of digits.
fn host_and_port(rest: &str) -> bool {
    let (host, port) = match rest.rsplit_once(':') {
        Some((h, p)) if !h.is_empty() && !h.ends_with(':') && (!h.starts_with('[') || h.ends_with(']')) => {
            (h, Some(p))
        }
        _ => (rest, None),
    };
    let port_ok = port.is_none_or(|p| !p.is_empty() && p.len() <= 5 && p.bytes().all(|b| b.is_ascii_digit()));
    let host_ok = if let Some(v6) = host.strip_prefix('[').and_then(|h| h.strip_suffix(']')) {
        !v6.is_empty() && v6.chars().all(|c| c.is_ascii_hexdigit() || c == ':')
    } else {
        host.split('.').all(|label| {
            !label.is_empty()
                && !label.starts_with('-')
                && label.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
        })
    };
    port_ok && host_ok
}

/// `scheme://host[:port]`, http or https, nothing after it: what `postMessage` takes.
fn origin(value: &Json, field: &str) -> Result<String, ExerciseError> {
    let text = text_of(value, field)?;
    let rest = text.strip_prefix("https://").or_else(|| text.strip_prefix("http://"));
    if !rest.is_some_and(host_and_port) {
        return Err(bad(
            field,
            format!("{text:?} is not an origin; write the course site's scheme and host only, e.g. \"https://course.example.edu\" (never \"*\")"),
            format!("{text:?} 不是一个源（origin）；只写课程网站的协议和主机名，例如 \"https://course.example.edu\"（不能写 \"*\"）"),
        ));
    }
    Ok(text)
}

fn quantity(value: &Json, field: &str, experiment: Experiment) -> Result<Quantity, ExerciseError> {
    object(value, field, &["name", "tolerance", "record"])?;
    let name = string(value, field, "name")?;
    let names = experiment.quantities();
    if !names.contains(&name.as_str()) {
        let list = names.join(", ");
        return Err(bad(
            &path(field, "name"),
            format!("{name:?} is not a quantity of the {} experiment; choose one of {list}", experiment.id()),
            format!("{name:?} 不是 {} 实验的量；请从 {list} 中选择", experiment.id()),
        ));
    }
    let tolerance = number(member(value, field, "tolerance")?, &path(field, "tolerance"))?;
    if tolerance <= 0.0 {
        return Err(bad(
            &path(field, "tolerance"),
            format!("{tolerance} is not a tolerance; it must be a positive number in the quantity's unit"),
            format!("{tolerance} 不是有效的容差；应为正数，单位与该量相同"),
        ));
    }
    let angle = matches!(name.as_str(), "pitch" | "roll");
    let record = match value.get("record") {
        None if angle => return Err(ExerciseError::Missing { field: path(field, "record") }),
        None => None,
        Some(r) if !angle => {
            let _ = r;
            return Err(bad(
                &path(field, "record"),
                format!("only pitch and roll are read at a record, not {name}; remove \"record\""),
                format!("只有 pitch 和 roll 取自某条记录，{name} 不是；请删除 \"record\""),
            ));
        }
        Some(r) => {
            let n = number(r, &path(field, "record"))?;
            if n < 1.0 || n.fract() != 0.0 || n > 1e9 {
                return Err(bad(
                    &path(field, "record"),
                    format!("{n} is not a record number; records are counted from 1"),
                    format!("{n} 不是记录编号；记录从 1 开始编号"),
                ));
            }
            Some(n as usize)
        }
    };
    Ok(Quantity { name, tolerance, record })
}

fn data_source(value: &Json, field: &str) -> Result<DataSource, ExerciseError> {
    let source = string(value, field, "source")?;
    match source.as_str() {
        "simulator" => {
            object(value, field, &["source"])?;
            Ok(DataSource::Simulator)
        }
        "course" => {
            object(value, field, &["source", "file", "cal"])?;
            let file = string(value, field, "file")?;
            let mut cal = BTreeMap::new();
            if let Some(c) = value.get("cal") {
                let cal_field = path(field, "cal");
                let Json::Object(members) = c else {
                    return Err(wrong(&cal_field, c, ("an object", "对象")));
                };
                for (name, v) in members {
                    if !name.starts_with("CAL_") {
                        return Err(bad(
                            &path(&cal_field, name),
                            "a PX4 calibration parameter's name starts with CAL_ (CAL_ACC0_XOFF, …)",
                            "PX4 标定参数名以 CAL_ 开头（CAL_ACC0_XOFF 等）",
                        ));
                    }
                    cal.insert(name.clone(), number(v, &path(&cal_field, name))?);
                }
            }
            Ok(DataSource::Course { file, cal })
        }
        "recording" => {
            object(value, field, &["source"])?;
            Ok(DataSource::Recording)
        }
        other => Err(bad(
            &path(field, "source"),
            format!("{other:?} is not a data source; choose \"simulator\", \"course\" or \"recording\""),
            format!("{other:?} 不是数据来源；请选择 \"simulator\"、\"course\" 或 \"recording\""),
        )),
    }
}

const TOP: &[&str] =
    &["id", "title", "statement", "experiment", "data", "undo", "quantities", "hints", "mistakes", "origin"];

/// The built-in mistakes' names, which an exercise's own may not take.
const BUILT_IN_CAUSES: &[&str] = &[
    "sign",
    "swapped",
    "g_one",
    "g_nine",
    "gauss",
    "not_undone",
    "course_sign",
    "radians",
    "degrees",
    "acc_not_calibrated",
    "exercise",
];

/// The way a mistake computes its answers: `key` is `g`, `undo` or `factor`, `at` its path.
fn rule(value: &Json, at: &str, key: &str, ex: &Exercise) -> Result<MistakeRule, ExerciseError> {
    let rule = match (key, value.get(key)) {
        ("g", Some(g)) => {
            let g = number(g, at)?;
            if ex.experiment != Experiment::AccBasic || g <= 0.0 {
                return Err(bad(
                    at,
                    "another g is a mistake of the acc-basic experiment only, and a positive number (m/s²)",
                    "另一个 g 只适用于 acc-basic 实验，且应为正数（m/s²）",
                ));
            }
            MistakeRule::G(g)
        }
        ("undo", Some(Json::Null)) => MistakeRule::Undo(None),
        ("undo", Some(u)) => MistakeRule::Undo(Some(convention(u, at)?)),
        (_, Some(f)) => {
            let f = number(f, at)?;
            if f == 0.0 || f == 1.0 {
                return Err(bad(at, "a factor of 0 or 1 is no mistake; give the factor the mistake multiplies the right value by", "因子为 0 或 1 不构成错误；请给出该错误使正确值乘以的因子"));
            }
            MistakeRule::Factor(f)
        }
        _ => return Err(ExerciseError::Missing { field: at.to_string() }),
    };
    Ok(rule)
}

/// One of the exercise's own mistakes, `mistakes[i]`: an id, a text, exactly one of `g`,
/// `undo`, `factor`, and optionally the quantities it concerns.
fn mistake(value: &Json, field: &str, ex: &Exercise) -> Result<Mistake, ExerciseError> {
    object(value, field, &["id", "text", "g", "undo", "factor", "quantities"])?;
    let id = string(value, field, "id")?;
    if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        || id.len() > 32
        || BUILT_IN_CAUSES.contains(&id.as_str())
    {
        return Err(bad(
            &path(field, "id"),
            format!(
                "{id:?} must be letters, digits and _ (at most 32), and not a built-in mistake's name ({})",
                BUILT_IN_CAUSES.join(", ")
            ),
            format!(
                "{id:?} 只能包含字母、数字和 _（最多 32 个），且不能与内置错误同名（{}）",
                BUILT_IN_CAUSES.join("、")
            ),
        ));
    }
    let text = bilingual(member(value, field, "text")?, &path(field, "text"))?;
    let rules: Vec<&str> = ["g", "undo", "factor"].into_iter().filter(|k| value.get(k).is_some()).collect();
    if rules.len() != 1 {
        return Err(bad(
            field,
            "say how the mistake computes its answers with exactly one of \"g\" (another g), \"undo\" (\"course\", \"px4\" or null: not undone) or \"factor\" (the right value times it)",
            "请用且只用 \"g\"（另一个 g）、\"undo\"（\"course\"、\"px4\" 或 null：未撤销）或 \"factor\"（正确值乘以它）之一说明该错误如何得出答案",
        ));
    }
    let (key, at) = (rules[0], path(field, rules[0]));
    let rule = rule(value, &at, key, ex)?;
    if matches!(rule, MistakeRule::Undo(_)) && (ex.experiment == Experiment::GyroBasic) {
        return Err(bad(
            &at,
            "the whole IMU's session is raw: there is no PX4 calibration to undo",
            "整个 IMU 的数据是原始读数：没有需要撤销的 PX4 标定",
        ));
    }
    let quantities = match value.get("quantities") {
        None => ex.quantities.iter().map(|q| q.name.clone()).collect(),
        Some(Json::Array(items)) => {
            let mut names = Vec::new();
            for (i, item) in items.iter().enumerate() {
                let at = format!("{field}.quantities[{i}]");
                let name = text_of(item, &at)?;
                if ex.quantity(&name).is_none() {
                    return Err(bad(
                        &at,
                        format!("{name:?} is not a quantity this exercise asks for"),
                        format!("{name:?} 不是本练习要求的量"),
                    ));
                }
                names.push(name);
            }
            names
        }
        Some(other) => return Err(wrong(&path(field, "quantities"), other, ("a list", "列表"))),
    };
    Ok(Mistake { id, text, rule, quantities })
}

/// The convention of `undo` (optional; the course's by default).
fn undo_of(value: &Json) -> Result<Undo, ExerciseError> {
    value.get("undo").map_or(Ok(Undo::Course), |u| convention(u, "undo"))
}

/// `"course"` or `"px4"`, at `field`.
fn convention(value: &Json, field: &str) -> Result<Undo, ExerciseError> {
    match text_of(value, field)?.as_str() {
        "course" => Ok(Undo::Course),
        "px4" => Ok(Undo::Px4),
        other => Err(bad(
            field,
            format!("{other:?} is not a convention; choose \"course\" or \"px4\""),
            format!("{other:?} 不是撤销约定；请选择 \"course\" 或 \"px4\""),
        )),
    }
}

/// The entries of the list `name`, each read as `name[i]`; an entry whose `key` (the field
/// `key_field`) an earlier one has is refused with `twice`'s words after it.
fn unique<T>(
    items: &[Json],
    name: &str,
    key_field: &str,
    read: impl Fn(&Json, &str) -> Result<T, ExerciseError>,
    key: impl Fn(&T) -> &String,
    twice: (&str, &str),
) -> Result<Vec<T>, ExerciseError> {
    let mut out: Vec<T> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let field = format!("{name}[{i}]");
        let entry = read(item, &field)?;
        let k = key(&entry);
        if out.iter().any(|p| key(p) == k) {
            let (en, zh) = twice;
            return Err(bad(&format!("{field}.{key_field}"), format!("{k} {en}"), format!("{k} {zh}")));
        }
        out.push(entry);
    }
    Ok(out)
}

/// The exercise's own mistakes (`mistakes`, optional), each named once.
fn mistakes(value: &Json, ex: &Exercise) -> Result<Vec<Mistake>, ExerciseError> {
    let items = match value.get("mistakes") {
        None => return Ok(Vec::new()),
        Some(Json::Array(items)) => items,
        Some(other) => return Err(wrong("mistakes", other, ("a list", "列表"))),
    };
    let read = |item: &Json, field: &str| mistake(item, field, ex);
    unique(items, "mistakes", "id", read, |m| &m.id, ("is named twice", "重复出现"))
}

impl Exercise {
    /// Reads and checks an exercise (the schema is in the module docs).
    pub fn from_json(value: &Json) -> Result<Exercise, ExerciseError> {
        object(value, "", TOP).map_err(|e| match e {
            ExerciseError::WrongType { found, .. } => ExerciseError::WrongType {
                field: "(the whole file)".to_string(),
                expected: ("an object", "对象"),
                found,
            },
            other => other,
        })?;
        let id = string(value, "", "id")?;
        if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') || id.len() > 64 {
            return Err(bad(
                "id",
                format!("{id:?} may hold only letters, digits, - and _ (at most 64)"),
                format!("{id:?} 只能包含字母、数字、- 和 _（最多 64 个）"),
            ));
        }
        let title = bilingual(member(value, "", "title")?, "title")?;
        let statement = bilingual(member(value, "", "statement")?, "statement")?;
        let experiment = match string(value, "", "experiment")?.as_str() {
            "acc-basic" => Experiment::AccBasic,
            "acc-g" => Experiment::AccG,
            "mag-design" => Experiment::MagDesign,
            "gyro-basic" => Experiment::GyroBasic,
            other => {
                let list = EXPERIMENTS.join(", ");
                return Err(bad(
                    "experiment",
                    format!("{other:?} is not an experiment; choose one of {list}"),
                    format!("{other:?} 不是实验名；请从 {list} 中选择"),
                ));
            }
        };
        let data = data_source(member(value, "", "data")?, "data")?;
        if data == DataSource::Recording && experiment == Experiment::GyroBasic {
            return Err(bad(
                "data.source",
                "the student's own recording is the course logger's .bin of an accelerometer or magnetometer experiment, not the whole IMU's session",
                "学生自己的记录是课程记录器为加速度计或磁力计实验写的 .bin，不是整个 IMU 的数据",
            ));
        }
        let undo = undo_of(value)?;
        let list = member(value, "", "quantities")?;
        let Json::Array(items) = list else { return Err(wrong("quantities", list, ("a list", "列表"))) };
        if items.is_empty() {
            return Err(bad(
                "quantities",
                "the list is empty; ask for at least one quantity",
                "列表为空；至少要求一个量",
            ));
        }
        let read = |item: &Json, field: &str| quantity(item, field, experiment);
        let twice = ("is asked for twice; each answer has one input", "出现了两次；每个答案只有一个输入框");
        let quantities = unique(items, "quantities", "name", read, |q| &q.name, twice)?;
        let hints = match value.get("hints") {
            None => Vec::new(),
            Some(Json::Array(items)) => items
                .iter()
                .enumerate()
                .map(|(i, h)| bilingual(h, &format!("hints[{i}]")))
                .collect::<Result<_, _>>()?,
            Some(other) => return Err(wrong("hints", other, ("a list", "列表"))),
        };
        let origin = value.get("origin").map(|o| origin(o, "origin")).transpose()?;
        let mut ex = Exercise {
            id,
            title,
            statement,
            experiment,
            data,
            undo,
            quantities,
            hints,
            mistakes: Vec::new(),
            origin,
        };
        ex.mistakes = mistakes(value, &ex)?;
        Ok(ex)
    }
}
