//! The web app (wasm32 only): load a clip, watch it, train on it, resize it, download and share,
//! and compare every method.
//!
//! The page runs one yew component (`App`) and the canvas viewer's animation loop. Everything that
//! touches the GAN runs in the engine worker, its own wasm (`crates/worker`), reached by messages
//! (`client`, `motif_protocol`), so training never blocks the page. This package's wasm cannot
//! name burn or the GAN (they are native-only dependencies): the page loads without them.

mod client;
mod clip;
mod compare;
mod crowd;
mod dom;
mod length;
mod locks;
mod panels;
mod plot;
mod pyramid;
mod selection;
mod share;
mod stage;
mod store;
mod viewer;

use clip::{Clip, Demo, Source};
use motif_motion::length::{Length, Unit};
use motif_protocol::waiting::{Incoming, Job, Waiting};
use motif_protocol::{FromWorker, GanRow, Id, LockRange, Looping, Reply, Request};
use std::cell::RefCell;
use std::rc::Rc;
use viewer::{Layout, Track, Viewer};
use wasm_bindgen::JsCast;
use web_sys::{HtmlInputElement, KeyboardEvent};
use yew::prelude::*;

/// Starts the UI.
pub fn start() {
    std::panic::set_hook(Box::new(|info| web_sys::console::error_1(&info.to_string().into())));
    yew::Renderer::<App>::new().render();
}

pub enum Msg {
    Load(Source, Result<Vec<u8>, String>),
    Dragging(bool),
    OpenFile(web_sys::File),
    OpenDemo(Demo),
    Key(KeyboardEvent),
    Player(stage::Action),
    Selection(selection::Edit),
    /// A click on this joint of the original: it becomes a contact joint, or stops being one.
    ToggleFoot(usize),
    /// Back to the contact joints found from the motion.
    FoundFeet,
    Unit(Unit),
    Length(f64),
    Preset(String),
    Train,
    Cancel,
    Engine(FromWorker),
    Seed(u64),
    Structure(usize),
    Generate,
    NewVariation,
    Download,
    Format(motif_export::Format),
    SaveModel,
    LoadModel(web_sys::File),
    ModelFile(String, Result<Vec<u8>, String>),
    Share,
    Compare,
    CloseCompare,
    /// A click on the figure of this track in the viewer.
    ClickTrack(usize),
    Variations,
    VariationCount(usize),
    PickVariation(usize),
    CloseVariations,
    Pyramid,
    ClosePyramid,
    /// What the browser keeps for the clip whose key is given (`store`).
    Shelf(String, Result<Option<store::Kept>, String>),
    /// The model of the clip whose key is given was kept, or why not.
    Stored(String, Result<(), String>),
    UseKept,
    Lock(locks::Edit),
}

/// The training panel's state (the model runs in the worker; the page keeps its file).
pub enum Training {
    Idle,
    Running { status: Option<motif_protocol::Status> },
    Trained { levels: usize, note: String },
    Failed(String),
}

/// The trained model as the page keeps it: its file, to save and to give to a restarted engine.
struct Model {
    bytes: Vec<u8>,
    /// The request that made it in the engine now; none while it is being given back.
    id: Option<Id>,
    /// The contact joints it was trained on (those sent with Train, or its file's).
    feet: Vec<usize>,
}

/// A generated clip and how it was made (for the file name and the share link).
pub struct Resized {
    pub motion: motif_motion::Motion,
    /// The BVH text the worker wrote: shown, downloaded and shared as is.
    pub text: String,
    pub seed: u64,
    pub structure: usize,
    pub millis: f64,
}

