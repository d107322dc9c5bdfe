//! Trained models kept in the browser (IndexedDB), one per clip, keyed by a hash of the clip's
//! text: reopening the page with that clip offers its last model, which then loads like a model
//! file (with the same skeleton check). Where IndexedDB is missing, refused or full, the page
//! says so in a sentence and goes on without it.
//!
//! The few IndexedDB calls used are declared here rather than through web-sys' `Idb*` features,
//! which made wgpu and burn rebuild while the page and the engine were one bundle.

use super::dom::js_error;
use super::{App, Msg};
use js_sys::{Object, Promise, Reflect, Uint8Array};
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;
use yew::prelude::*;

const DATABASE: &str = "motif";
const MODELS: &str = "models";

#[wasm_bindgen]
extern "C" {
    type IdbFactory;
    #[wasm_bindgen(method, catch)]
    fn open(this: &IdbFactory, name: &str, version: u32) -> Result<JsValue, JsValue>;

    type IdbDatabase;
    #[wasm_bindgen(method, catch, js_name = createObjectStore)]
    fn create_object_store(this: &IdbDatabase, name: &str) -> Result<JsValue, JsValue>;
    #[wasm_bindgen(method, catch)]
    fn transaction(this: &IdbDatabase, store: &str, mode: &str) -> Result<IdbTransaction, JsValue>;
    #[wasm_bindgen(method)]
    fn close(this: &IdbDatabase);

    type IdbTransaction;
    #[wasm_bindgen(method, catch, js_name = objectStore)]
    fn object_store(this: &IdbTransaction, name: &str) -> Result<IdbObjectStore, JsValue>;

    type IdbObjectStore;
    #[wasm_bindgen(method, catch)]
    fn put(this: &IdbObjectStore, value: &JsValue, key: &str) -> Result<JsValue, JsValue>;
    #[wasm_bindgen(method, catch)]
    fn get(this: &IdbObjectStore, key: &str) -> Result<JsValue, JsValue>;
}

/// A model kept for a clip, and what the offer says about it.
#[derive(Clone, PartialEq)]
pub struct Kept {
    pub bytes: Vec<u8>,
    pub preset: String,
    pub levels: usize,
}

/// What the page knows about the kept model of the clip shown.
#[derive(Default)]
pub enum Shelf {
    #[default]
    Unknown,
    /// A model from an earlier visit, not used yet.
    Offered(Kept),
    /// The model trained now is kept for this clip.
    Kept,
    /// The browser keeps nothing: why, as a sentence.
    Unavailable(String),
}

/// The clip's key: its length and 64-bit FNV-1a hash of its text, so the same file finds its model.
pub fn key(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
    format!("{}-{hash:016x}", text.len())
}

/// Keeps `kept` as the model of the clip `key`, replacing the one before.
pub async fn save(key: &str, kept: &Kept) -> Result<(), String> {
    let record = Object::new();
    set(&record, "bytes", &Uint8Array::from(kept.bytes.as_slice()).into());
    set(&record, "preset", &kept.preset.as_str().into());
    set(&record, "levels", &(kept.levels as f64).into());
    let database = database().await?;
    let written = async {
        let transaction = database.transaction(MODELS, "readwrite").map_err(refusal)?;
        transaction.object_store(MODELS).map_err(refusal)?.put(&record, key).map_err(refusal)?;
        settled(&transaction, "complete").await.map(drop)
    };
    let outcome = written.await;
    database.close();
    outcome
}

/// The model kept for the clip `key`, if any.
pub async fn load(key: &str) -> Result<Option<Kept>, String> {
    let database = database().await?;
    let read = async {
        let transaction = database.transaction(MODELS, "readonly").map_err(refusal)?;
        let request = transaction.object_store(MODELS).map_err(refusal)?.get(key).map_err(refusal)?;
        settled(&request, "success").await
    };
    let record = read.await;
    database.close();
    let record = record?;
    if record.is_undefined() {
        return Ok(None);
    }
    let field = |name| Reflect::get(&record, &JsValue::from_str(name)).unwrap_or(JsValue::UNDEFINED);
    let bytes = field("bytes").dyn_into::<Uint8Array>().map_err(|_| "the kept model is not a model file".to_string())?;
    Ok(Some(Kept {
        bytes: bytes.to_vec(),
        preset: field("preset").as_string().unwrap_or_default(),
        levels: field("levels").as_f64().unwrap_or(0.0) as usize,
    }))
}

