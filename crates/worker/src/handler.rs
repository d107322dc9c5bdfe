//! The worker's message handler: every request the page sends, answered. One GAN iteration takes
//! more than 50 ms of JavaScript-thread time even on WebGPU (encoding hundreds of kernel launches),
//! so it must not run on the page's main thread.

use crate::compute::{self, Compute};
use crate::engine::TrainedModel;
use crate::{compare, train};
use motif_bvh as bvh;
use motif_motion::Motion;
use motif_motion::length::{Length, Unit};
use motif_motion::locks::{Constraints, Lock, Loop};
use motif_protocol::clock::{now_ms, yield_now};
use motif_protocol::{FromWorker, Id, Level, Looping, Reply, Request, ToWorker, Variation, js, variations};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;
use wasm_bindgen_futures::spawn_local;
use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

/// The device, or the work waiting until it is found.
enum Device {
    Looking(Vec<Box<dyn FnOnce(Compute)>>),
    Found(Compute),
}

struct State {
    device: Device,
    /// The model, and the id of the request that made it: `Generate` names the model it wants.
    model: Option<(Id, Rc<TrainedModel>)>,
    /// The cancel flag of each training still running.
    trainings: HashMap<Id, Rc<Cell<bool>>>,
}

type Shared = Rc<RefCell<State>>;

/// Installs the message handler and looks for WebGPU.
pub fn start() {
    // A panic leaves the module unusable: the page hears why, and starts another worker.
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&info.to_string().into());
        post(&FromWorker::notice(Reply::Crashed { message: info.to_string() }));
    }));
    let state = Shared::new(RefCell::new(State { device: Device::Looking(Vec::new()), model: None, trainings: HashMap::new() }));
    let handler = state.clone();
    let onmessage = Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
        match js::read::<ToWorker>("the page", event.data()) {
            Ok(message) => handle(&handler, message.id, message.request),
            Err(failed) => post(&failed),
        }
    });
    scope().set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
    // The handler lives as long as the worker.
    onmessage.forget();
    post(&FromWorker::notice(Reply::Ready));
    spawn_local(async move {
        let compute = compute::acquire().await;
        let found = std::mem::replace(&mut state.borrow_mut().device, Device::Found(compute.clone()));
        if let Device::Looking(waiting) = found {
            waiting.into_iter().for_each(|work| work(compute.clone()));
        }
    });
}

fn scope() -> DedicatedWorkerGlobalScope {
    js_sys::global().unchecked_into()
}

fn post(message: &FromWorker) {
    // A reply that cannot be written crosses as the sentence that says so, which can.
    let value = js::write(message).or_else(|error| {
        js::write(&FromWorker { version: message.version, id: message.id, reply: Reply::Failed { message: error } })
    });
    if let Ok(value) = value {
        let _ = scope().post_message(&value);
    }
}

fn answer(id: Id, reply: Reply) {
    post(&FromWorker::answer(id, reply));
}

fn fail(id: Id, message: String) {
    answer(id, Reply::Failed { message });
}

/// The clip a request names, as the engines take it: without a T-pose reference frame.
fn clip(text: &str) -> Result<Motion, String> {
    motif_protocol::read_bvh(text).map(|bvh| Motion::from_bvh(&bvh).without_reference_pose())
}

/// The clip of a `Compare`, where every method can make `frames` frames of it (the CLI's range).
fn comparable(original: Motion, frames: usize) -> Result<Motion, String> {
    let length = Length { unit: Unit::Frames, value: frames as f64 };
    length.frames(original.frames(), original.frame_time)?;
    Ok(original)
}

/// Runs `work` on the device once it is found. A request may come while the engine still looks
/// for one: a model kept in the browser can be loaded, and asked for a result, at once.
fn on_device<Work: Future<Output = ()> + 'static>(state: &Shared, work: impl FnOnce(Compute) -> Work + 'static) {
    let run = move |compute| spawn_local(work(compute));
    let found = match &mut state.borrow_mut().device {
        Device::Found(compute) => compute.clone(),
        Device::Looking(waiting) => return waiting.push(Box::new(run)),
    };
    run(found);
}

/// The model the request `made_by` made.
fn held(state: &Shared, made_by: Id) -> Result<Rc<TrainedModel>, String> {
    match &state.borrow().model {
        Some((id, model)) if *id == made_by => Ok(model.clone()),
        _ => Err("the engine no longer holds that model: train or load it again".into()),
    }
}

/// One result and its generation time in ms.
async fn timed_generation(
    model: &TrainedModel,
    compute: &Compute,
    frames: usize,
    seed: u64,
    structure: usize,
    constraints: &Constraints,
) -> Result<(Motion, f64), String> {
    let start = now_ms();
    let motion = model.generate(compute, frames, seed, structure, constraints).await?;
    Ok((motion, now_ms() - start))
}