pub struct App {
    clip: Option<Clip>,
    /// The last load failure, shown until the next successful load.
    error: Option<String>,
    loading: Option<String>,
    dragging: bool,
    canvas: NodeRef,
    plot: NodeRef,
    viewer: Option<Rc<RefCell<Viewer>>>,
    engine: Option<client::Engine>,
    /// The requests whose answers the page still wants.
    waiting: Waiting,
    /// What the worker says about its device, once it has looked.
    device: Option<String>,
    target: Length,
    preset: String,
    seed: u64,
    structure: usize,
    /// Locked ranges and the loop switch for the next results.
    locks: locks::Locks,
    training: Training,
    model: Option<Model>,
    /// A model file being loaded (name and bytes): it replaces `model` once the engine takes it.
    offered: Option<(String, Vec<u8>)>,
    losses: Vec<motif_protocol::Point>,
    result: Option<Resized>,
    /// What Download writes the result as.
    format: motif_export::Format,
    /// Settings changed while generating: generate again when that run ends.
    generate_again: bool,
    share_link: Option<String>,
    compare: Option<compare::Outcome>,
    /// The variations shown as a crowd, and how many the next request asks for.
    crowd: Option<crowd::Crowd>,
    variation_count: usize,
    /// Every level's reconstruction and sample, shown in the viewer.
    pyramid: Option<pyramid::Pyramid>,
    /// The clip's model kept in the browser from an earlier visit, or why none is kept.
    shelf: store::Shelf,
    /// A share link being reproduced: train and generate once the clip and device are ready.
    pending: Option<share::Link>,
    /// Frames of the original selected on the timeline: the loop range, what a trim keeps.
    pub selection: Option<crate::player::Selection>,
    /// Where a drag on the timeline started.
    selecting: Option<usize>,
    /// The whole clip, while the loaded one is trimmed from it.
    untrimmed: Option<selection::Untrimmed>,
    /// The contact joints sent with the training under way.
    training_feet: Vec<usize>,
    /// Keeps the page-wide keyboard listener alive.
    _keys: wasm_bindgen::closure::Closure<dyn FnMut(KeyboardEvent)>,
}

impl Component for App {
    type Message = Msg;
    type Properties = ();

    fn create(ctx: &Context<Self>) -> Self {
        let link = ctx.link().clone();
        let keys = wasm_bindgen::closure::Closure::<dyn FnMut(KeyboardEvent)>::new(move |e| link.send_message(Msg::Key(e)));
        let _ = dom::document().add_event_listener_with_callback("keydown", keys.as_ref().unchecked_ref());
        let shared = share::Link::from_page();
        let mut app = App {
            clip: None,
            error: None,
            loading: None,
            dragging: false,
            canvas: NodeRef::default(),
            plot: NodeRef::default(),
            viewer: None,
            engine: None,
            waiting: Waiting::default(),
            device: None,
            target: Length { unit: Unit::Ratio, value: 2.0 },
            preset: shared
                .preset
                .clone()
                .filter(|p| motif_protocol::presets::label(p).is_some())
                .unwrap_or_else(|| "fast".into()),
            seed: shared.seed.unwrap_or(1),
            structure: shared.structure.unwrap_or(0),
            locks: locks::Locks::default(),
            training: Training::Idle,
            model: None,
            offered: None,
            losses: Vec::new(),
            result: None,
            generate_again: false,
            share_link: None,
            format: motif_export::Format::Bvh,
            compare: None,
            crowd: None,
            variation_count: motif_protocol::variations::DEFAULT_COUNT,
            pyramid: None,
            shelf: store::Shelf::Unknown,
            pending: None,
            selection: None,
            selecting: None,
            untrimmed: None,
            training_feet: Vec::new(),
            _keys: keys,
        };
        app.start_engine(ctx);
        if let Some(frames) = shared.frames {
            app.target = Length { unit: Unit::Frames, value: frames as f64 };
        }
        match shared.clip.clone().filter(|c| Demo::from_name(c).is_none()) {
            Some(url) => {
                let source = Source::Url(url.clone());
                app.loading = Some(format!("Loading {url} …"));
                ctx.link().send_future(async move { Msg::Load(source, dom::fetch_bytes(&url).await) });
            }
            None => {
                let demo = shared.clip.as_deref().and_then(Demo::from_name).unwrap_or(Demo::Dance);
                ctx.link().send_message(Msg::OpenDemo(demo));
            }
        }
        app.pending = shared.wants_result().then_some(shared);
        app
    }

    fn rendered(&mut self, _ctx: &Context<Self>, first_render: bool) {
        if let Some(canvas) = self.plot.cast::<web_sys::HtmlCanvasElement>() {
            let levels = match &self.training {
                Training::Running { status: Some(s) } => s.levels,
                Training::Trained { levels, .. } => *levels,
                _ => 1,
            };
            plot::draw(&canvas, &self.losses, levels);
        }
        if !first_render {
            return;
        }
        let Some(canvas) = self.canvas.cast::<web_sys::HtmlCanvasElement>() else { return };
        match Viewer::new(canvas) {
            Ok(mut viewer) => {
                viewer.on_frame = Some(Box::new(stage::show_time));
                let viewer = Rc::new(RefCell::new(viewer));
                viewer::run(viewer.clone());
                self.viewer = Some(viewer);
                self.show(true);
            }
            Err(error) => self.error = Some(error),
        }
    }

