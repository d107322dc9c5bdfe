//! The engine worker: the same wasm module, started in a dedicated worker, runs everything that
//! touches the GAN (device, training, generation, model files). One GAN iteration takes more than
//! 50 ms of JavaScript-thread time even on WebGPU (encoding hundreds of kernel launches), so it
//! must not run on the page's main thread.

use super::compute::{self, Compute};
use super::engine::TrainedModel;
use super::protocol::{Reply, Request};
use super::{compare, dom, train};
use motif_bvh as bvh;
use motif_motion::Motion;
use std::cell::{Cell, RefCell};
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;
use wasm_bindgen_futures::spawn_local;
use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

#[derive(Default)]
struct State {
    compute: Option<Compute>,
    model: Option<Rc<TrainedModel>>,
    cancel: Rc<Cell<bool>>,
}

type Shared = Rc<RefCell<State>>;

/// Installs the message handler and looks for WebGPU; called by `app::start` in a worker.
pub fn start() {
    let state = Shared::default();
    let handler = state.clone();
    let onmessage = Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
        if let Some(request) = Request::from_js(event.data()) {
            handle(&handler, request);
        }
    });
    scope().set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
    // The handler lives as long as the worker.
    onmessage.forget();
    spawn_local(async move {
        let compute = compute::acquire().await;
        post(Reply::Device { label: compute.label.clone() });
        state.borrow_mut().compute = Some(compute);
    });
}

fn scope() -> DedicatedWorkerGlobalScope {
    js_sys::global().unchecked_into()
}

fn post(reply: Reply) {
    let _ = scope().post_message(&reply.to_js());
}

fn fail(message: String) {
    post(Reply::Failed { message });
}

fn handle(state: &Shared, request: Request) {
    match request {
        Request::Train { bvh, preset } => {
            let Some(compute) = state.borrow().compute.clone() else {
                return fail("the engine is still looking for a device".into());
            };
            let motion = match super::clip::read(&bvh) {
                Ok(bvh) => Motion::from_bvh(&bvh).without_reference_pose(),
                Err(error) => return fail(error),
            };
            let cancel = Rc::new(Cell::new(false));
            state.borrow_mut().cancel = cancel.clone();
            let state = state.clone();
            spawn_local(async move {
                let report = |event| match event {
                    train::Event::Progress(status) => post(Reply::Progress(status)),
                    train::Event::Moved(cpu) => {
                        post(Reply::Device { label: cpu.label.clone() });
                        state.borrow_mut().compute = Some(cpu);
                    }
                };
                match train::run(&motion, &preset, &compute, &cancel, report).await {
                    Ok(finished) => {
                        post(Reply::Trained { levels: finished.model.levels(), note: finished.note });
                        state.borrow_mut().model = Some(Rc::new(finished.model));
                    }
                    Err(message) => fail(message),
                }
            });
        }
        Request::Cancel => state.borrow().cancel.set(true),
        Request::Generate { frames, seed, structure } => {
            let (model, compute) = {
                let state = state.borrow();
                (state.model.clone(), state.compute.clone())
            };
            let (Some(model), Some(compute)) = (model, compute) else {
                return fail("no trained model to generate from".into());
            };
            spawn_local(async move {
                let start = dom::now_ms();
                match model.generate(&compute.device, frames, seed, structure).await {
                    Ok(motion) => post(Reply::Generated {
                        bvh: bvh::write(&motion.to_bvh()),
                        seed,
                        structure,
                        millis: dom::now_ms() - start,
                    }),
                    Err(message) => fail(message),
                }
            });
        }
        Request::SaveModel => match &state.borrow().model {
            Some(model) => post(Reply::Model { bytes: model.to_bytes() }),
            None => fail("no trained model to save".into()),
        },
        Request::Compare { bvh, frames, seed, gan } => {
            let read = |text: &str| super::clip::read(text).map(|bvh| Motion::from_bvh(&bvh).without_reference_pose());
            let gan = match gan.map(|(text, millis)| read(&text).map(|motion| (motion, millis))).transpose() {
                Ok(gan) => gan,
                Err(error) => return fail(format!("the GAN's result: {error}")),
            };
            match read(&bvh) {
                Ok(original) => post(Reply::Compared { frames, rows: compare::run(&original, frames, seed, gan) }),
                Err(error) => fail(error),
            }
        }
        Request::LoadModel { bytes, name } => match TrainedModel::from_bytes(&bytes) {
            Ok(model) => {
                post(Reply::Trained { levels: model.levels(), note: format!("loaded from {name}") });
                state.borrow_mut().model = Some(Rc::new(model));
            }
            Err(message) => fail(format!("{name}: {message}")),
        },
    }
}
