//! Messages in two languages. Every user-facing error implements [`Bilingual`]: its
//! `Display` is the English sentence, [`Bilingual::zh`] the Chinese one. Both say what went
//! wrong and what to do about it.

/// A message a student reads, in English (`Display`) and Chinese (`zh`).
pub trait Bilingual: std::fmt::Display {
    /// The same message in Simplified Chinese.
    fn zh(&self) -> String;

    /// A stable machine-readable code (`"mwlog.bad_magic"`), for tests and the page.
    fn code(&self) -> &'static str;
}

/// The message in the language `lang` (`"zh…"` gives Chinese, anything else English).
pub fn localized(message: &dyn Bilingual, lang: &str) -> String {
    if lang.to_ascii_lowercase().starts_with("zh") {
        message.zh()
    } else {
        message.to_string()
    }
}

/// A message in both languages with its stable code, as plain data for reports, JSON and
/// the page (which cannot call [`Bilingual`] methods on a value they receive).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Note {
    /// Stable code, e.g. `"mwlog.truncated_record"`.
    pub code: &'static str,
    /// English.
    pub en: String,
    /// Simplified Chinese.
    pub zh: String,
}

impl Note {
    /// The note for a message.
    pub fn of(message: &dyn Bilingual) -> Note {
        Note { code: message.code(), en: message.to_string(), zh: message.zh() }
    }

    /// A note from its code and two texts.
    pub fn new(code: &'static str, en: impl Into<String>, zh: impl Into<String>) -> Note {
        Note { code, en: en.into(), zh: zh.into() }
    }
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.en)
    }
}