    fn update(&mut self, ctx: &Context<Self>, msg: Msg) -> bool {
        match msg {
            Msg::Load(source, bytes) => {
                self.loading = None;
                match bytes.and_then(|bytes| Clip::parse(source, &bytes)) {
                    Ok(clip) => {
                        let key = store::key(&clip.text);
                        ctx.link().send_future(async move { Msg::Shelf(key.clone(), store::load(&key).await) });
                        self.clip = Some(clip);
                        self.error = None;
                        self.reset_results();
                        self.show(true);
                        self.forget_selection();
                        self.resume_link();
                    }
                    // The previous clip stays loaded.
                    Err(error) => {
                        self.error = Some(error);
                        self.pending = None;
                    }
                }
                mark_ready();
            }
            Msg::Dragging(dragging) => self.dragging = dragging,
            Msg::OpenFile(file) => {
                self.dragging = false;
                let name = file.name();
                self.loading = Some(format!("Reading {name} …"));
                ctx.link().send_future(async move { Msg::Load(Source::File(name), dom::file_bytes(&file).await) });
            }
            Msg::OpenDemo(demo) => ctx.link().send_message(Msg::Load(Source::Demo(demo), Ok(demo.text().as_bytes().to_vec()))),
            Msg::Key(event) => return self.key(ctx, event),
            Msg::Player(action) => {
                if let Some(viewer) = &self.viewer {
                    action.apply(&mut viewer.borrow_mut());
                }
            }
            Msg::Selection(edit) => return self.edit_selection(edit),
            Msg::ToggleFoot(joint) => {
                let Some(clip) = &mut self.clip else { return false };
                clip.toggle_foot(joint);
                self.show(false);
            }
            Msg::FoundFeet => {
                let Some(clip) = &mut self.clip else { return false };
                clip.feet = clip.found_feet.clone();
                self.show(false);
            }
            Msg::Unit(unit) => {
                if let Some(clip) = &self.clip {
                    self.target = length::convert(self.target, unit, clip.performance_frames, clip.bvh.frame_time);
                }
            }
            Msg::Length(value) if value.is_finite() => self.target.value = value,
            Msg::Length(_) => return false,
            Msg::Preset(preset) => self.preset = preset,
            Msg::Train => self.start_training(),
            Msg::Cancel => self.cancel_training(),
            Msg::Engine(message) => self.engine_message(ctx, message),
            Msg::Seed(seed) => self.seed = seed,
            Msg::Structure(level) => {
                self.structure = level;
                self.generate();
            }
            Msg::Generate => self.generate(),
            Msg::NewVariation => {
                self.seed = next_seed(self.seed);
                self.generate();
            }
            Msg::Download => {
                if let (Some(result), Some(name)) = (&self.result, self.result_name()) {
                    let format = self.format;
                    // BVH is the worker's text as is: what is shown and shared.
                    let bytes = match format {
                        motif_export::Format::Bvh => Ok(result.text.as_bytes().to_vec()),
                        _ => format.write(&result.motion, motif_export::Conversion::of(&result.motion)),
                    };
                    self.report(bytes.and_then(|bytes| dom::download(&name, format.mime(), &bytes)));
                }
            }
            Msg::Format(format) => self.format = format,
            Msg::SaveModel => {
                if let Some(model) = &self.model {
                    let name = match &self.clip {
                        Some(clip) => format!("{}-{}.motif-model", clip.source.stem(), self.preset),
                        None => "model.motif-model".into(),
                    };
                    self.report(dom::download(&name, "application/octet-stream", &model.bytes));
                }
            }
            Msg::LoadModel(file) => {
                let name = file.name();
                ctx.link().send_future(async move { Msg::ModelFile(name, dom::file_bytes(&file).await) });
            }
            Msg::ModelFile(name, bytes) => match bytes {
                Ok(bytes) => self.load_model(name, bytes),
                Err(error) => self.error = Some(format!("{name}: {error}")),
            },
            Msg::Share => self.share_link = self.share().map(|link| link.url()),
            Msg::Compare => self.start_compare(),
            Msg::CloseCompare => {
                self.compare = None;
                self.show(false);
            }
            // The first track is the original; the crowd's members follow it.
            Msg::ClickTrack(track) => match (self.compare.is_none(), track.checked_sub(1)) {
                (true, Some(member)) => self.pick_variation(member),
                _ => return false,
            },
            Msg::Variations => self.start_variations(),
            Msg::VariationCount(count) => self.variation_count = count.min(motif_protocol::variations::MAX_COUNT),
            Msg::PickVariation(member) => self.pick_variation(member),
            Msg::CloseVariations => {
                self.forget_variations();
                self.show(false);
            }
            Msg::Pyramid => self.start_pyramid(),
            Msg::ClosePyramid => {
                self.forget_pyramid();
                self.show(false);
            }
            Msg::Shelf(key, kept) if self.clip_key().as_ref() == Some(&key) => {
                self.shelf = match kept {
                    Ok(Some(kept)) => store::Shelf::Offered(kept),
                    Ok(None) => store::Shelf::Unknown,
                    Err(why) => store::Shelf::Unavailable(why),
                }
            }
            Msg::Stored(key, stored) if self.clip_key().as_ref() == Some(&key) => {
                self.shelf = match stored {
                    Ok(()) => store::Shelf::Kept,
                    Err(why) => store::Shelf::Unavailable(why),
                }
            }
            // About a clip no longer shown.
            Msg::Shelf(..) | Msg::Stored(..) => return false,
            Msg::UseKept => {
                if let store::Shelf::Offered(kept) = std::mem::take(&mut self.shelf) {
                    self.load_model("the last model kept in this browser".into(), kept.bytes);
                }
            }
            Msg::Lock(edit) => {
                let duration = self.clip.as_ref().map_or(0.0, |c| c.performance_frames as f64 * c.bvh.frame_time);
                self.locks.edit(edit, duration);
            }
        }
        true
    }

