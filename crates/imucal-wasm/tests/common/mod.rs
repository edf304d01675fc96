//! What the adapter's Node tests share: reading a returned JavaScript object by path.
#![allow(dead_code)]

use js_sys::Reflect;
use wasm_bindgen::JsValue;

/// `v.a.0.b` for the path `"a.0.b"`.
pub fn get(v: &JsValue, path: &str) -> JsValue {
    path.split('.').fold(v.clone(), |v, key| match key.parse::<u32>() {
        Ok(i) => Reflect::get_u32(&v, i).unwrap(),
        Err(_) => Reflect::get(&v, &key.into()).unwrap(),
    })
}

/// The number at `path`.
pub fn num(v: &JsValue, path: &str) -> f64 {
    get(v, path).as_f64().unwrap_or_else(|| panic!("{path} is not a number"))
}
