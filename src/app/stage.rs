//! The stage: the viewer canvas with its mouse controls, the transport bar, and page-wide drop.

use super::viewer::{Layout, Track, Viewer};
use super::{App, Msg, dom};
use crate::player::{Player, SPEEDS, next_speed};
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
    /// The next offered speed up (true) or down.
    NextSpeed(bool),
    Looping(bool),
    ToggleLooping,
    /// The scrub bar is taken (true: playback pauses) or let go (it resumes).
    Scrub(bool),
    ToggleFollow,
    ToggleTrail,
    ToggleLayout,
    Reframe,
}

impl Action {
    pub fn apply(self, viewer: &mut Viewer) {
        match self {
            Action::TogglePlay => viewer.toggle_play(),
            Action::Step(frames) => viewer.step(frames),
            Action::Seek(time) => viewer.seek(time),
            Action::Speed(speed) => viewer.player.speed = speed.clamp(SPEEDS[0], SPEEDS[SPEEDS.len() - 1]),
            Action::NextSpeed(up) => viewer.player.speed = next_speed(viewer.player.speed, up),
            Action::Looping(looping) => viewer.player.looping = looping,
            Action::ToggleLooping => viewer.player.looping = !viewer.player.looping,
            Action::Scrub(true) => viewer.player.begin_scrub(),
            Action::Scrub(false) => viewer.player.end_scrub(),
            Action::ToggleFollow => viewer.toggle_follow_root(),
            Action::ToggleTrail => viewer.trail = !viewer.trail,
            Action::ToggleLayout => {
                viewer.layout = if viewer.layout == Layout::Overlay { Layout::SideBySide } else { Layout::Overlay };
                viewer.reframe();
            }
            Action::Reframe => viewer.reframe(),
        }
    }

    /// The player's keyboard shortcut `key`, if it is one (the shortcuts panel lists them).
    pub fn for_key(key: &str) -> Option<Action> {
        Some(match key {
            " " => Action::TogglePlay,
            "ArrowLeft" => Action::Step(-1),
            "ArrowRight" => Action::Step(1),
            "-" => Action::NextSpeed(false),
            "=" | "+" => Action::NextSpeed(true),
            "l" => Action::ToggleLooping,
            "t" => Action::ToggleFollow,
            "r" => Action::ToggleTrail,
            "f" => Action::Reframe,
            "o" => Action::ToggleLayout,
            _ => return None,
        })
    }
}

/// The player's shortcuts, as the shortcuts panel lists them.
pub const KEYS: [(&str, &str); 10] = [
    ("Space", "play / pause"),
    ("← →", "previous / next frame"),
    ("- +", "slower / faster (0.1× to 4×)"),
    ("l", "loop the whole clip or stop at its end"),
    ("t", "camera follows the root (travelling clips)"),
    ("r", "root trail on the floor"),
    ("o", "overlay / side by side"),
    ("f, double-click", "frame the skeleton"),
    ("scrub bar", "drag to seek: playback pauses and then resumes"),
    ("hover", "a joint's name"),
];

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
    let onmousemove = with(|v, e| {
        let (x, y) = (e.offset_x() as f64, e.offset_y() as f64);
        v.pointer_move(x, y);
        show_joint_name(v, Some((x, y)));
    });
    let onmouseleave = with(|v, _| {
        _ = v.pointer_up();
        show_joint_name(v, None);
    });
    let viewer = app.viewer.clone();
    // A click on a joint of the original adds or removes it as a contact joint; elsewhere on a
    // figure, it picks that track (a variation of the crowd).
    let onmouseup = ctx.link().batch_callback(move |_: MouseEvent| {
        let viewer = viewer.as_ref()?;
        let (x, y) = viewer.borrow_mut().pointer_up()?;
        let viewer = viewer.borrow();
        match viewer.joint_at(x, y) {
            Some(joint) => Some(Msg::ToggleFoot(joint)),
            None => viewer.track_at(x, y).map(Msg::ClickTrack),
        }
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
        <>
        <canvas ref={app.canvas.clone()} id="viewer" role="img"
            aria-label="3D skeleton viewer: drag to orbit, right-drag or shift-drag to pan, wheel to zoom, double-click to frame, click a joint to make it a contact joint or not"
            {onmousedown} {onmousemove} {onmouseup} {onmouseleave} {onwheel} {oncontextmenu} {ondblclick}>
        </canvas>
        // Written by `show_joint_name`, outside yew: hovering never re-renders the page.
        <span class="joint-name" id="joint-name" hidden=true aria-live="polite"></span>
        </>
    }
}