    fn view(&self, ctx: &Context<Self>) -> Html {
        let link = ctx.link();
        let (ondragover, ondragleave, ondrop) = stage::drop_handlers(link);
        let onpick = link.batch_callback(|e: Event| {
            let input: HtmlInputElement = e.target_unchecked_into();
            let file = input.files().and_then(|f| f.get(0));
            input.set_value("");
            file.map(Msg::OpenFile)
        });
        let source = self.clip.as_ref().map(|c| c.source.describe()).unwrap_or_default();
        html! {
            <div class={classes!("app", self.dragging.then_some("dragging"))} {ondragover} {ondragleave} {ondrop}>
                <header>
                    <h1>{"Motif"}</h1>
                    <span class="source" id="source" title={source.clone()}>{source}</span>
                    <span class="spacer"></span>
                    <label>
                        {"Open BVH: "}
                        <input type="file" id="file" accept=".bvh,.BVH" onchange={onpick}/>
                    </label>
                    <span class="muted">{"or drop a .bvh file anywhere"}</span>
                    <label>{"Demo: "}{ demo_menu(self, ctx) }</label>
                </header>
                <main>
                    <div class="stage">
                        { stage::canvas(self, ctx) }
                        { selection::timeline(self, ctx) }
                        { stage::transport(self, ctx) }
                    </div>
                    <aside>
                        { panels::status(self) }
                        { panels::clip(self, ctx) }
                        { panels::resize(self, ctx) }
                        { store::panel(self, ctx) }
                        { panels::result(self, ctx) }
                        { crowd::panel(self, ctx) }
                        { pyramid::panel(self, ctx) }
                        { compare::panel(self, ctx) }
                        { panels::how_it_works() }
                        { panels::shortcuts() }
                    </aside>
                </main>
            </div>
        }
    }
}

impl App {
    /// Starts the engine worker (again, after a crash): it looks for its device, and gets back the
    /// model the page keeps.
    fn start_engine(&mut self, ctx: &Context<Self>) {
        // The old worker, if any, is stopped first.
        self.engine = None;
        self.device = None;
        let link = ctx.link().clone();
        match client::Engine::spawn(move |message| link.send_message(Msg::Engine(message))) {
            Ok(engine) => self.engine = Some(engine),
            Err(error) => {
                self.error = Some(format!("The training engine could not start: {error}"));
                return;
            }
        }
        self.send(Job::Start, Request::Start);
        let (Some(model), Some(clip)) = (&mut self.model, &self.clip) else { return };
        model.id = None;
        let request = Request::LoadModel { bytes: model.bytes.clone(), name: "the kept model".into(), bvh: clip.text.clone() };
        self.send(Job::Model, request);
    }