fn handle(state: &Shared, id: Id, request: Request) {
    match request {
        Request::Start => on_device(state, move |compute| async move { answer(id, Reply::Device { label: compute.label }) }),
        Request::Train { bvh, preset, feet } => {
            let motion = match clip(&bvh) {
                Ok(motion) => motion,
                Err(error) => return fail(id, error),
            };
            let cancel = Rc::new(Cell::new(false));
            state.borrow_mut().trainings.insert(id, cancel.clone());
            let shared = state.clone();
            on_device(state, move |compute| async move {
                let report = |event| match event {
                    train::Event::Progress(status) => answer(id, Reply::Progress(Box::new(status))),
                    train::Event::Moved(cpu) => {
                        answer(id, Reply::Moved { label: cpu.label.clone() });
                        shared.borrow_mut().device = Device::Found(cpu);
                    }
                };
                let outcome = train::run(&motion, (&preset, feet), &compute, &cancel, report).await;
                shared.borrow_mut().trainings.remove(&id);
                match outcome {
                    Ok(finished) => {
                        let (levels, bytes) = (finished.model.levels(), finished.model.to_bytes());
                        answer(id, Reply::Trained { levels, note: finished.note, bytes });
                        shared.borrow_mut().model = Some((id, Rc::new(finished.model)));
                    }
                    Err(message) => fail(id, message),
                }
            });
        }
        // A training that has ended already has nothing to stop.
        Request::Cancel { training } => {
            if let Some(cancel) = state.borrow().trainings.get(&training) {
                cancel.set(true);
            }
        }
        Request::Generate { model, frames, seed, structure, locks, looping } => {
            let model = match held(state, model) {
                Ok(model) => model,
                Err(message) => return fail(id, message),
            };
            let constraints = Constraints {
                locks: locks.into_iter().map(|lock| Lock { frames: lock.start..lock.end, at: lock.at }).collect(),
                looping: looping.map(|mode| match mode {
                    Looping::Tile => Loop::Tile,
                    Looping::InPlace => Loop::InPlace,
                }),
            };
            on_device(state, move |compute| async move {
                match timed_generation(&model, &compute, frames, seed, structure, &constraints).await {
                    Ok((motion, millis)) => {
                        answer(id, Reply::Generated { bvh: bvh::write(&motion.to_bvh()), seed, structure, millis })
                    }
                    Err(message) => fail(id, message),
                }
            });
        }
        Request::Compare { bvh, frames, seed, gan } => {
            let gan = gan.map(|row| held(state, row.model).map(|model| (model, row.structure))).transpose();
            let (original, gan) = match (clip(&bvh).and_then(|original| comparable(original, frames)), gan) {
                (Ok(original), Ok(gan)) => (original, gan),
                (Err(error), _) => return fail(id, error),
                (_, Err(error)) => return fail(id, format!("the GAN's row: {error}")),
            };
            on_device(state, move |compute| async move {
                let gan = match gan {
                    Some((model, structure)) => {
                        match timed_generation(&model, &compute, frames, seed, structure, &Constraints::default()).await {
                            Ok(generated) => Some(generated),
                            Err(error) => return fail(id, format!("the GAN's row: {error}")),
                        }
                    }
                    None => None,
                };
                answer(id, Reply::Compared { frames, rows: compare::run(&original, frames, seed, gan) });
            });
        }
        Request::Variations { model, bvh, frames, seed, count, structure } => {
            let prepared = held(state, model).and_then(|model| Ok((model, clip(&bvh)?, variations::seeds(seed, count)?)));
            let (model, original, seeds) = match prepared {
                Ok(prepared) => prepared,
                Err(message) => return fail(id, message),
            };
            on_device(state, move |compute| async move {
                let mut made = Vec::with_capacity(seeds.len());
                for seed in seeds {
                    let (motion, millis) =
                        match timed_generation(&model, &compute, frames, seed, structure, &Constraints::default()).await {
                            Ok(generated) => generated,
                            Err(message) => return fail(id, format!("variation with seed {seed}: {message}")),
                        };
                    let metrics = motif_metrics::evaluate(&original, &motion).values();
                    made.push(Variation { bvh: bvh::write(&motion.to_bvh()), seed, millis, metrics });
                    // Other requests (a new clip, Compare) are read between variations.
                    yield_now().await;
                }
                answer(id, Reply::Varied { frames, structure, variations: made });
            });
        }
        Request::Pyramid { model, seed } => {
            let model = match held(state, model) {
                Ok(model) => model,
                Err(message) => return fail(id, message),
            };
            on_device(state, move |compute| async move {
                let text = |motion: &Motion| bvh::write(&motion.to_bvh());
                match model.pyramid(&compute, seed).await {
                    Ok(levels) => {
                        let levels = levels
                            .iter()
                            .map(|level| Level {
                                frames: level.frames,
                                fps: 1.0 / level.frame_time,
                                amplitude: level.amplitude,
                                reconstruction: text(&level.reconstruction),
                                sample: text(&level.sample),
                            })
                            .collect();
                        answer(id, Reply::Levels { seed, levels });
                    }
                    Err(message) => fail(id, format!("the pyramid: {message}")),
                }
            });
        }
        Request::LoadModel { bytes, name, bvh } => match clip(&bvh).and_then(|motion| TrainedModel::load(&bytes, &motion)) {
            Ok(model) => {
                answer(id, Reply::Loaded { levels: model.levels(), feet: model.feet() });
                state.borrow_mut().model = Some((id, Rc::new(model)));
            }
            Err(message) => fail(id, format!("{name}: {message}")),
        },
        Request::Crash => panic!("the engine was asked to crash (request {id})"),
    }
}
