//! Messages in two languages. Every user-facing error implements [`Bilingual`]: its
//! `Display` is the English sentence, [`Bilingual::zh`] the Chinese one. Both say what went
//! wrong and what to do about it.
//!
//! Every message the core sends (note, warning, verdict reason, unidentifiable-parameter
//! reason, error) reaches reports, JSON and the page in one shape, [`Note`]:
//! `{code, en, zh, params}`, where `params` holds the values the sentence quotes by name.

use std::collections::BTreeMap;
use ts_rs::TS;

/// A value a message quotes: a number or a piece of text.
#[derive(Debug, Clone, PartialEq, serde::Serialize, TS)]
#[serde(untagged)]
pub enum Value {
    /// A number (non-finite numbers become `null` in JSON).
    Number(f64),
    /// Text (a name, a list of names, a short excerpt of the input).
    Text(String),
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Number(v)
    }
}

impl From<usize> for Value {
    fn from(v: usize) -> Self {
        Value::Number(v as f64)
    }
}

impl From<u64> for Value {
    fn from(v: u64) -> Self {
        Value::Number(v as f64)
    }
}

impl From<u32> for Value {
    fn from(v: u32) -> Self {
        Value::Number(f64::from(v))
    }
}

impl From<u8> for Value {
    fn from(v: u8) -> Self {
        Value::Number(f64::from(v))
    }
}

impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::Text(v.to_string())
    }
}

impl From<String> for Value {
    fn from(v: String) -> Self {
        Value::Text(v)
    }
}

/// The values a message quotes, by name.
pub type Params = BTreeMap<&'static str, Value>;

/// `params!{"points" => 5, "params" => 6}`: a [`Params`] map.
#[macro_export]
macro_rules! params {
    ($($name:literal => $value:expr),* $(,)?) => {{
        #[allow(unused_mut)]
        let mut map = $crate::lang::Params::new();
        $(map.insert($name, $crate::lang::Value::from($value));)*
        map
    }};
}

/// A message a student reads, in English (`Display`) and Chinese (`zh`).
pub trait Bilingual: std::fmt::Display {
    /// The same message in Simplified Chinese.
    fn zh(&self) -> String;

    /// A stable machine-readable code (`"mwlog.bad_magic"`), for tests and the page.
    fn code(&self) -> &'static str;

    /// The values the message quotes, by name (none by default).
    fn params(&self) -> Params {
        Params::new()
    }
}

/// The message in the language `lang` (`"zh…"` gives Chinese, anything else English).
pub fn localized(message: &dyn Bilingual, lang: &str) -> String {
    if lang.to_ascii_lowercase().starts_with("zh") {
        message.zh()
    } else {
        message.to_string()
    }
}

/// A message in both languages with its stable code and the values it quotes, as plain
/// data for reports, JSON and the page (which cannot call [`Bilingual`] methods on a value
/// they receive).
#[derive(Debug, Clone, PartialEq, serde::Serialize, TS)]
pub struct Note {
    /// Stable code, e.g. `"mwlog.truncated_record"`.
    pub code: &'static str,
    /// English.
    pub en: String,
    /// Simplified Chinese.
    pub zh: String,
    /// The values the sentence quotes, by name (`{"points": 5, "params": 6}`).
    pub params: Params,
}

impl Note {
    /// The note for a message.
    pub fn of(message: &dyn Bilingual) -> Note {
        Note { code: message.code(), en: message.to_string(), zh: message.zh(), params: message.params() }
    }

    /// A note from its code and two texts, quoting nothing.
    pub fn new(code: &'static str, en: impl Into<String>, zh: impl Into<String>) -> Note {
        Note { code, en: en.into(), zh: zh.into(), params: Params::new() }
    }

    /// The note with the values its sentence quotes.
    pub fn with(mut self, params: Params) -> Note {
        self.params = params;
        self
    }
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.en)
    }
}

/// At most `max` characters of `text` for a message, with anything unprintable (control
/// characters but the tab, replacement characters from invalid UTF-8) shown as `·` and `…`
/// when cut:
/// a message quotes a short readable excerpt of the input, never raw bytes.
pub fn excerpt(text: &str, max: usize) -> String {
    let mut out: String = text
        .chars()
        .take(max)
        .map(|c| if (c.is_control() && c != '\t') || c == char::REPLACEMENT_CHARACTER { '·' } else { c })
        .collect();
    if text.chars().nth(max).is_some() {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn excerpts_are_short_and_printable() {
        assert_eq!(excerpt("CAL_ACC0_XOFF", 60), "CAL_ACC0_XOFF");
        assert_eq!(excerpt("MWLOGV01\u{3}\u{2}\0\u{fffd}x", 60), "MWLOGV01····x");
        assert_eq!(excerpt("abcdef", 3), "abc…");
    }

    #[test]
    fn notes_carry_their_quoted_values() {
        let n =
            Note::new("x.y", "5 points", "5 个点").with(crate::params! {"points" => 5usize, "what" => "kx"});
        assert_eq!(n.params["points"], Value::Number(5.0));
        assert_eq!(n.params["what"], Value::Text("kx".into()));
    }
}