    /// Sends a `job` request: the answer to the one before it, if any, is dropped from now on.
    fn send(&mut self, job: Job, request: Request) {
        let id = self.waiting.send(job);
        self.post(id, request);
    }

    fn post(&mut self, id: Id, request: Request) {
        if let Some(engine) = &self.engine {
            let sent = engine.send(id, request);
            self.report(sent);
        }
    }

    fn report(&mut self, outcome: Result<(), String>) {
        if let Err(error) = outcome {
            self.error = Some(error);
        }
    }

    /// Stops the running training early: it still answers with the levels trained so far, which
    /// the page takes unless it has stopped waiting for them.
    fn cancel_training(&mut self) {
        if let (Training::Running { .. }, Some(training)) = (&self.training, self.waiting.id(Job::Model)) {
            let id = self.waiting.issue();
            self.post(id, Request::Cancel { training });
        }
    }

    fn load_model(&mut self, name: String, bytes: Vec<u8>) {
        let Some(clip) = &self.clip else { return };
        let request = Request::LoadModel { bytes: bytes.clone(), name: name.clone(), bvh: clip.text.clone() };
        // The file replaces a training under way.
        self.cancel_training();
        if matches!(self.training, Training::Running { .. }) {
            self.training = Training::Idle;
        }
        self.send(Job::Model, request);
        self.offered = Some((name, bytes));
    }

    fn engine_message(&mut self, ctx: &Context<Self>, message: FromWorker) {
        match self.waiting.sort(message) {
            Incoming::Answer { job, id, reply } => {
                let trained = matches!(reply, Reply::Trained { .. });
                self.engine_reply(job, id, reply);
                if trained {
                    self.keep_model(ctx);
                }
            }
            Incoming::Notice(Reply::Crashed { message }) => self.engine_crashed(ctx, message),
            Incoming::Notice(Reply::Failed { message }) => self.error = Some(message),
            // The engine's wasm has loaded: the training panel says it now looks for a device.
            Incoming::Notice(Reply::Ready) => {}
            Incoming::Notice(_) => self.error = Some("the engine sent an answer to no request".into()),
            Incoming::Stale => {}
        }
    }

    fn engine_reply(&mut self, job: Job, id: Id, reply: Reply) {
        match reply {
            Reply::Device { label } => {
                self.device = Some(label);
                self.resume_link();
            }
            Reply::Moved { label } => self.device = Some(label),
            Reply::Progress(status) => {
                if let Some(loss) = status.loss {
                    self.losses.push(loss);
                }
                if let Training::Running { status: shown } = &mut self.training {
                    *shown = Some(*status);
                }
            }
            Reply::Trained { levels, note, bytes } => {
                self.model = Some(Model { bytes, id: Some(id), feet: std::mem::take(&mut self.training_feet) });
                self.trained(levels, note);
            }
            Reply::Loaded { levels, feet } => match self.offered.take() {
                Some((name, bytes)) => {
                    let Some(clip) = &mut self.clip else { return };
                    clip.feet = feet.map(|names| clip.joints_named(&names)).unwrap_or_else(|| clip.found_feet.clone());
                    self.model = Some(Model { bytes, id: Some(id), feet: clip.feet.clone() });
                    self.show(false);
                    self.trained(levels, format!("loaded from {name}"));
                }
                // The kept model, back in a restarted engine.
                None => {
                    if let Some(model) = &mut self.model {
                        model.id = Some(id);
                    }
                }
            },
            Reply::Generated { bvh, seed, structure, millis } => {
                match motif_protocol::read_bvh(&bvh) {
                    Ok(parsed) => {
                        let motion = motif_motion::Motion::from_bvh(&parsed);
                        self.result = Some(Resized { motion, text: bvh, seed, structure, millis });
                        self.share_link = None;
                        self.show(false);
                    }
                    Err(error) => self.training = Training::Failed(format!("the engine wrote a bad file: {error}")),
                }
                if std::mem::take(&mut self.generate_again) {
                    self.generate();
                }
            }
            Reply::Compared { frames, rows } => {
                match compare::Outcome::from_rows(frames, rows) {
                    Ok(outcome) => self.compare = Some(outcome),
                    Err(error) => self.error = Some(error),
                }
                self.show(false);
            }
            Reply::Varied { frames, structure, variations } => {
                match crowd::Crowd::from_reply(frames, structure, variations) {
                    Ok(crowd) => {
                        self.crowd = Some(crowd);
                        self.compare = None;
                        self.pyramid = None;
                    }
                    Err(error) => self.error = Some(error),
                }
                self.show(false);
            }
            Reply::Levels { seed, levels } => {
                match pyramid::Pyramid::from_reply(seed, levels) {
                    Ok(pyramid) => {
                        self.pyramid = Some(pyramid);
                        self.compare = None;
                        self.crowd = None;
                    }
                    Err(error) => self.error = Some(error),
                }
                self.show(false);
            }
            Reply::Failed { message } => self.failed(job, message),
            Reply::Ready | Reply::Crashed { .. } => self.error = Some(format!("the engine answered request {id} out of turn")),
        }
    }

