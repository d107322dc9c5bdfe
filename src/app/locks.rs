//! The result panel's Locks control (ranges of the original, in seconds, kept verbatim in every
//! result, optionally placed at a time of the result) and Loop switch (tiled or in place), and the
//! locked ranges drawn on the timeline.

use super::{App, Msg};
use motif_protocol::{LockRange, Looping};
use web_sys::HtmlInputElement;
use yew::prelude::*;

/// A range of the original in seconds, and where in the result it starts (none: at the
/// proportionally matching time), as the CLI's `--lock START:END[@AT]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub start: f64,
    pub end: f64,
    pub at: Option<f64>,
}

/// What the user asked the next results to keep.
#[derive(Default)]
pub struct Locks {
    /// Sorted by start; ranges left where the engine chooses do not overlap (placed ones may: the
    /// engine refuses those that overlap in the result).
    pub ranges: Vec<Range>,
    pub looping: bool,
    /// The loop's root ends where it starts instead of tiling (the CLI's `--in-place`).
    pub in_place: bool,
    /// Why the last range could not be added.
    pub error: Option<String>,
}

pub enum Edit {
    Add(Range),
    /// The clip's first and last [`KEPT_END`] seconds, each at the result's matching end (the
    /// CLI's `--keep-ends`).
    KeepEnds,
    Remove(usize),
    Loop(bool),
    InPlace(bool),
}

/// Seconds "Keep the ends" locks at each end (half of a clip shorter than two, as far as the CLI's
/// `--keep-ends` goes): a move a clip shows only at an end, a final stop or a held closing pose, is
/// one free generation drops.
pub const KEPT_END: f64 = 1.0;

impl Locks {
    /// Applies `edit` for a clip `duration` seconds long (its frames times the frame time: a
    /// range's end is exclusive, so the last frame ends there).
    pub fn edit(&mut self, edit: Edit, duration: f64) {
        self.error = None;
        match edit {
            Edit::Add(range) => self.add(range, duration),
            Edit::KeepEnds => {
                let kept = KEPT_END.min(duration / 2.0);
                self.add(Range { start: 0.0, end: kept, at: None }, duration);
                if self.error.is_none() {
                    self.add(Range { start: duration - kept, end: duration, at: None }, duration);
                }
            }
            Edit::Remove(index) if index < self.ranges.len() => {
                self.ranges.remove(index);
            }
            Edit::Remove(_) => {}
            Edit::Loop(on) => self.looping = on,
            Edit::InPlace(on) => self.in_place = on,
        }
    }

    fn add(&mut self, range: Range, duration: f64) {
        match check(range, duration, &self.ranges) {
            Ok(()) => {
                self.ranges.push(range);
                self.ranges.sort_by(|a, b| a.start.total_cmp(&b.start));
            }
            Err(why) => self.error = Some(why),
        }
    }

    /// The ranges as frames of a clip at `frame_time` (end exclusive), and their places as frames
    /// of the result (which plays at the clip's rate), as the engine takes them.
    pub fn frames(&self, frame_time: f64) -> Vec<LockRange> {
        let frame = |s: f64| (s / frame_time).round() as usize;
        self.ranges.iter().map(|r| LockRange { start: frame(r.start), end: frame(r.end), at: r.at.map(frame) }).collect()
    }

    /// The loop switch as the engine takes it.
    pub fn looping(&self) -> Option<Looping> {
        self.looping.then_some(if self.in_place { Looping::InPlace } else { Looping::Tile })
    }
}

