//! The page's side of the engine worker: starts it and passes messages both ways.

use super::dom;
use super::protocol::{Reply, Request};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

pub struct Engine {
    worker: Worker,
    /// Requests sent before the worker first answered: until its wasm has loaded and its handler
    /// is in place, a message posted to it would be dropped.
    waiting: Rc<RefCell<Option<Vec<JsValue>>>>,
    _onmessage: Closure<dyn FnMut(MessageEvent)>,
    _onerror: Closure<dyn FnMut(web_sys::Event)>,
}

impl Engine {
    /// Starts `worker.js` (beside `boot.js`) on the same wasm files the page loaded.
    pub fn spawn(on_reply: impl Fn(Reply) + 'static) -> Result<Engine, String> {
        let boot = dom::document().get_element_by_id("motif-boot").ok_or("the page has no #motif-boot loader")?;
        let attribute = |name| boot.get_attribute(name).ok_or(format!("#motif-boot has no {name}"));
        let (src, js, wasm) = (attribute("src")?, attribute("data-js")?, attribute("data-wasm")?);
        let url = format!(
            "{}worker.js?js={}&wasm={}",
            src.strip_suffix("boot.js").unwrap_or("./"),
            js_sys::encode_uri_component(&js),
            js_sys::encode_uri_component(&wasm)
        );
        let options = WorkerOptions::new();
        options.set_type(WorkerType::Module);
        let worker = Worker::new_with_options(&url, &options).map_err(|e| dom::js_error(&e))?;
        let on_reply = Rc::new(on_reply);
        let replies = on_reply.clone();
        let waiting: Rc<RefCell<Option<Vec<JsValue>>>> = Rc::new(RefCell::new(Some(Vec::new())));
        let (queue, target) = (waiting.clone(), worker.clone());
        let onmessage = Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
            for request in queue.borrow_mut().take().unwrap_or_default() {
                let _ = target.post_message(&request);
            }
            if let Some(reply) = Reply::from_js(event.data()) {
                replies(reply);
            }
        });
        let onerror = Closure::<dyn FnMut(web_sys::Event)>::new(move |event: web_sys::Event| {
            let message = js_sys::Reflect::get(&event, &"message".into()).ok().and_then(|m| m.as_string());
            on_reply(Reply::Failed {
                message: format!("the engine worker failed: {}", message.unwrap_or_else(|| "no details".into())),
            });
        });
        worker.set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
        worker.set_onerror(Some(onerror.as_ref().unchecked_ref()));
        Ok(Engine { worker, waiting, _onmessage: onmessage, _onerror: onerror })
    }

    pub fn send(&self, request: Request) {
        match self.waiting.borrow_mut().as_mut() {
            Some(queue) => queue.push(request.to_js()),
            None => {
                let _ = self.worker.post_message(&request.to_js());
            }
        }
    }
}
