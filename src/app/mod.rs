//! The web app (wasm32 only): load a clip, watch it, train on it, resize it, download and share.
//!
//! One yew component owns the state (`App`); the canvas viewer runs its own animation loop and is
//! told what to show. Engines are reached through `engine` (the GAN's Trainer/Model API) and the
//! methods' public functions: nothing here touches tensors.

mod clip;
mod compare;
mod compute;
mod dom;
mod engine;
mod length;
mod panels;
mod plot;
mod share;
mod stage;
mod train;
mod viewer;

use clip::{Clip, Source};
use compute::Compute;
use length::{Target, Unit};
use std::cell::{Cell, RefCell};
use std::rc::Rc;
use viewer::{Layout, Track, Viewer};
use wasm_bindgen::JsCast;
use web_sys::{HtmlInputElement, KeyboardEvent};
use yew::prelude::*;

/// Mounts the app on the page's body.
pub fn start() {
    std::panic::set_hook(Box::new(|info| web_sys::console::error_1(&info.to_string().into())));
    yew::Renderer::<App>::new().render();
}

pub enum Msg {
    Load(Source, Result<String, String>),
    Dragging(bool),
    OpenFile(web_sys::File),
    Key(KeyboardEvent),
    Player(stage::Action),
    Compute(Compute),
    Unit(Unit),
    Length(f64),
    Preset(String),
    Train,
    Cancel,
    Training(train::Update),
    Seed(u64),
    Structure(usize),
    Generate,
    NewVariation,
    Generated(Result<Resized, String>),
    Download,
    SaveModel,
    LoadModel(web_sys::File),
    Share,
    Compare,
    Compared(compare::Outcome),
    CloseCompare,
}

/// The training panel's state.
pub enum Training {
    Idle,
    Running { status: Option<engine::Status>, cancel: Rc<Cell<bool>> },
    Trained { model: Rc<engine::Model>, note: String },
    Failed(String),
}

/// A generated clip and how it was made (for the file name and the share link).
pub struct Resized {
    pub motion: crate::motion::Motion,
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
    compute: Option<Compute>,
    target: Target,
    preset: String,
    seed: u64,
    structure: usize,
    training: Training,
    losses: Vec<plot::Point>,
    result: Option<Resized>,
    generating: bool,
    /// Settings changed while generating: generate again when that run ends.
    generate_again: bool,
    share_link: Option<String>,
    compare: Option<compare::Outcome>,
    comparing: bool,
    /// A share link being reproduced: train and generate once the clip is in.
    pending: Option<share::Link>,
    /// Keeps the page-wide keyboard listener alive.
    _keys: wasm_bindgen::closure::Closure<dyn FnMut(KeyboardEvent)>,
}

impl Component for App {
    type Message = Msg;
    type Properties = ();

    fn create(ctx: &Context<Self>) -> Self {
        let link = ctx.link().clone();
        let keys =
            wasm_bindgen::closure::Closure::<dyn FnMut(KeyboardEvent)>::new(move |e| link.send_message(Msg::Key(e)));
        let _ = dom::document().add_event_listener_with_callback("keydown", keys.as_ref().unchecked_ref());
        ctx.link().send_future(async { Msg::Compute(compute::acquire().await) });

        let shared = share::Link::from_page();
        let mut app = App {
            clip: None,
            error: None,
            loading: None,
            dragging: false,
            canvas: NodeRef::default(),
            plot: NodeRef::default(),
            viewer: None,
            compute: None,
            target: Target { unit: Unit::Ratio, value: 2.0 },
            preset: shared
                .preset
                .clone()
                .filter(|p| engine::preset_label(p).is_some())
                .unwrap_or_else(|| "fast".into()),
            seed: shared.seed.unwrap_or(1),
            structure: shared.structure.unwrap_or(0),
            training: Training::Idle,
            losses: Vec::new(),
            result: None,
            generating: false,
            generate_again: false,
            share_link: None,
            compare: None,
            comparing: false,
            pending: None,
            _keys: keys,
        };
        if let Some(frames) = shared.frames {
            app.target = Target { unit: Unit::Frames, value: frames as f64 };
        }
        match shared.clip.clone().filter(|c| c != "demo") {
            Some(url) => {
                let source = Source::Url(url.clone());
                app.loading = Some(format!("Loading {url} …"));
                ctx.link().send_future(async move { Msg::Load(source, dom::fetch_text(&url).await) });
            }
            None => ctx.link().send_message(Msg::Load(Source::Demo, Ok(DEMO.to_string()))),
        }
        app.pending = shared.wants_result().then_some(shared);
        app
    }

