//! Messages in two languages. Every user-facing error implements [`Bilingual`]: its
//! `Display` is the English sentence, [`Bilingual::zh`] the Chinese one. Both say what went
//! wrong and what to do about it.
//!
//! Every message the core sends (note, warning, verdict reason, unidentifiable-parameter
//! reason, error) reaches reports, JSON and the page in one shape, [`Note`]:
//! `{code, about, en, zh, params}`, where `params` holds the values the sentence quotes by
//! name and `about` the input it concerns.
//!
//! Each message is declared once, with [`messages!`](crate::messages): its code, its English
//! and Chinese templates over named parameters, and what it is about. `Display`,
//! [`Bilingual::zh`], [`Bilingual::params`], [`Bilingual::code`] and [`Bilingual::about`]
//! all derive from that one declaration, so the languages cannot drift apart.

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

impl From<u16> for Value {
    fn from(v: u16) -> Self {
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

/// A field a message quotes as it is: anything cloned into a [`Value`].
pub trait Quote {
    /// The field as a quoted value.
    fn quote(&self) -> Value;
}

impl<T: Clone + Into<Value>> Quote for T {
    fn quote(&self) -> Value {
        self.clone().into()
    }
}

/// Which input a message is about, so a surface shows it next to that input rather than
/// guessing from the code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum About {
    /// The file of samples or the log: unreadable, or data that cannot be used.
    File,
    /// The calibration already applied (PX4's `CAL_*` parameters, how to undo them, g).
    Calibration,
    /// The options of a fit, a capture or a tool.
    Options,
    /// The fit and its result.
    Fit,
    /// The link to a board (MAVLink frames, parameters, uploads).
    Link,
    /// An exercise, its data or a student's answer.
    Exercise,
}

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

/// Declares an enum of messages, one declaration per message, and derives from it
/// `Display` (the English sentence), [`Bilingual`] (the Chinese one, the code, the quoted
/// values, what it is about) and, after `impl Error`, [`std::error::Error`].
///
/// The enum names the [`About`] of its messages; a variant may name another after its code.
/// The templates are `format!` strings over the variant's fields and over values computed by
/// `let` lines before them. The quoted values are the fields as given (each a [`Quote`])
/// unless `params { "name" => value, … }` lists them or `params = …` computes them. A
/// variant wrapping another message enum (`Csv(CsvError),`) delegates all of it to the
/// inner message and gets a `From`.
///
/// A `macro_rules!` is enough: the templates are string literals, so `format!` captures
/// the fields and `let` values they name at the declaration, and a name that is neither
/// does not compile.
///
/// ```
/// imucal::messages! {
///     /// Errors of an example.
///     #[derive(Debug, Clone, PartialEq)]
///     pub enum Example about Calibration impl Error {
///         /// A parameter is missing.
///         Missing { name: String } => "example.missing",
///             en: "parameter {name} is missing; add it",
///             zh: "缺少参数 {name}；请补上";
///         /// Too few values.
///         TooFew { values: Vec<f64>, needed: usize } => "example.too_few" about File,
///             let count = values.len();
///             en: "{count} values, {needed} needed",
///             zh: "{count} 个值，需要 {needed} 个",
///             params { "count" => count, "needed" => *needed };
///         /// Nothing at all.
///         Empty => "example.empty" about File,
///             en: "the file is empty",
///             zh: "文件为空";
///     }
/// }
/// use imucal::lang::{About, Bilingual, Note, Value};
/// let n = Note::of(&Example::TooFew { values: vec![1.0], needed: 3 });
/// assert_eq!((n.code, n.about, n.en.as_str()), ("example.too_few", About::File, "1 values, 3 needed"));
/// assert_eq!(n.params["count"], Value::Number(1.0));
/// let e = Example::Missing { name: "CAL_ACC0_XOFF".into() };
/// assert_eq!(e.zh(), "缺少参数 CAL_ACC0_XOFF；请补上");
/// assert_eq!(e.params()["name"], Value::Text("CAL_ACC0_XOFF".into()));
/// assert_eq!(e.about(), About::Calibration);
/// let _: &dyn std::error::Error = &Example::Empty;
/// ```
#[macro_export]
macro_rules! messages {
    // All variants read: the enum and its impls.
    (@munch [$($meta:tt)*] [$vis:vis] $name:ident $about:ident [$($error:ident)?] [$(
        { [$($doc:tt)*] [$($cfg:tt)*] $variant:ident [$($decl:tt)*] [$($pat:tt)*]
          [$($code:tt)*] [$($vabout:tt)*] [$($en:tt)*] [$($zh:tt)*] [$($params:tt)*] }
    )*]) => {
        $($meta)*
        $vis enum $name { $($($doc)* $($cfg)* $variant $($decl)*,)* }

        impl ::std::fmt::Display for $name {
            #[allow(unused_variables)]
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                match self { $($($cfg)* $name::$variant $($pat)* => f.write_str(&$($en)*),)* }
            }
        }

        impl $crate::lang::Bilingual for $name {
            #[allow(unused_variables)]
            fn zh(&self) -> ::std::string::String {
                match self { $($($cfg)* $name::$variant $($pat)* => $($zh)*,)* }
            }

            #[allow(unused_variables)]
            fn code(&self) -> &'static str {
                match self { $($($cfg)* $name::$variant $($pat)* => $($code)*,)* }
            }

            #[allow(unused_variables)]
            fn params(&self) -> $crate::lang::Params {
                match self { $($($cfg)* $name::$variant $($pat)* => $($params)*,)* }
            }

            #[allow(unused_variables)]
            fn about(&self) -> $crate::lang::About {
                match self { $($($cfg)* $name::$variant $($pat)* => $($vabout)*,)* }
            }
        }

