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

/// A message in both languages, as plain data for reports, JSON and the page.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Message {
    pub en: String,
    pub zh: String,
}

impl Message {
    /// A message from its two texts.
    pub fn new(en: impl Into<String>, zh: impl Into<String>) -> Self {
        Message { en: en.into(), zh: zh.into() }
    }

    /// The message carried by any bilingual value (an error used as a warning).
    pub fn from_bilingual(m: &dyn Bilingual) -> Self {
        Message { en: m.to_string(), zh: m.zh() }
    }
}

impl std::fmt::Display for Message {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.en)
    }
}
