//! The stage: the viewer canvas with its mouse controls, the transport bar, and page-wide drop.

use super::viewer::{Layout, Player, Track, Viewer};
use super::{App, Msg, dom};
use wasm_bindgen::JsCast;
use web_sys::{DragEvent, HtmlInputElement, MouseEvent, WheelEvent};
use yew::html::Scope;
use yew::prelude::*;

/// What the transport controls and shortcuts do to the viewer.
pub enum Action {
    TogglePlay,
    Step(i64),
    Seek(f64),
    Speed(f64),
    Looping(bool),
    ToggleLayout,
    Reframe,
}

impl Action {
    pub fn apply(self, viewer: &mut Viewer) {
        match self {
            Action::TogglePlay => viewer.toggle_play(),
            Action::Step(frames) => viewer.step(frames),
            Action::Seek(time) => viewer.seek(time),
            Action::Speed(speed) => viewer.player.speed = speed,
            Action::Looping(looping) => viewer.player.looping = looping,
            Action::ToggleLayout => {
                viewer.layout = if viewer.layout == Layout::Overlay { Layout::SideBySide } else { Layout::Overlay };
                viewer.reframe();
            }
            Action::Reframe => viewer.reframe(),
        }
    }
}

/// Drag-over, drag-leave and drop for the whole page: a dropped file replaces the clip.
pub fn drop_handlers(link: &Scope<App>) -> (Callback<DragEvent>, Callback<DragEvent>, Callback<DragEvent>) {
    let over = link.callback(|e: DragEvent| {
        e.prevent_default();
        Msg::Dragging(true)
    });
    let leave = link.callback(|e: DragEvent| {
        e.prevent_default();
        Msg::Dragging(false)
    });
    let drop = link.callback(|e: DragEvent| {
        e.prevent_default();
        let file = e.data_transfer().and_then(|d| d.files()).and_then(|f| f.get(0));
        file.map(Msg::OpenFile).unwrap_or(Msg::Dragging(false))
    });
    (over, leave, drop)
}

pub fn canvas(app: &App, ctx: &Context<App>) -> Html {
    let with = |f: fn(&mut Viewer, &MouseEvent)| {
        let viewer = app.viewer.clone();
        Callback::from(move |e: MouseEvent| {
            if let Some(v) = &viewer {
                f(&mut v.borrow_mut(), &e);
            }
        })
    };
    let onmousedown = with(|v, e| v.pointer_down(e.offset_x() as f64, e.offset_y() as f64, e.button() != 0 || e.shift_key()));
    let onmousemove = with(|v, e| v.pointer_move(e.offset_x() as f64, e.offset_y() as f64));
    let onmouseleave = with(|v, _| _ = v.pointer_up());
    let viewer = app.viewer.clone();
    // A click on a joint of the original adds or removes it as a contact joint.
    let onmouseup = ctx.link().batch_callback(move |_: MouseEvent| {
        let viewer = viewer.as_ref()?;
        let (x, y) = viewer.borrow_mut().pointer_up()?;
        let joint = viewer.borrow().joint_at(x, y)?;
        Some(Msg::ToggleFoot(joint))
    });
    let viewer = app.viewer.clone();
    // yew's wheel listener is passive (no preventDefault); the page itself does not scroll.
    let onwheel = Callback::from(move |e: WheelEvent| {
        if let Some(v) = &viewer {
            v.borrow_mut().zoom(e.delta_y());
        }
    });
    let oncontextmenu = Callback::from(|e: MouseEvent| e.prevent_default());
    let ondblclick = ctx.link().callback(|_: MouseEvent| Msg::Player(Action::Reframe));
    html! {
        <canvas ref={app.canvas.clone()} id="viewer" role="img"
            aria-label="3D skeleton viewer: drag to orbit, right-drag or shift-drag to pan, wheel to zoom, double-click to frame, click a joint to make it a contact joint or not"
            {onmousedown} {onmousemove} {onmouseup} {onmouseleave} {onwheel} {oncontextmenu} {ondblclick}>
        </canvas>
    }
}

pub fn transport(app: &App, ctx: &Context<App>) -> Html {
    let link = ctx.link();
    let (speed, looping, play_time) = match &app.viewer {
        Some(v) => {
            let v = v.borrow();
            (v.player.speed, v.player.looping, v.play_time())
        }
        None => (1.0, true, 0.0),
    };
    let layout = app.layout();
    let act = |action: fn() -> Action| link.callback(move |_: MouseEvent| Msg::Player(action()));
    let onscrub =
        link.callback(|e: InputEvent| Msg::Player(Action::Seek(e.target_unchecked_into::<HtmlInputElement>().value_as_number())));
    let onspeed = link.callback(|e: Event| {
        Msg::Player(Action::Speed(e.target_unchecked_into::<web_sys::HtmlSelectElement>().value().parse().unwrap_or(1.0)))
    });
    let onloop = link.callback(|e: Event| Msg::Player(Action::Looping(e.target_unchecked_into::<HtmlInputElement>().checked())));
    let speeds = [0.25, 0.5, 1.0, 1.5, 2.0];
    html! {
        <div class="transport">
            // Its label is written by `show_time`, which sees the clip end and pause.
            <button id="play" onclick={act(|| Action::TogglePlay)} title="Play / pause (space)"></button>
            <button onclick={act(|| Action::Step(-1))} title="Previous frame (←)" aria-label="Previous frame">{"◀"}</button>
            <button onclick={act(|| Action::Step(1))} title="Next frame (→)" aria-label="Next frame">{"▶"}</button>
            <div class="scrub-track">
                <input type="range" class="scrub" id="scrub" min="0" max={play_time.to_string()} step="any"
                    aria-label="Time in seconds" oninput={onscrub}/>
                { super::locks::strip(app, play_time) }
            </div>
            <span class="readout" id="readout" aria-live="off"></span>
            <label>{"Speed "}
                <select id="speed" onchange={onspeed}>
                    { for speeds.iter().map(|s| html! { <option value={s.to_string()} selected={*s == speed}>{format!("{s}×")}</option> }) }
                </select>
            </label>
            <label><input type="checkbox" id="loop" checked={looping} onchange={onloop}/>{" Loop"}</label>
            <button id="layout" onclick={act(|| Action::ToggleLayout)} title="Side by side or overlaid (o)">
                { if layout == Layout::Overlay { "Side by side" } else { "Overlay" } }
            </button>
        </div>
    }
}

/// Writes the frame and time readout and moves the scrub bar (called by the viewer each new
/// frame, outside yew, so playback never re-renders the page).
pub fn show_time(player: &Player, track: &Track) {
    let document = dom::document();
    let frame = track.frame_at(player.time);
    if let Some(readout) = document.get_element_by_id("readout") {
        readout.set_text_content(Some(&format!(
            "frame {} / {} · {:.2} s / {:.2} s",
            frame + 1,
            track.frames(),
            player.time,
            track.play_time()
        )));
    }
    if let Some(scrub) = document.get_element_by_id("scrub") {
        scrub.unchecked_into::<HtmlInputElement>().set_value_as_number(player.time);
    }
    if let Some(play) = document.get_element_by_id("play") {
        play.set_text_content(Some(if player.playing { "Pause" } else { "Play" }));
    }
}