    /// A model is ready, trained or loaded: the first result comes without asking (and a share
    /// link's result, with its seed).
    fn trained(&mut self, levels: usize, note: String) {
        self.structure = self.structure.min(levels.saturating_sub(1));
        self.training = Training::Trained { levels, note };
        self.pending = None;
        self.forget_variations();
        self.forget_pyramid();
        // A result still coming from the model before is not this model's.
        self.forget_generation();
        self.generate();
    }

    fn failed(&mut self, job: Job, message: String) {
        self.pending = None;
        match job {
            // A refused file leaves the model before it in place.
            Job::Model if self.offered.take().is_some() => self.error = Some(message),
            Job::Model => {
                self.model = None;
                self.training = Training::Failed(message);
            }
            Job::Generate => {
                self.generate_again = false;
                self.error = Some(message);
            }
            Job::Start | Job::Compare | Job::Variations | Job::Pyramid => self.error = Some(message),
        }
    }

    /// The worker stopped (a panic, or out of memory): a new one starts, and gets the model back.
    fn engine_crashed(&mut self, ctx: &Context<Self>, message: String) {
        // One that never read a message would fail the same way again.
        if !self.engine.as_ref().is_some_and(client::Engine::started) {
            self.engine = None;
            self.error = Some(format!("The training engine could not start: {message}"));
            return;
        }
        self.waiting.forget_all();
        self.generate_again = false;
        self.offered = None;
        self.pending = None;
        if matches!(self.training, Training::Running { .. }) {
            self.training = Training::Failed("the engine stopped during training".into());
        }
        let kept = if self.model.is_some() { "the clip and the trained model are kept" } else { "the clip is kept" };
        self.error = Some(format!(
            "The engine stopped ({message}) and was restarted: {kept}. If it stops again, try a shorter length \
             or a faster preset: it may have run out of memory."
        ));
        self.start_engine(ctx);
    }

    /// Puts the clip, and the result or the comparison, in the viewer.
    fn show(&mut self, reframe: bool) {
        let (Some(viewer), Some(clip)) = (&self.viewer, &self.clip) else { return };
        // Every track has the clip's skeleton, so its feet.
        let feet = &clip.feet;
        let mut tracks = vec![Track::from_motion("original", &clip.motion, feet)];
        if let Some(outcome) = &self.compare {
            tracks.extend(outcome.rows.iter().map(|row| Track::from_motion(&row.label, &row.motion, feet)));
        } else if let Some(crowd) = &self.crowd {
            tracks.extend(crowd.tracks(feet));
        } else if let Some(pyramid) = &self.pyramid {
            tracks.extend(pyramid.tracks(feet));
        } else if let Some(result) = &self.result {
            tracks.push(Track::from_motion(&format!("result, seed {}", result.seed), &result.motion, feet));
        }
        viewer.borrow_mut().set_tracks(tracks, reframe);
    }

    /// A new clip: what was trained on the old one no longer applies.
    fn reset_results(&mut self) {
        self.cancel_training();
        // Answers to what was asked for the old clip are dropped when they come.
        self.waiting.forget(Job::Model);
        self.waiting.forget(Job::Compare);
        self.forget_variations();
        self.forget_pyramid();
        self.forget_generation();
        self.model = None;
        self.offered = None;
        self.training = Training::Idle;
        self.losses.clear();
        self.result = None;
        self.compare = None;
        self.share_link = None;
        self.locks = locks::Locks::default();
    }

    /// Continues a share link once both the clip and the device are ready.
    fn resume_link(&mut self) {
        let ready = self.clip.is_some() && self.device.is_some() && matches!(self.training, Training::Idle);
        if self.pending.is_some() && ready {
            self.start_training();
        }
    }

