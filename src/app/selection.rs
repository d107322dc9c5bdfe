//! The timeline selection (`App::selection`): a frame range of the original, dragged on the strip
//! under the viewer or set from the frame shown. Playback loops inside it, and "Trim to selection"
//! makes it the clip that trains (the whole clip comes back with "Whole clip").

use super::clip::Clip;
use super::{App, Msg};
use crate::player::Selection;
use wasm_bindgen::JsCast;
use web_sys::MouseEvent;
use yew::prelude::*;

pub enum Edit {
    /// The mouse went down on the timeline over this frame of the original…
    From(usize),
    /// …is now over this one…
    To(usize),
    /// …and went up.
    Done,
    /// The selection starts (true) or ends at the frame shown.
    Edge(bool),
    Clear,
    /// The selected frames become the clip…
    Trim,
    /// …and the whole clip comes back.
    Whole,
}

/// The whole clip while a part of it is the one loaded.
pub struct Untrimmed {
    pub clip: Clip,
    /// The frames of `clip` kept.
    pub kept: Selection,
}

impl Edit {
    pub fn for_key(key: &str) -> Option<Edit> {
        Some(match key {
            "[" => Edit::Edge(true),
            "]" => Edit::Edge(false),
            "Escape" => Edit::Clear,
            "x" => Edit::Trim,
            "w" => Edit::Whole,
            _ => return None,
        })
    }
}

/// The selection's shortcuts, as the shortcuts panel lists them.
pub const KEYS: [(&str, &str); 5] = [
    ("drag on the timeline", "select frames of the original: playback loops inside them (a click shows a frame)"),
    ("[ ]", "the selection starts / ends at the frame shown"),
    ("Esc", "clear the selection"),
    ("x", "trim the input to the selection (training uses it)"),
    ("w", "back to the whole clip"),
];

impl App {
    /// Applies `edit`; whether the page changed.
    pub(super) fn edit_selection(&mut self, edit: Edit) -> bool {
        let Some(frames) = self.clip.as_ref().map(|c| c.motion.frames()) else { return false };
        match edit {
            Edit::From(frame) => {
                self.selecting = Some(frame);
                self.select(Selection::between(frame, frame, frames));
            }
            Edit::To(frame) => {
                let Some(anchor) = self.selecting else { return false };
                self.select(Selection::between(anchor, frame, frames));
            }
            Edit::Done => {
                self.selecting = None;
                // A click, not a drag: it shows that frame.
                if let Some(frame) = self.selection.filter(|s| s.frames() == 1).map(|s| s.start) {
                    self.select(None);
                    if let Some(viewer) = &self.viewer {
                        viewer.borrow_mut().show_frame(frame);
                    }
                }
            }
            Edit::Edge(start) => {
                let Some(shown) = self.viewer.as_ref().and_then(|v| v.borrow().current_frame()) else { return false };
                let old = self.selection;
                let selection = if start {
                    Selection { start: shown, end: old.map(|s| s.end).filter(|&end| end > shown).unwrap_or(frames) }
                } else {
                    Selection { start: old.map(|s| s.start).filter(|&start| start <= shown).unwrap_or(0), end: shown + 1 }
                };
                self.select(Some(selection));
            }
            Edit::Clear => self.select(None),
            Edit::Trim => self.trim(),
            Edit::Whole => {
                let Some(untrimmed) = self.untrimmed.take() else { return false };
                self.clip = Some(untrimmed.clip);
                self.clip_replaced();
            }
        }
        true
    }

    /// The selection, also as the viewer's loop range.
    fn select(&mut self, selection: Option<Selection>) {
        self.selection = selection;
        if let Some(viewer) = &self.viewer {
            viewer.borrow_mut().set_loop_range(selection);
        }
    }

    /// A newly loaded clip has no selection, and no whole clip to go back to.
    pub(super) fn forget_selection(&mut self) {
        self.selecting = None;
        self.untrimmed = None;
        self.select(None);
    }

