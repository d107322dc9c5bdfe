//! The page's side of the engine worker: starts it and passes messages both ways. Which answers the
//! page still wants is `protocol::waiting`'s business, not this file's.

use super::dom;
use motif_protocol::{FromWorker, Id, Reply, Request, ToWorker, js};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

pub struct Engine {
    worker: Worker,
    /// Requests sent before the worker said `Ready`: until its wasm has loaded and its handler is
    /// in place, a message posted to it would be dropped. None once it is ready.
    waiting: Rc<RefCell<Option<Vec<JsValue>>>>,
    _onmessage: Closure<dyn FnMut(MessageEvent)>,
    _onerror: Closure<dyn FnMut(web_sys::Event)>,
}

impl Engine {
    /// Takes the worker `boot.js` started while the page's bundle loaded, the first time, else
    /// starts `worker.js` (beside `boot.js`), which loads the engine's own wasm (`motif-worker`).
    /// Whatever it posts (`Ready` included, once it reads messages), and an error that stops it,
    /// reach `on_message`, those from before the page took it too.
    pub fn spawn(on_message: impl Fn(FromWorker) + 'static) -> Result<Engine, String> {
        let (worker, early) = match take_booted() {
            Some(booted) => booted,
            None => (start_worker()?, js_sys::Array::new()),
        };
        let on_message = Rc::new(on_message);
        let messages = on_message.clone();
        let waiting: Rc<RefCell<Option<Vec<JsValue>>>> = Rc::new(RefCell::new(Some(Vec::new())));
        let (queue, target) = (waiting.clone(), worker.clone());
        let onmessage = Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
            let message = js::read::<FromWorker>("the engine", event.data()).unwrap_or_else(|failed| failed);
            if message.reply == Reply::Ready {
                for request in queue.borrow_mut().take().unwrap_or_default() {
                    let _ = target.post_message(&request);
                }
            }
            messages(message);
        });
        // An uncaught error in the worker: a wasm trap (out of memory, or the abort after a
        // panic), or a worker script that did not load. Either way the worker is done.
        // A worker script that fails to load fires a plain `Event`, without a message.
        let onerror = Closure::<dyn FnMut(web_sys::Event)>::new(move |event: web_sys::Event| {
            let message = js_sys::Reflect::get(&event, &"message".into()).ok().and_then(|m| m.as_string());
            let message = message.filter(|m| !m.is_empty()).unwrap_or_else(|| "no details".into());
            on_message(FromWorker::notice(Reply::Crashed { message }));
        });
        worker.set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
        worker.set_onerror(Some(onerror.as_ref().unchecked_ref()));
        for event in early.iter() {
            let handler = if event.is_instance_of::<MessageEvent>() { onmessage.as_ref() } else { onerror.as_ref() };
            handler.unchecked_ref::<js_sys::Function>().call1(&JsValue::NULL, &event).map_err(|e| dom::js_error(&e))?;
        }
        Ok(Engine { worker, waiting, _onmessage: onmessage, _onerror: onerror })
    }

    /// Whether the worker got as far as reading messages (one that never did is not restarted).
    pub fn started(&self) -> bool {
        self.waiting.borrow().is_none()
    }

    pub fn send(&self, id: Id, request: Request) -> Result<(), String> {
        let value = js::write(&ToWorker::new(id, request))?;
        match self.waiting.borrow_mut().as_mut() {
            Some(queue) => queue.push(value),
            None => self.worker.post_message(&value).map_err(|e| dom::js_error(&e))?,
        }
        Ok(())
    }
}

/// The engine worker `boot.js` started before the page's bundle had loaded, so that both bundles
/// download at once, and the events it fired until now (its handlers only kept them), which it
/// hands over once: `window.motifEngine`, `{ worker, early }`.
fn take_booted() -> Option<(Worker, js_sys::Array)> {
    let window = dom::window();
    let key = JsValue::from_str("motifEngine");
    let booted = js_sys::Reflect::get(&window, &key).ok().filter(JsValue::is_object)?;
    js_sys::Reflect::delete_property(&window, &key).ok()?;
    let worker = js_sys::Reflect::get(&booted, &"worker".into()).ok()?.dyn_into().ok()?;
    let early = js_sys::Reflect::get(&booted, &"early".into()).ok()?.dyn_into().ok()?;
    Some((worker, early))
}

/// A new engine worker (after a crash, or where `boot.js` started none).
fn start_worker() -> Result<Worker, String> {
    let boot = dom::document().get_element_by_id("motif-boot").ok_or("the page has no #motif-boot loader")?;
    let src = boot.get_attribute("src").ok_or("#motif-boot has no src")?;
    let url = format!("{}worker.js", src.strip_suffix("boot.js").unwrap_or("./"));
    let options = WorkerOptions::new();
    options.set_type(WorkerType::Module);
    Worker::new_with_options(&url, &options).map_err(|e| dom::js_error(&e))
}

impl Drop for Engine {
    /// Stops the worker; events it had already queued find no handler.
    fn drop(&mut self) {
        self.worker.set_onmessage(None);
        self.worker.set_onerror(None);
        self.worker.terminate();
    }
}