fn set(object: &Object, name: &str, value: &JsValue) {
    let _ = Reflect::set(object, &name.into(), value);
}

/// Opens the database, creating its store on first use.
async fn database() -> Result<IdbDatabase, String> {
    // Reading `indexedDB` itself throws where storage is blocked (third-party frames, some privacy settings).
    let factory = Reflect::get(&js_sys::global(), &"indexedDB".into()).map_err(refusal)?;
    if factory.is_undefined() || factory.is_null() {
        return Err("this browser offers no IndexedDB here, so trained models are not kept between visits".into());
    }
    let request = factory.unchecked_into::<IdbFactory>().open(DATABASE, 1).map_err(refusal)?;
    let target = request.clone();
    let upgrade = Closure::once_into_js(move || {
        let result = Reflect::get(&target, &"result".into()).unwrap_or(JsValue::UNDEFINED);
        let _ = result.unchecked_into::<IdbDatabase>().create_object_store(MODELS);
    });
    let _ = Reflect::set(&request, &"onupgradeneeded".into(), &upgrade);
    Ok(settled(&request, "success").await?.unchecked_into())
}

/// Waits for `target`'s `ok` event (a request's `success`, a transaction's `complete`) and gives
/// the request's result; its `error` or `abort` event is the failure, as a sentence.
async fn settled(target: &JsValue, ok: &str) -> Result<JsValue, String> {
    let promise = Promise::new(&mut |resolve, reject| {
        let _ = Reflect::set(target, &format!("on{ok}").into(), &resolve);
        let _ = Reflect::set(target, &"onerror".into(), &reject);
        let _ = Reflect::set(target, &"onabort".into(), &reject);
    });
    JsFuture::from(promise).await.map_err(|event| {
        // The event's target (the request, or the transaction) holds the DOMException.
        let error = Reflect::get(&event, &"target".into())
            .and_then(|target| Reflect::get(&target, &"error".into()))
            .unwrap_or(JsValue::UNDEFINED);
        refusal(if error.is_undefined() || error.is_null() { event } else { error })
    })?;
    Ok(Reflect::get(target, &"result".into()).unwrap_or(JsValue::UNDEFINED))
}

/// IndexedDB's exception as the sentence the page shows.
fn refusal(error: JsValue) -> String {
    let name = Reflect::get(&error, &"name".into()).ok().and_then(|n| n.as_string()).unwrap_or_default();
    match name.as_str() {
        "QuotaExceededError" => "this browser's storage for the page is full, so the model is not kept for the next visit \
                                 (Save model still downloads it)"
            .into(),
        "SecurityError" | "InvalidStateError" => {
            "this browser keeps no data for the page (a private window, or site data blocked), so trained models are \
             not kept between visits"
                .into()
        }
        _ => format!("this browser did not keep the model for the next visit ({})", js_error(&error)),
    }
}

/// The offer of the clip's last model, or why models are not kept.
pub fn panel(app: &App, ctx: &Context<App>) -> Html {
    match &app.shelf {
        Shelf::Unknown => html! {},
        Shelf::Offered(kept) => html! {
            <section id="kept-model" aria-label="Kept model" data-state="offered">
                <p>{format!(
                    "A model of this clip is kept in this browser from an earlier visit ({} preset, {} levels).",
                    kept.preset, kept.levels
                )}</p>
                <button id="use-kept" onclick={ctx.link().callback(|_| Msg::UseKept)}>{"Use the last model"}</button>
            </section>
        },
        Shelf::Kept => html! {
            <section id="kept-model" aria-label="Kept model" data-state="kept">
                <p class="muted">{"Kept in this browser: opening this clip again offers this model."}</p>
            </section>
        },
        Shelf::Unavailable(why) => html! {
            <section id="kept-model" aria-label="Kept model" data-state="unavailable">
                <p class="muted">{format!("Not kept: {why}.")}</p>
            </section>
        },
    }
}