    fn rendered(&mut self, _ctx: &Context<Self>, first_render: bool) {
        if let Some(canvas) = self.plot.cast::<web_sys::HtmlCanvasElement>() {
            let levels = match &self.training {
                Training::Running { status: Some(s), .. } => s.levels,
                _ => self.losses.last().map(|p| p.level + 1).unwrap_or(1),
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
            Msg::Load(source, text) => {
                self.loading = None;
                match text.and_then(|text| Clip::parse(source, &text)) {
                    Ok(clip) => {
                        self.clip = Some(clip);
                        self.error = None;
                        self.reset_results();
                        self.show(true);
                        self.resume_link(ctx);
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
                ctx.link().send_future(async move { Msg::Load(Source::File(name), dom::file_text(&file).await) });
            }
            Msg::Key(event) => return self.key(ctx, event),
            Msg::Player(action) => {
                if let Some(viewer) = &self.viewer {
                    action.apply(&mut viewer.borrow_mut());
                }
            }
            Msg::Compute(compute) => {
                self.compute = Some(compute);
                self.resume_link(ctx);
            }
            Msg::Unit(unit) => {
                if let Some(clip) = &self.clip {
                    self.target = self.target.convert(unit, clip.bvh.frames(), clip.fps());
                }
            }
            Msg::Length(value) if value.is_finite() => self.target.value = value,
            Msg::Length(_) => return false,
            Msg::Preset(preset) => self.preset = preset,
            Msg::Train => self.start_training(ctx),
            Msg::Cancel => {
                if let Training::Running { cancel, .. } = &self.training {
                    cancel.set(true);
                }
            }
            Msg::Training(train::Update::Progress(status)) => {
                if let Some(loss) = status.loss {
                    self.losses.push(loss);
                }
                if let Training::Running { status: shown, .. } = &mut self.training {
                    *shown = Some(status);
                }
            }
            Msg::Training(train::Update::Done(done)) => match done {
                Ok(finished) => {
                    if finished.gpu_lost {
                        self.compute = Some(Compute::cpu("the GPU device was lost"));
                    }
                    let levels = finished.model.levels();
                    self.structure = self.structure.min(levels.saturating_sub(1));
                    self.training = Training::Trained { model: Rc::new(finished.model), note: finished.note };
                    if self.pending.take().is_some() || self.result.is_none() {
                        ctx.link().send_message(Msg::Generate);
                    }
                }
                Err(error) => {
                    self.pending = None;
                    self.training = Training::Failed(error);
                }
            },
            Msg::Seed(seed) => self.seed = seed,
            Msg::Structure(level) => {
                self.structure = level;
                ctx.link().send_message(Msg::Generate);
            }
            Msg::Generate => self.generate(ctx),
            Msg::NewVariation => {
                self.seed = next_seed(self.seed);
                self.generate(ctx);
            }
            Msg::Generated(result) => {
                self.generating = false;
                if std::mem::take(&mut self.generate_again) {
                    self.generate(ctx);
                }
                match result {
                    Ok(result) => {
                        self.result = Some(result);
                        self.share_link = None;
                        self.show(false);
                    }
                    Err(error) => self.training = Training::Failed(error),
                }
            }
            Msg::Download => self.download(),
            Msg::SaveModel => {
                if let (Training::Trained { model, .. }, Some(clip)) = (&self.training, &self.clip) {
                    let name = format!("{}-{}.motif-model", clip.source.stem(), self.preset);
                    if let Err(error) = dom::download(&name, "application/octet-stream", &model.to_bytes()) {
                        self.error = Some(error);
                    }
                }
            }
            Msg::LoadModel(file) => {
                let name = file.name();
                ctx.link().send_future(async move {
                    let model = dom::file_bytes(&file).await.and_then(|bytes| engine::Model::from_bytes(&bytes));
                    Msg::Training(train::Update::Done(
                        model
                            .map(|model| train::Finished {
                                model,
                                note: format!("loaded from {name}"),
                                gpu_lost: false,
                            })
                            .map_err(|e| format!("{name}: {e}")),
                    ))
                });
            }
            Msg::Share => self.share_link = self.share().map(|link| link.url()),
            Msg::Compare => self.start_compare(ctx),
            Msg::Compared(outcome) => {
                self.comparing = false;
                self.compare = Some(outcome);
                self.show(false);
            }
            Msg::CloseCompare => {
                self.compare = None;
                self.show(false);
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
                </header>
                <main>
                    <div class="stage">
                        { stage::canvas(self, ctx) }
                        { stage::transport(self, ctx) }
                    </div>
                    <aside>
                        { panels::status(self) }
                        { panels::clip(self) }
                        { panels::resize(self, ctx) }
                        { panels::result(self, ctx) }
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
    /// Puts the clip, and the result or the comparison, in the viewer.
    fn show(&mut self, reframe: bool) {
        let (Some(viewer), Some(clip)) = (&self.viewer, &self.clip) else { return };
        let mut tracks = vec![Track::from_motion("original", &clip.motion)];
        if let Some(outcome) = &self.compare {
            tracks.extend(outcome.rows.iter().map(|row| Track::from_motion(&row.label, &row.motion)));
        } else if let Some(result) = &self.result {
            tracks.push(Track::from_motion(&format!("result, seed {}", result.seed), &result.motion));
        }
        viewer.borrow_mut().set_tracks(tracks, reframe);
    }

    fn reset_results(&mut self) {
        if let Training::Running { cancel, .. } = &self.training {
            cancel.set(true);
        }
        self.training = Training::Idle;
        self.losses.clear();
        self.result = None;
        self.compare = None;
        self.share_link = None;
    }

    /// Continues a share link once both the clip and the device are ready.
    fn resume_link(&mut self, ctx: &Context<Self>) {
        if self.pending.is_some()
            && self.clip.is_some()
            && self.compute.is_some()
            && matches!(self.training, Training::Idle)
        {
            self.start_training(ctx);
        }
    }

    fn target_frames(&self) -> Option<usize> {
        self.clip.as_ref().map(|clip| self.target.frames(clip.bvh.frames(), clip.fps()))
    }

    fn start_training(&mut self, ctx: &Context<Self>) {
        let (Some(clip), Some(compute)) = (&self.clip, &self.compute) else { return };
        if matches!(self.training, Training::Running { .. }) {
            return;
        }
        let (motion, preset, compute) = (Rc::new(clip.motion.clone()), self.preset.clone(), compute.clone());
        let cancel = Rc::new(Cell::new(false));
        self.training = Training::Running { status: None, cancel: cancel.clone() };
        self.losses.clear();
        self.result = None;
        self.compare = None;
        self.show(false);
        let link = ctx.link().clone();
        wasm_bindgen_futures::spawn_local(train::run(motion, preset, compute, cancel, move |update| {
            link.send_message(Msg::Training(update))
        }));
    }

    fn generate(&mut self, ctx: &Context<Self>) {
        let (Training::Trained { model, .. }, Some(frames), Some(compute)) =
            (&self.training, self.target_frames(), &self.compute)
        else {
            return;
        };
        if self.generating {
            self.generate_again = true;
            return;
        }
        self.generating = true;
        let (model, device, seed, structure) = (model.clone(), compute.device.clone(), self.seed, self.structure);
        ctx.link().send_future(async move {
            let start = dom::now_ms();
            let motion = model.generate(&device, frames, seed, structure).await;
            Msg::Generated(motion.map(|motion| Resized { motion, seed, structure, millis: dom::now_ms() - start }))
        });
    }

    /// `<input>-<frames>f-seed<seed>.bvh`.
    fn result_name(&self) -> Option<String> {
        let (clip, result) = (self.clip.as_ref()?, self.result.as_ref()?);
        Some(format!("{}-{}f-seed{}.bvh", clip.source.stem(), result.motion.frames(), result.seed))
    }

    fn download(&mut self) {
        let (Some(result), Some(name)) = (&self.result, self.result_name()) else { return };
        let text = crate::bvh::write(&result.motion.to_bvh());
        if let Err(error) = dom::download(&name, "text/plain", text.as_bytes()) {
            self.error = Some(error);
        }
    }

    /// The link that reproduces the current result, when the clip came from a link itself.
    fn share(&self) -> Option<share::Link> {
        let clip = self.clip.as_ref()?;
        let result = self.result.as_ref()?;
        Some(share::Link {
            clip: Some(clip.source.share_value()?),
            frames: Some(result.motion.frames()),
            seed: Some(result.seed),
            preset: Some(self.preset.clone()),
            structure: Some(result.structure),
        })
    }

    fn start_compare(&mut self, ctx: &Context<Self>) {
        let (Some(clip), Some(frames)) = (&self.clip, self.target_frames()) else { return };
        if self.comparing {
            return;
        }
        self.comparing = true;
        // The GAN's row is its current result, when that has the requested length.
        let gan = self.result.as_ref().filter(|r| r.motion.frames() == frames).map(|r| (r.motion.clone(), r.millis));
        let (motion, seed) = (clip.motion.clone(), self.seed);
        ctx.link().send_future(async move { Msg::Compared(compare::run(&motion, frames, seed, gan).await) });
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
        let msg = match event.key().as_str() {
            " " => Msg::Player(stage::Action::TogglePlay),
            "ArrowLeft" => Msg::Player(stage::Action::Step(-1)),
            "ArrowRight" => Msg::Player(stage::Action::Step(1)),
            "f" => Msg::Player(stage::Action::Reframe),
            "o" => Msg::Player(stage::Action::ToggleLayout),
            "g" => Msg::Generate,
            "n" => Msg::NewVariation,
            "d" => Msg::Download,
            _ => return false,
        };
        event.prevent_default();
        ctx.link().send_message(msg);
        false
    }

    fn layout(&self) -> Layout {
        self.viewer.as_ref().map(|v| v.borrow().layout).unwrap_or(Layout::SideBySide)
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
        let _ = js_sys::Reflect::set(&window, &key, &dom::now_ms().into());
    }
}

const DEMO: &str = include_str!("../../www/demo.bvh");