    fn target_frames(&self) -> Option<usize> {
        self.clip.as_ref().and_then(|clip| self.target.nearest(clip.performance_frames, clip.bvh.frame_time))
    }

    fn start_training(&mut self) {
        let Some(clip) = &self.clip else { return };
        if matches!(self.training, Training::Running { .. }) || self.device.is_none() {
            return;
        }
        let request = Request::Train { bvh: clip.text.clone(), preset: self.preset.clone(), feet: clip.chosen_feet() };
        self.training_feet = clip.feet.clone();
        self.send(Job::Model, request);
        self.forget_generation();
        self.model = None;
        self.offered = None;
        self.training = Training::Running { status: None };
        self.losses.clear();
        self.result = None;
        self.compare = None;
        self.forget_variations();
        self.forget_pyramid();
        self.show(false);
    }

    fn generate(&mut self) {
        let model = self.model.as_ref().and_then(|m| m.id);
        let (Training::Trained { .. }, Some(model), Some(frames)) = (&self.training, model, self.target_frames()) else {
            return;
        };
        if self.generating() {
            self.generate_again = true;
            return;
        }
        let (locks, looping) = self.constraints();
        self.send(Job::Generate, Request::Generate { model, frames, seed: self.seed, structure: self.structure, locks, looping });
    }

    /// The locks in frames of the clip the engine trains on (and of the result, at the same
    /// rate), and the loop switch.
    fn constraints(&self) -> (Vec<LockRange>, Option<Looping>) {
        let frame_time = self.clip.as_ref().map_or(1.0, |c| c.bvh.frame_time);
        (self.locks.frames(frame_time), self.locks.looping())
    }

    /// Stops waiting for the result being generated, and for the one asked for after it.
    fn forget_generation(&mut self) {
        self.waiting.forget(Job::Generate);
        self.generate_again = false;
    }

    pub fn generating(&self) -> bool {
        self.waiting.is_waiting(Job::Generate)
    }

    pub fn comparing(&self) -> bool {
        self.waiting.is_waiting(Job::Compare)
    }

    /// The shown clip's key in the browser's model store.
    fn clip_key(&self) -> Option<String> {
        self.clip.as_ref().map(|clip| store::key(&clip.text))
    }

    /// Keeps the model just trained in the browser, for this clip's next visit.
    fn keep_model(&mut self, ctx: &Context<Self>) {
        let (Some(key), Some(model), Training::Trained { levels, .. }) = (self.clip_key(), &self.model, &self.training) else {
            return;
        };
        let kept = store::Kept { bytes: model.bytes.clone(), preset: self.preset.clone(), levels: *levels };
        ctx.link().send_future(async move { Msg::Stored(key.clone(), store::save(&key, &kept).await) });
    }

    pub fn varying(&self) -> bool {
        self.waiting.is_waiting(Job::Variations)
    }

    /// Asks for the crowd: `variation_count` results from the seed on, at the target length.
    fn start_variations(&mut self) {
        let (Some(clip), Some(frames)) = (&self.clip, self.target_frames()) else { return };
        let model = self.model.as_ref().and_then(|m| m.id);
        let (Training::Trained { .. }, Some(model), false) = (&self.training, model, self.varying()) else { return };
        let request = Request::Variations {
            model,
            bvh: clip.text.clone(),
            frames,
            seed: self.seed,
            count: self.variation_count,
            structure: self.structure,
        };
        self.send(Job::Variations, request);
    }

    /// Makes the crowd's member `index` the result (download, share link with its seed).
    fn pick_variation(&mut self, index: usize) {
        let Some(result) = self.crowd.as_mut().and_then(|crowd| crowd.choose(index)) else { return };
        self.seed = result.seed;
        self.result = Some(result);
        self.share_link = None;
        self.show(false);
    }

    /// Drops the crowd, and the one being generated: they came from another model or clip.
    fn forget_variations(&mut self) {
        self.waiting.forget(Job::Variations);
        self.crowd = None;
    }

    pub fn building_pyramid(&self) -> bool {
        self.waiting.is_waiting(Job::Pyramid)
    }

    /// Asks for every level's reconstruction and a sample with the Result panel's seed.
    fn start_pyramid(&mut self) {
        let model = self.model.as_ref().and_then(|m| m.id);
        let (Training::Trained { .. }, Some(model), false) = (&self.training, model, self.building_pyramid()) else { return };
        self.send(Job::Pyramid, Request::Pyramid { model, seed: self.seed });
    }

