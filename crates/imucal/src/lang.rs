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
