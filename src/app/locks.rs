//! The result panel's Locks control (ranges of the original, in seconds, kept verbatim in every
//! result) and Loop switch, and the locked ranges drawn on the timeline.

use super::{App, Msg};
use web_sys::HtmlInputElement;
use yew::prelude::*;

/// What the user asked the next results to keep.
#[derive(Default)]
pub struct Locks {
    /// Seconds of the original, sorted, not overlapping.
    pub ranges: Vec<(f64, f64)>,
    pub looping: bool,
    /// Why the last range could not be added.
    pub error: Option<String>,
}

pub enum Edit {
    Add(f64, f64),
    Remove(usize),
    Loop(bool),
}

impl Locks {
    /// Applies `edit` for a clip `duration` seconds long.
    pub fn edit(&mut self, edit: Edit, duration: f64) {
        self.error = None;
        match edit {
            Edit::Add(start, end) => match check(start, end, duration, &self.ranges) {
                Ok(()) => {
                    self.ranges.push((start, end));
                    self.ranges.sort_by(|a, b| a.0.total_cmp(&b.0));
                }
                Err(why) => self.error = Some(why),
            },
            Edit::Remove(index) if index < self.ranges.len() => {
                self.ranges.remove(index);
            }
            Edit::Remove(_) => {}
            Edit::Loop(on) => self.looping = on,
        }
    }

    /// The ranges as frames of a clip at `frame_time` (end exclusive), as the engine takes them.
    pub fn frames(&self, frame_time: f64) -> Vec<(usize, usize)> {
        let frame = |s: f64| (s / frame_time).round() as usize;
        self.ranges.iter().map(|&(start, end)| (frame(start), frame(end))).collect()
    }
}

fn check(start: f64, end: f64, duration: f64, ranges: &[(f64, f64)]) -> Result<(), String> {
    if !(start.is_finite() && end.is_finite()) {
        return Err("give the lock's start and end in seconds".into());
    }
    if start < 0.0 || end <= start {
        return Err(format!("{start} s to {end} s is not a range: the end must come after the start"));
    }
    if end > duration + 1e-6 {
        return Err(format!("{end} s is past the clip's end ({duration:.2} s)"));
    }
    match ranges.iter().find(|&&(a, b)| start < b && a < end) {
        Some((a, b)) => Err(format!("{start} s to {end} s overlaps the lock {a} s to {b} s")),
        None => Ok(()),
    }
}

/// The Locks control and the Loop checkbox.
pub fn control(app: &App, ctx: &Context<App>) -> Html {
    let link = ctx.link();
    let value = |id: &str| {
        let document = web_sys::window().and_then(|w| w.document());
        let input = document.and_then(|d| d.get_element_by_id(id));
        input.map_or(f64::NAN, |e| wasm_bindgen::JsCast::unchecked_into::<HtmlInputElement>(e).value_as_number())
    };
    let onadd = link.callback(move |_: MouseEvent| Msg::Lock(Edit::Add(value("lock-start"), value("lock-end"))));
    let onloop = link.callback(|e: Event| Msg::Lock(Edit::Loop(e.target_unchecked_into::<HtmlInputElement>().checked())));
    let selected = selection_seconds(app);
    let locks = &app.locks;
    html! {
        <div id="locks">
            <div class="row">
                <label for="lock-start" title="Ranges of the original kept verbatim in every result">{"Lock"}</label>
                <input type="number" id="lock-start" min="0" step="0.1" placeholder="from s" aria-label="Lock from (seconds)"/>
                <input type="number" id="lock-end" min="0" step="0.1" placeholder="to s" aria-label="Lock to (seconds)"/>
                <button id="add-lock" onclick={onadd}>{"Add lock"}</button>
                if let Some((start, end)) = selected {
                    <button id="lock-selection" title="Lock the range selected on the timeline"
                        onclick={link.callback(move |_| Msg::Lock(Edit::Add(start, end)))}>{"Lock selection"}</button>
                }
                <label class="inline" title="The result's last frame flows into its first">
                    <input type="checkbox" id="loop-result" checked={locks.looping} onchange={onloop}/>{" Loop"}
                </label>
            </div>
            if let Some(error) = &locks.error {
                <p class="error" id="lock-error" role="alert">{error}</p>
            }
            <ul id="lock-list">
                { for locks.ranges.iter().enumerate().map(|(i, &(start, end))| html! {
                    <li>
                        { format!("{start:.2} s – {end:.2} s ") }
                        <button class="remove-lock" aria-label={format!("Remove the lock {start:.2} s to {end:.2} s")}
                            onclick={link.callback(move |_| Msg::Lock(Edit::Remove(i)))}>{"×"}</button>
                    </li>
                }) }
            </ul>
        </div>
    }
}

/// The range selected on the timeline in seconds from the first frame the engines train on (a
/// leading T-pose reference frame is not one).
fn selection_seconds(app: &App) -> Option<(f64, f64)> {
    let (selection, clip) = (app.selection?, app.clip.as_ref()?);
    let reference = clip.motion.frames() - clip.performance_frames;
    let second = |frame: usize| frame.saturating_sub(reference) as f64 * clip.bvh.frame_time;
    let (start, end) = (second(selection.start), second(selection.end));
    (end > start).then_some((start, end))
}

/// The locked ranges as marks under the timeline, which spans `play_time` seconds (SVG: the page's
/// content security policy refuses inline styles).
pub fn strip(app: &App, play_time: f64) -> Html {
    if app.locks.ranges.is_empty() || play_time <= 0.0 {
        return html! {};
    }
    let x = |s: f64| 1000.0 * (s / play_time).clamp(0.0, 1.0);
    html! {
        <svg class="lock-strip" id="lock-strip" viewBox="0 0 1000 1" preserveAspectRatio="none" aria-hidden="true">
            { for app.locks.ranges.iter().map(|&(start, end)| html! {
                <rect class="lock-mark" x={format!("{:.2}", x(start))} y="0" width={format!("{:.2}", x(end) - x(start))} height="1"/>
            }) }
        </svg>
    }
}