/// Names the joint of the original under the pointer at `at` (CSS pixels on the canvas), beside
/// it; nothing while dragging or off the canvas.
fn show_joint_name(viewer: &Viewer, at: Option<(f64, f64)>) {
    let Some(label) = dom::document().get_element_by_id("joint-name") else { return };
    let hovered = at.filter(|_| !viewer.dragging()).and_then(|(x, y)| Some((x, y, viewer.joint_at(x, y)?)));
    let Some((x, y, joint)) = hovered else {
        _ = label.set_attribute("hidden", "");
        return;
    };
    label.set_text_content(viewer.joint_name(joint));
    _ = label.set_attribute("data-joint", &joint.to_string());
    dom::set_style(&label, "left", &format!("{}px", x + 12.0));
    dom::set_style(&label, "top", &format!("{}px", y + 12.0));
    _ = label.remove_attribute("hidden");
}

pub fn transport(app: &App, ctx: &Context<App>) -> Html {
    let link = ctx.link();
    let (speed, looping, play_time, follow, trail) = match &app.viewer {
        Some(v) => {
            let v = v.borrow();
            (v.player.speed, v.player.looping, v.play_time(), v.follow_root, v.trail)
        }
        None => (1.0, true, 0.0, false, true),
    };
    let layout = app.layout();
    let act = |action: fn() -> Action| link.callback(move |_: MouseEvent| Msg::Player(action()));
    let onscrub =
        link.callback(|e: InputEvent| Msg::Player(Action::Seek(e.target_unchecked_into::<HtmlInputElement>().value_as_number())));
    let onspeed = link.callback(|e: Event| {
        Msg::Player(Action::Speed(e.target_unchecked_into::<web_sys::HtmlSelectElement>().value().parse().unwrap_or(1.0)))
    });
    let onloop = link.callback(|e: Event| Msg::Player(Action::Looping(e.target_unchecked_into::<HtmlInputElement>().checked())));
    // `change` comes when the bar is let go, also where the pointer ends up off it.
    let onscrubstart = link.callback(|_: PointerEvent| Msg::Player(Action::Scrub(true)));
    let onscrubend = link.callback(|_: Event| Msg::Player(Action::Scrub(false)));
    let onscrubup = link.callback(|_: PointerEvent| Msg::Player(Action::Scrub(false)));
    html! {
        <div class="transport">
            // Its label is written by `show_time`, which sees the clip end and pause.
            <button id="play" onclick={act(|| Action::TogglePlay)} title="Play / pause (space)"></button>
            <button onclick={act(|| Action::Step(-1))} title="Previous frame (←)" aria-label="Previous frame">{"◀"}</button>
            <button onclick={act(|| Action::Step(1))} title="Next frame (→)" aria-label="Next frame">{"▶"}</button>
            <div class="scrub-track">
                <input type="range" class="scrub" id="scrub" min="0" max={play_time.to_string()} step="any"
                    aria-label="Time in seconds" oninput={onscrub} onpointerdown={onscrubstart} onpointerup={onscrubup}
                    onchange={onscrubend}/>
                { super::locks::strip(app, play_time) }
            </div>
            <span class="readout" id="readout" aria-live="off"></span>
            <label>{"Speed "}
                <select id="speed" onchange={onspeed} title="Playback speed (- and +)">
                    { for SPEEDS.iter().map(|s| html! { <option value={s.to_string()} selected={*s == speed}>{format!("{s}×")}</option> }) }
                </select>
            </label>
            <label title="Loop the whole clip (l)"><input type="checkbox" id="loop" checked={looping} onchange={onloop}/>{" Loop"}</label>
            <label title="The camera follows the root (t)">
                <input type="checkbox" id="follow" checked={follow} onchange={link.callback(|_: Event| Msg::Player(Action::ToggleFollow))}/>
                {" Follow"}
            </label>
            <label title="The root's path on the floor (r)">
                <input type="checkbox" id="trail" checked={trail} onchange={link.callback(|_: Event| Msg::Player(Action::ToggleTrail))}/>
                {" Trail"}
            </label>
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
        // For tests and tools: the clock as the viewer has it.
        _ = readout.set_attribute("data-frame", &frame.to_string());
        _ = readout.set_attribute("data-time", &player.time.to_string());
        _ = readout.set_attribute("data-playing", &player.playing.to_string());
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