        $(impl ::std::error::$error for $name {})?
    };
    // A variant wrapping another message enum: it delegates everything to it.
    (@munch $meta:tt $vis:tt $name:ident $about:ident $error:tt [$($done:tt)*]
        $(#[doc = $doc:literal])* $(#[cfg($cfg:meta)])* $variant:ident ( $inner:ty )
        $(, $($rest:tt)*)?
    ) => {
        $(#[cfg($cfg)])*
        impl ::std::convert::From<$inner> for $name {
            fn from(inner: $inner) -> Self {
                $name::$variant(inner)
            }
        }
        $crate::messages!(@munch $meta $vis $name $about $error [$($done)*
            { [$(#[doc = $doc])*] [$(#[cfg($cfg)])*] $variant [($inner)] [(inner)]
              [$crate::lang::Bilingual::code(inner)] [$crate::lang::Bilingual::about(inner)]
              [::std::string::ToString::to_string(inner)] [$crate::lang::Bilingual::zh(inner)]
              [$crate::lang::Bilingual::params(inner)] }
        ] $($($rest)*)?);
    };
    // A message of its own: code, templates, quoted values.
    (@munch $meta:tt $vis:tt $name:ident $about:ident $error:tt [$($done:tt)*]
        $(#[doc = $doc:literal])* $(#[cfg($cfg:meta)])*
        $variant:ident $({ $($(#[$fmeta:meta])* $field:ident : $fty:ty),* $(,)? })?
        => $code:literal $(about $vabout:ident)?,
        $(let $let:pat = $value:expr;)*
        en: $en:literal, zh: $zh:literal
        $(, params { $($key:literal => $param:expr),* $(,)? })? $(, params = $params:expr)?;
        $($rest:tt)*
    ) => {
        $crate::messages!(@munch $meta $vis $name $about $error [$($done)*
            { [$(#[doc = $doc])*] [$(#[cfg($cfg)])*] $variant
              [$({ $($(#[$fmeta])* $field: $fty),* })?] [{ $($($field),*)? }]
              [$code] [$crate::messages!(@about $about $($vabout)?)]
              [{ $(let $let = $value;)* format!($en) }]
              [{ $(let $let = $value;)* format!($zh) }]
              [$crate::messages!(@params [$($($field)*)?] [$(let $let = $value;)*]
                 $([$($key => $param),*])? $([$params])?)] }
        ] $($rest)*);
    };
    (@about $about:ident) => { $crate::lang::About::$about };
    (@about $about:ident $variant:ident) => { $crate::lang::About::$variant };
    // By default a message quotes its fields, as they are: the `let` lines, which may
    // shadow them, are for the texts.
    (@params [$($field:ident)*] [$($let:tt)*]) => {{
        #[allow(unused_mut)]
        let mut params = $crate::lang::Params::new();
        $(params.insert(stringify!($field), $crate::lang::Quote::quote($field));)*
        params
    }};
    (@params [$($field:ident)*] [$($let:tt)*] [$($key:literal => $param:expr),*]) => {{
        $($let)*
        $crate::params! { $($key => $param),* }
    }};
    (@params [$($field:ident)*] [$($let:tt)*] [$params:expr]) => {{
        $($let)*
        $params
    }};
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident about $about:ident $(impl $error:ident)? { $($body:tt)* }
    ) => {
        $crate::messages!(@munch [$(#[$meta])*] [$vis] $name $about [$($error)?] [] $($body)*);
    };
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

    /// The input the message is about.
    fn about(&self) -> About;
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
    /// The input the message is about.
    pub about: About,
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
        Note {
            code: message.code(),
            about: message.about(),
            en: message.to_string(),
            zh: message.zh(),
            params: message.params(),
        }
    }

    /// A surface's own note (a command line's or an adapter's) from its code and two texts,
    /// quoting nothing, about [`About::Fit`], where a surface shows what it cannot place. The
    /// core's messages are declared with [`messages!`](crate::messages) instead.
    pub fn new(code: &'static str, en: impl Into<String>, zh: impl Into<String>) -> Note {
        Note { code, about: About::Fit, en: en.into(), zh: zh.into(), params: Params::new() }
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

    crate::messages! {
        #[derive(Debug)]
        enum Shadowed about Fit {
            Counted { count: usize } => "test.counted",
                let count = count + 1;
                en: "{count} counted",
                zh: "已数 {count}";
        }
    }

    #[test]
    fn a_let_changes_the_texts_not_the_quoted_values() {
        let n = Note::of(&Shadowed::Counted { count: 1 });
        assert_eq!((n.en.as_str(), n.zh.as_str()), ("2 counted", "已数 2"));
        assert_eq!(n.params["count"], Value::Number(1.0));
    }

    #[test]
    fn notes_carry_their_quoted_values() {
        let n =
            Note::new("x.y", "5 points", "5 个点").with(crate::params! {"points" => 5usize, "what" => "kx"});
        assert_eq!(n.params["points"], Value::Number(5.0));
        assert_eq!(n.params["what"], Value::Text("kx".into()));
    }
}
