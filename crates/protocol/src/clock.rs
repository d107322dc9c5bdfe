//! Time and yielding for both sides of the protocol: they read the global object, so the same
//! calls work in the page's window and in the engine worker.

use js_sys::Promise;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;

/// A property of the global object (the window, or the worker's scope).
fn global(name: &str) -> JsValue {
    js_sys::Reflect::get(&js_sys::global(), &name.into()).unwrap_or(JsValue::UNDEFINED)
}

/// Milliseconds since the page or worker started (`std::time::Instant` does not exist on wasm32).
/// Works in the window and in the engine worker alike.
pub fn now_ms() -> f64 {
    let performance = global("performance");
    js_sys::Reflect::get(&performance, &"now".into())
        .ok()
        .and_then(|now| now.dyn_into::<js_sys::Function>().ok())
        .and_then(|now| now.call0(&performance).ok())
        .and_then(|t| t.as_f64())
        .unwrap_or(0.0)
}

/// Gives the event loop a turn (rendering, input, messages) before the caller continues; in the
/// window and in the worker.
pub async fn yield_now() {
    let promise = Promise::new(&mut |resolve, _| {
        if let Ok(set_timeout) = global("setTimeout").dyn_into::<js_sys::Function>() {
            let _ = set_timeout.call2(&JsValue::UNDEFINED, &resolve, &0.into());
        }
    });
    let _ = JsFuture::from(promise).await;
}
