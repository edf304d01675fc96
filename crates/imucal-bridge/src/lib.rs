//! The conversions between imucal's values and JavaScript that the page's modules
//! (`imucal-wasm`, the lab; `imucal-live-wasm`, the live capture; `imucal-exercise-wasm`,
//! an exercise) share. This crate
//! exports nothing to JavaScript itself, so each module links only what it uses.

#[cfg(feature = "canvas")]
pub mod canvas;
pub mod types;

use imucal::{Bilingual, Note};
use js_sys::Reflect;
use serde::{Deserialize, Serialize};
use wasm_bindgen::JsValue;

/// A JavaScript `Error` carrying the Note: `message` (English), `en`, `zh`, `code`, `about`,
/// `params`.
pub fn note_error(note: &Note) -> JsValue {
    let error = js_sys::Error::new(&note.en);
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    let params = note.params.serialize(&serializer);
    let about = note.about.serialize(&serializer);
    // Setting a property on a fresh Error cannot fail; ignore the impossible case.
    let _ = Reflect::set(&error, &"en".into(), &note.en.as_str().into());
    let _ = Reflect::set(&error, &"zh".into(), &note.zh.as_str().into());
    let _ = Reflect::set(&error, &"code".into(), &note.code.into());
    let _ = Reflect::set(&error, &"about".into(), &about.unwrap_or(JsValue::UNDEFINED));
    let _ = Reflect::set(&error, &"params".into(), &params.unwrap_or_else(|_| js_sys::Object::new().into()));
    error.into()
}

/// An error with its own code and sentence in both languages.
pub fn js_error(code: &'static str, en: &str, zh: &str) -> JsValue {
    note_error(&Note::new(code, en, zh))
}

/// A core error as a JavaScript `Error` (see [`note_error`]).
pub fn bilingual(e: &dyn Bilingual) -> JsValue {
    note_error(&Note::of(e))
}

/// A value as a plain JavaScript object (maps as objects, integers as numbers).
pub fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| bilingual(&AdapterMessage::Serialize { error: e.to_string() }))
}

/// A JavaScript argument as a core type; `what` names the argument in the error.
pub fn from_js<T: for<'de> Deserialize<'de>>(value: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(value).map_err(|e| bad_argument(what, e))
}

/// The error for a JavaScript argument `what` that is not what it should be.
pub fn bad_argument(what: &str, e: impl std::fmt::Display) -> JsValue {
    bilingual(&AdapterMessage::BadArgument { what: what.to_string(), error: e.to_string() })
}

imucal::messages! {
    /// What goes wrong between a module and JavaScript.
    #[derive(Debug)]
    enum AdapterMessage about Fit {
        /// A result that cannot become a JavaScript value.
        Serialize { error: String } => "adapter.serialize",
            en: "Internal error: {error}",
            zh: "内部错误：{error}",
            params {};
        /// An argument that is not what it should be.
        BadArgument { what: String, error: String } => "adapter.bad_argument",
            en: "Bad {what}: {error}",
            zh: "{what} 参数有误：{error}",
            params {};
    }
}
