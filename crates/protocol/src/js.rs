//! The messages as JS values, for `postMessage` on either side.

use super::{FromWorker, Header, open};
use serde::Serialize;
use serde::de::DeserializeOwned;
use wasm_bindgen::JsValue;

pub fn write<T: Serialize>(message: &T) -> Result<JsValue, String> {
    serde_wasm_bindgen::to_value(message).map_err(|e| format!("a message could not be written: {e}"))
}

/// Reads what `sender` posted; see [`open`].
pub fn read<T: DeserializeOwned>(sender: &str, value: JsValue) -> Result<T, FromWorker> {
    open(sender, serde_wasm_bindgen::from_value::<Header>(value.clone()), || serde_wasm_bindgen::from_value(value))
}