    /// Drops the pyramid shown, and the one coming: they came from another model or clip.
    fn forget_pyramid(&mut self) {
        self.waiting.forget(Job::Pyramid);
        self.pyramid = None;
    }

    /// `<input>-<frames>f-seed<seed>.bvh`.
    fn result_name(&self) -> Option<String> {
        let (clip, result) = (self.clip.as_ref()?, self.result.as_ref()?);
        Some(format!("{}-{}f-seed{}.{}", clip.source.stem(), result.motion.frames(), result.seed, self.format.name()))
    }

    /// The link that reproduces the current result, when the clip came from a link itself (and
    /// is not trimmed: a link names a whole clip).
    fn share(&self) -> Option<share::Link> {
        let clip = self.clip.as_ref().filter(|_| self.untrimmed.is_none())?;
        let result = self.result.as_ref()?;
        Some(share::Link {
            clip: Some(clip.source.share_value()?),
            frames: Some(result.motion.frames()),
            seed: Some(result.seed),
            preset: Some(self.preset.clone()),
            structure: Some(result.structure),
        })
    }

    fn start_compare(&mut self) {
        let (Some(clip), Some(frames)) = (&self.clip, self.target_frames()) else { return };
        if self.comparing() {
            return;
        }
        // Once a model is trained, the engine generates the GAN's row at this length and seed.
        let model = self.model.as_ref().and_then(|m| m.id).filter(|_| matches!(self.training, Training::Trained { .. }));
        let gan = model.map(|model| GanRow { model, structure: self.structure });
        let request = Request::Compare { bvh: clip.text.clone(), frames, seed: self.seed, gan };
        self.send(Job::Compare, request);
    }

    fn key(&mut self, ctx: &Context<Self>, event: KeyboardEvent) -> bool {
        // Typing in a field keeps its keys.
        let typing = event
            .target()
            .and_then(|t| t.dyn_into::<HtmlInputElement>().ok())
            .is_some_and(|input| !matches!(input.type_().as_str(), "range" | "checkbox" | "button" | "file"));
        if typing || event.ctrl_key() || event.meta_key() || event.alt_key() {
            return false;
        }
        let key = event.key();
        let player = stage::Action::for_key(&key).map(Msg::Player);
        let msg = match player.or_else(|| selection::Edit::for_key(&key).map(Msg::Selection)) {
            Some(msg) => msg,
            None => match key.as_str() {
                "g" => Msg::Generate,
                "n" => Msg::NewVariation,
                "d" => Msg::Download,
                "c" => Msg::Compare,
                "v" => Msg::Variations,
                _ => return false,
            },
        };
        event.prevent_default();
        ctx.link().send_message(msg);
        false
    }

    fn layout(&self) -> Layout {
        self.viewer.as_ref().map(|v| v.borrow().layout).unwrap_or(Layout::SideBySide)
    }
}

/// The embedded demo clips; the one shown is selected.
fn demo_menu(app: &App, ctx: &Context<App>) -> Html {
    let shown = app.clip.as_ref().and_then(|c| match c.source {
        Source::Demo(demo) => Some(demo),
        _ => None,
    });
    let onchange = ctx.link().batch_callback(|e: Event| {
        Demo::from_name(&e.target_unchecked_into::<web_sys::HtmlSelectElement>().value()).map(Msg::OpenDemo)
    });
    html! {
        <select id="demo-clip" {onchange}>
            if shown.is_none() { <option value="" selected=true>{"choose…"}</option> }
            { for Demo::ALL.into_iter().map(|demo| html! {
                <option value={demo.name()} selected={shown == Some(demo)}>{demo.label()}</option>
            }) }
        </select>
    }
}

/// A new seed that is easy to read and type (the variation button).
fn next_seed(seed: u64) -> u64 {
    seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407) % 100_000
}

/// Records when the first load has finished and the page answers input (`window.motifReady`, ms
/// since navigation): the time-to-interactive figure.
fn mark_ready() {
    let window = dom::window();
    let key = wasm_bindgen::JsValue::from_str("motifReady");
    if js_sys::Reflect::get(&window, &key).is_ok_and(|v| v.is_undefined()) {
        let _ = js_sys::Reflect::set(&window, &key, &motif_protocol::clock::now_ms().into());
    }
}