fn check(range: Range, duration: f64, ranges: &[Range]) -> Result<(), String> {
    let Range { start, end, at } = range;
    if !(start.is_finite() && end.is_finite()) {
        return Err("give the lock's start and end in seconds".into());
    }
    if start < 0.0 || end <= start {
        return Err(format!("{start} s to {end} s is not a range: the end must come after the start"));
    }
    if end > duration + 1e-6 {
        return Err(format!("{end} s is past the clip's end ({duration:.2} s)"));
    }
    if at.is_some_and(|at| !(at.is_finite() && at >= 0.0)) {
        return Err("place the lock at a time of the result from 0 s on, or leave \"at\" empty".into());
    }
    // Two ranges the engine places both land at their proportional times: overlapping in the
    // original, they would overlap in the result.
    let clash = ranges.iter().find(|r| at.is_none() && r.at.is_none() && start < r.end && r.start < end);
    match clash {
        Some(r) => Err(format!("{start} s to {end} s overlaps the lock {} s to {} s", r.start, r.end)),
        None => Ok(()),
    }
}

impl Range {
    /// As the list shows it.
    fn describe(&self) -> String {
        let placed = self.at.map_or(String::new(), |at| format!(" at {at:.2} s"));
        format!("{:.2} s – {:.2} s{placed}", self.start, self.end)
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
    let onadd = link.callback(move |_: MouseEvent| {
        // An empty "at" reads as NaN: the engine places the lock.
        let at = Some(value("lock-at")).filter(|at| !at.is_nan());
        Msg::Lock(Edit::Add(Range { start: value("lock-start"), end: value("lock-end"), at }))
    });
    let checked = |e: Event| e.target_unchecked_into::<HtmlInputElement>().checked();
    let onloop = link.callback(move |e: Event| Msg::Lock(Edit::Loop(checked(e))));
    let oninplace = link.callback(move |e: Event| Msg::Lock(Edit::InPlace(checked(e))));
    let selected = selection_seconds(app);
    let locks = &app.locks;
    html! {
        <div id="locks">
            <div class="row">
                <label for="lock-start" title="Ranges of the original kept verbatim in every result">{"Lock"}</label>
                <input type="number" id="lock-start" min="0" step="0.1" placeholder="from s" aria-label="Lock from (seconds)"/>
                <input type="number" id="lock-end" min="0" step="0.1" placeholder="to s" aria-label="Lock to (seconds)"/>
                <input type="number" id="lock-at" min="0" step="0.1" placeholder="at s"
                    title="Where the range starts in the result (empty: at the matching time)"
                    aria-label="Lock at (seconds of the result, optional)"/>
                <button id="add-lock" onclick={onadd}>{"Add lock"}</button>
                <button id="keep-ends" title={format!("Lock the clip's first and last {KEPT_END} s at the result's start and end: a move the clip shows only at an end (a final stop, a closing pose) is one free generation leaves out")}
                    onclick={link.callback(|_| Msg::Lock(Edit::KeepEnds))}>{"Keep the ends"}</button>
                if let Some((start, end)) = selected {
                    <button id="lock-selection" title="Lock the range selected on the timeline"
                        onclick={link.callback(move |_| Msg::Lock(Edit::Add(Range { start, end, at: None })))}>{"Lock selection"}</button>
                }
                <label class="inline" title="The result's last frame flows into its first">
                    <input type="checkbox" id="loop-result" checked={locks.looping} onchange={onloop}/>{" Loop"}
                </label>
                <label class="inline" title="The loop plays on the spot: its root ends where it starts instead of tiling">
                    <input type="checkbox" id="loop-in-place" checked={locks.in_place} disabled={!locks.looping}
                        onchange={oninplace}/>{" in place"}
                </label>
            </div>
            if let Some(error) = &locks.error {
                <p class="error" id="lock-error" role="alert">{error}</p>
            }
            <ul id="lock-list">
                { for locks.ranges.iter().enumerate().map(|(i, range)| html! {
                    <li>
                        { format!("{} ", range.describe()) }
                        <button class="remove-lock" aria-label={format!("Remove the lock {}", range.describe())}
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
            { for app.locks.ranges.iter().map(|r| html! {
                <rect class="lock-mark" x={format!("{:.2}", x(r.start))} y="0" width={format!("{:.2}", x(r.end) - x(r.start))} height="1"/>
            }) }
        </svg>
    }
}
