//! The web app (wasm32 only): load a clip, watch it, resize it with every method, compare them.
//!
//! One yew component owns the state (`App`); the canvas viewer runs its own animation loop and is
//! told what to show. Engines are reached through their public functions: nothing here touches
//! tensors.

mod clip;
mod compare;
mod dom;
mod length;
mod panels;
mod stage;
mod viewer;

use clip::{Clip, Source};
use length::{Target, Unit};
use std::cell::RefCell;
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
    Unit(Unit),
    Length(f64),
    Compare,
    Compared(compare::Outcome),
    CloseCompare,
}

pub struct App {
    clip: Option<Clip>,
    /// The last load failure, shown until the next successful load.
    error: Option<String>,
    loading: Option<String>,
    dragging: bool,
    canvas: NodeRef,
    viewer: Option<Rc<RefCell<Viewer>>>,
    target: Target,
    seed: u64,
    compare: Option<compare::Outcome>,
    comparing: bool,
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
        let mut app = App {
            clip: None,
            error: None,
            loading: None,
            dragging: false,
            canvas: NodeRef::default(),
            viewer: None,
            target: Target { unit: Unit::Ratio, value: 2.0 },
            seed: 1,
            compare: None,
            comparing: false,
            _keys: keys,
        };
        match dom::query_param("clip").filter(|c| !c.trim().is_empty() && c != "demo") {
            Some(url) => {
                let source = Source::Url(url.clone());
                app.loading = Some(format!("Loading {url} …"));
                ctx.link().send_future(async move { Msg::Load(source, dom::fetch_text(&url).await) });
            }
            None => ctx.link().send_message(Msg::Load(Source::Demo, Ok(DEMO.to_string()))),
        }
        app
    }

    fn rendered(&mut self, _ctx: &Context<Self>, first_render: bool) {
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
                        self.compare = None;
                        self.show(true);
                    }
                    // The previous clip stays loaded.
                    Err(error) => self.error = Some(error),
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
            Msg::Unit(unit) => {
                if let Some(clip) = &self.clip {
                    self.target = self.target.convert(unit, clip.bvh.frames(), clip.fps());
                }
            }
            Msg::Length(value) if value.is_finite() => self.target.value = value,
            Msg::Length(_) => return false,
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
                        { panels::length(self, ctx) }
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
    /// Puts the clip, and the comparison when there is one, in the viewer.
    fn show(&mut self, reframe: bool) {
        let (Some(viewer), Some(clip)) = (&self.viewer, &self.clip) else { return };
        let mut tracks = vec![Track::from_motion("original", &clip.motion)];
        if let Some(outcome) = &self.compare {
            tracks.extend(outcome.rows.iter().map(|row| Track::from_motion(&row.label, &row.motion)));
        }
        viewer.borrow_mut().set_tracks(tracks, reframe);
    }

    fn target_frames(&self) -> Option<usize> {
        self.clip.as_ref().map(|clip| self.target.frames(clip.bvh.frames(), clip.fps()))
    }

    fn start_compare(&mut self, ctx: &Context<Self>) {
        let (Some(clip), Some(frames)) = (&self.clip, self.target_frames()) else { return };
        if self.comparing {
            return;
        }
        self.comparing = true;
        let (motion, seed) = (clip.motion.clone(), self.seed);
        ctx.link().send_future(async move { Msg::Compared(compare::run(&motion, frames, seed).await) });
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
            "c" => Msg::Compare,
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