    fn trim(&mut self) {
        let (Some(clip), Some(selection)) = (&self.clip, self.selection) else { return };
        let trimmed = match clip.trimmed(selection) {
            Ok(trimmed) => trimmed,
            Err(error) => {
                self.error = Some(error);
                return;
            }
        };
        let Some(part) = self.clip.replace(trimmed) else { return };
        // Trimming a trimmed clip keeps the whole one to go back to.
        self.untrimmed = Some(match self.untrimmed.take() {
            Some(Untrimmed { clip, kept }) => {
                let kept = Selection { start: kept.start + selection.start, end: kept.start + selection.end };
                Untrimmed { clip, kept }
            }
            None => Untrimmed { clip: part, kept: selection },
        });
        self.clip_replaced();
    }

    /// Trimmed or whole again: what was trained on the clip before no longer applies.
    fn clip_replaced(&mut self) {
        self.selecting = None;
        self.reset_results();
        self.show(true);
        self.select(None);
    }
}

/// The timeline strip (frames of the original) with the selection on it, and its buttons.
pub fn timeline(app: &App, ctx: &Context<App>) -> Html {
    let Some(clip) = &app.clip else { return html! {} };
    let frames = clip.motion.frames().max(1);
    let link = ctx.link();
    let onmousedown = link.callback(move |e: MouseEvent| {
        e.prevent_default();
        Msg::Selection(Edit::From(frame_under(&e, frames)))
    });
    // Moves over the strip only matter while the button is held.
    let selecting = app.selecting.is_some();
    let onmousemove =
        link.batch_callback(move |e: MouseEvent| selecting.then(|| Msg::Selection(Edit::To(frame_under(&e, frames)))));
    let onmouseup = link.batch_callback(move |_: MouseEvent| selecting.then_some(Msg::Selection(Edit::Done)));
    let onmouseleave = onmouseup.clone();
    let edit = |edit: fn() -> Edit| link.callback(move |_: MouseEvent| Msg::Selection(edit()));
    let text = match app.selection {
        Some(s) => s.describe(),
        None => "Drag here to select frames of the original: playback loops inside them".into(),
    };
    let bound = |f: fn(&Selection) -> usize| app.selection.as_ref().map(f).map(|v| v.to_string());
    html! {
        <div class="selection-bar">
            <div class="timeline" id="timeline" data-frames={frames.to_string()} data-start={bound(|s| s.start)}
                data-end={bound(|s| s.end)} title="Drag to select frames of the original ([ and ] at the frame shown)"
                {onmousedown} {onmousemove} {onmouseup} {onmouseleave}>
                // SVG attributes, not inline styles, place it: the page's CSP allows no inline styles.
                <svg class="selected" viewBox={format!("0 0 {frames} 1")} preserveAspectRatio="none" aria-hidden="true">
                    if let Some(s) = app.selection {
                        <rect x={s.start.to_string()} width={s.frames().to_string()} height="1"/>
                    }
                </svg>
                <span class="timeline-label">{text}</span>
            </div>
            <button id="clear-selection" onclick={edit(|| Edit::Clear)} disabled={app.selection.is_none()}
                title="Clear the selection (Esc)">{"Clear"}</button>
            <button id="trim" onclick={edit(|| Edit::Trim)} disabled={app.selection.is_none()}
                title="Train on the selected frames only (x)">{"Trim to selection"}</button>
            if let Some(untrimmed) = &app.untrimmed {
                <button id="untrim" onclick={edit(|| Edit::Whole)} title="Back to the whole clip (w)">
                    { format!("Whole clip ({} frames)", untrimmed.clip.motion.frames()) }
                </button>
            }
        </div>
    }
}

/// What the clip panel says of a trimmed clip.
pub fn trimmed_note(app: &App) -> Html {
    let Some(untrimmed) = &app.untrimmed else { return html! {} };
    html! {
        <p class="warn" id="trimmed">
            { format!("Trimmed to {} of {}: training and the target length use these.", untrimmed.kept.describe(), untrimmed.clip.motion.frames()) }
        </p>
    }
}

/// The frame of a clip of `frames` under the mouse on the timeline. Its children let the mouse
/// through (CSS), so the offset is within the strip.
fn frame_under(e: &MouseEvent, frames: usize) -> usize {
    let width = e.target().and_then(|t| t.dyn_into::<web_sys::Element>().ok()).map(|strip| strip.client_width()).unwrap_or(0);
    let share = (e.offset_x() as f64 / width.max(1) as f64).clamp(0.0, 1.0);
    ((share * frames as f64) as usize).min(frames - 1)
}
