//! Small browser helpers over web-sys: files, downloads, fetch, styles (time is `motif_protocol::clock`).

use js_sys::{Array, Uint8Array};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;

pub fn window() -> web_sys::Window {
    web_sys::window().expect("the app runs in a browser window")
}

pub fn document() -> web_sys::Document {
    window().document().expect("a window has a document")
}

/// A JS exception or rejection as readable text.
pub fn js_error(value: &JsValue) -> String {
    if let Some(error) = value.dyn_ref::<js_sys::Error>() {
        return String::from(error.message());
    }
    value.as_string().unwrap_or_else(|| format!("{value:?}"))
}

/// The bytes of a user-picked or dropped file.
pub async fn file_bytes(file: &web_sys::File) -> Result<Vec<u8>, String> {
    let buffer = JsFuture::from(file.array_buffer()).await.map_err(|e| js_error(&e))?;
    Ok(Uint8Array::new(&buffer).to_vec())
}

/// Offers `bytes` as a file download named `name`.
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    let parts = Array::of1(&Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(|e| js_error(&e))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(|e| js_error(&e))?;
    let anchor: web_sys::HtmlAnchorElement = document().create_element("a").map_err(|e| js_error(&e))?.unchecked_into();
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    // The click has started the download; the object URL can go once this task ends.
    let revoke = wasm_bindgen::closure::Closure::once_into_js(move || {
        let _ = web_sys::Url::revoke_object_url(&url);
    });
    let _ = window().set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 1000);
    Ok(())
}

/// Fetches a clip the user's `?clip=` link names, explaining the failures people actually hit.
pub async fn fetch_bytes(url: &str) -> Result<Vec<u8>, String> {
    let response = JsFuture::from(window().fetch_with_str(url)).await.map_err(|e| {
        format!(
            "could not fetch {url}: {}. The server may be unreachable, or it does not allow other sites \
             to read the file (CORS). Download the file and drop it on this page instead.",
            js_error(&e)
        )
    })?;
    let response: web_sys::Response = response.unchecked_into();
    if !response.ok() {
        return Err(format!("could not fetch {url}: the server answered {} {}", response.status(), response.status_text()));
    }
    let buffer = response.array_buffer().map_err(|e| js_error(&e))?;
    let buffer = JsFuture::from(buffer).await.map_err(|e| format!("could not read {url}: {}", js_error(&e)))?;
    Ok(Uint8Array::new(&buffer).to_vec())
}

/// The value of `name` in the page's query string.
pub fn query_param(name: &str) -> Option<String> {
    let search = window().location().search().ok()?;
    web_sys::UrlSearchParams::new_with_str(&search).ok()?.get(name)
}

/// Sets one CSS property of `element` through the CSSOM, which the page's CSP allows (a `style`
/// attribute it blocks).
pub fn set_style(element: &JsValue, property: &str, value: &str) {
    let style = js_sys::Reflect::get(element, &"style".into()).unwrap_or(JsValue::UNDEFINED);
    let set = js_sys::Reflect::get(&style, &"setProperty".into()).ok().and_then(|f| f.dyn_into::<js_sys::Function>().ok());
    if let Some(set) = set {
        let _ = set.call2(&style, &property.into(), &value.into());
    }
}

/// Whether the system asks for a dark colour scheme.
pub fn prefers_dark() -> bool {
    window().match_media("(prefers-color-scheme: dark)").ok().flatten().is_some_and(|query| query.matches())
}

/// 2D context options for a canvas drawn in software on the page's own thread: an accelerated
/// canvas waits on the GPU process, which WebGPU training keeps busy (with a software adapter,
/// for whole frames). Stick figures are cheap to draw on the CPU.
pub fn software_canvas() -> JsValue {
    let options = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&options, &"willReadFrequently".into(), &true.into());
    options.into()
}
