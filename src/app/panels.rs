//! The side panels: clip summary, resizing and training, the result, and the help texts.
//! yew escapes every string it renders, so file names and messages from files are safe as text.

use super::length::{MAX_RATIO, MIN_RATIO, Target, Unit};
use super::{App, Msg};
use web_sys::HtmlInputElement;
use yew::prelude::*;

pub fn status(app: &App) -> Html {
    html! {
        <>
            if let Some(loading) = &app.loading { <p class="muted" id="loading">{loading}</p> }
            if let Some(error) = &app.error { <p class="error" id="error" role="alert">{error}</p> }
        </>
    }
}

pub fn clip(app: &App) -> Html {
    let Some(clip) = &app.clip else { return html! {} };
    html! {
        <section id="clip" aria-label="Clip summary">
            <h2>{"Clip"}</h2>
            <dl class="summary">
                { for clip.summary().into_iter().map(|(label, value)| html! { <><dt>{label}</dt><dd>{value}</dd></> }) }
            </dl>
            if !clip.bvh.warnings.is_empty() {
                <ul class="warnings">
                    { for clip.bvh.warnings.iter().map(|w| html! { <li>{format!("line {}: {}", w.line, w.message)}</li> }) }
                </ul>
            }
        </section>
    }
}

pub fn length(app: &App, ctx: &Context<App>) -> Html {
    let Some(clip) = &app.clip else { return html! {} };
    let link = ctx.link();
    let (frames, fps) = (clip.bvh.frames(), clip.fps());
    let target = app.target.frames(frames, fps);
    let ratio = target as f64 / frames.max(1) as f64;
    let onunit = link
        .callback(|e: Event| Msg::Unit(Unit::parse(&e.target_unchecked_into::<web_sys::HtmlSelectElement>().value())));
    // An unfinished number ("1.") reads as NaN and is ignored until it parses.
    let onvalue =
        link.callback(|e: InputEvent| Msg::Length(e.target_unchecked_into::<HtmlInputElement>().value_as_number()));
    let onslider = {
        let unit = app.target.unit;
        link.callback(move |e: InputEvent| {
            let ratio = e.target_unchecked_into::<HtmlInputElement>().value_as_number();
            Msg::Length(Target { unit: Unit::Ratio, value: ratio }.convert(unit, frames, fps).value)
        })
    };
    let unit_option = |value: &'static str, label: &'static str, unit: Unit| {
        html! { <option {value} selected={app.target.unit == unit}>{label}</option> }
    };
    html! {
        <section id="length" aria-label="Target length">
            <h2>{"Target length"}</h2>
            <div class="row">
                <label for="length-value">{"Length"}</label>
                <input type="number" id="length-value" min="0" step="any" value={app.target.value.to_string()} oninput={onvalue}/>
                <select id="length-unit" aria-label="Length unit" onchange={onunit}>
                    { unit_option("frames", "frames", Unit::Frames) }
                    { unit_option("seconds", "seconds", Unit::Seconds) }
                    { unit_option("ratio", "× input", Unit::Ratio) }
                </select>
            </div>
            <div class="row">
                <input type="range" id="length-ratio" aria-label="Length as a ratio of the input" min={MIN_RATIO.to_string()}
                    max={MAX_RATIO.to_string()} step="0.05" value={ratio.to_string()} oninput={onslider}/>
            </div>
            <p class="muted" id="length-result">
                { format!("→ {target} frames, {:.2} s ({ratio:.2}× the input's {:.2} s)", target as f64 / fps, clip.duration()) }
            </p>
        </section>
    }
}

pub fn how_it_works() -> Html {
    html! {
        <section id="how">
            <details>
                <summary>{"How it works"}</summary>
                <p>{"Motif learns from this one clip only. It turns each frame into numbers (the rotation of every moving joint, \
                     how far the hips move, which feet touch the ground) and builds a pyramid: the clip slowed down to a few \
                     coarse frames at the bottom, more detail at each level up, the real clip at the top."}</p>
                <p>{"Each level has a small generator and a critic: four 1D convolutions over time, so each output frame \
                     sees 17 frames of its level (a fraction of a second at the top, seconds at the coarse levels). The \
                     critic scores every such window for whether it looks like the original; the generator learns to add \
                     the detail that fools it, on top of the level below. Training goes level by level, coarse to fine."}</p>
                <p>{"To generate, Motif draws random noise at the coarsest level, at the length you asked for, and runs it up the \
                     pyramid. Because every level only ever judged short windows, the result can be any length: the moves are \
                     recombined in a new order at the original speed. The structure slider starts from the original at a \
                     higher level instead, keeping its order and re-inventing only details. Planted feet are then pinned in \
                     place so they do not skate."}</p>
            </details>
        </section>
    }
}

pub fn shortcuts() -> Html {
    let keys = [
        ("Space", "play / pause"),
        ("← →", "previous / next frame"),
        ("o", "overlay / side by side"),
        ("f, double-click", "frame the skeleton"),
        ("c", "compare the methods"),
        ("drag", "orbit"),
        ("right-drag, shift-drag", "pan"),
        ("wheel", "zoom"),
    ];
    html! {
        <section id="shortcuts">
            <details>
                <summary>{"Keyboard shortcuts"}</summary>
                <dl class="summary">
                    { for keys.iter().map(|(k, what)| html! { <><dt><kbd>{*k}</kbd></dt><dd>{*what}</dd></> }) }
                </dl>
            </details>
        </section>
    }
}
