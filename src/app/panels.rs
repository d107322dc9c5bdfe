//! The side panels: clip summary, resizing and training, the result, and the help texts.
//! yew escapes every string it renders, so file names and messages from files are safe as text.

use super::clip::plural;
use super::length;
use super::{App, Msg, Training, selection, stage};
use motif_motion::contacts;
use motif_motion::length::{Length, MAX_RATIO, MIN_RATIO, Unit, duration};
use motif_protocol::presets;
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

pub fn clip(app: &App, ctx: &Context<App>) -> Html {
    let Some(clip) = &app.clip else { return html! {} };
    let skeleton = &clip.motion.skeleton;
    let names: Vec<&str> = clip.feet.iter().map(|&j| skeleton.joints[j].name.as_str()).collect();
    let legs = contacts::legs_of(skeleton, &clip.feet).len();
    let feet = if names.is_empty() { "none".to_string() } else { format!("{} ({legs} leg{})", names.join(", "), plural(legs)) };
    let chosen = clip.feet != clip.found_feet;
    html! {
        <section id="clip" aria-label="Clip summary" data-frames={clip.motion.frames().to_string()}>
            <h2>{"Clip"}</h2>
            { selection::trimmed_note(app) }
            <dl class="summary">
                { for clip.summary().into_iter().map(|(label, value)| html! { <><dt>{label}</dt><dd>{value}</dd></> }) }
                <dt>{"feet"}</dt><dd id="feet" data-count={clip.feet.len().to_string()}>{feet}</dd>
            </dl>
            <p class="muted">
                { if chosen { "Chosen by hand: the next training stands on these. " } else { "Found from the motion. " } }
                {"Click a joint of the original in the viewer to add or remove a contact joint."}
                if chosen { {" "}<button id="found-feet" onclick={ctx.link().callback(|_| Msg::FoundFeet)}>{"Found ones"}</button> }
            </p>
            if !clip.bvh.warnings.is_empty() {
                <ul class="warnings">
                    { for clip.bvh.warnings.iter().map(|w| html! { <li>{format!("line {}: {}", w.line, w.message)}</li> }) }
                </ul>
            }
        </section>
    }
}

pub fn resize(app: &App, ctx: &Context<App>) -> Html {
    let Some(clip) = &app.clip else { return html! {} };
    let link = ctx.link();
    let (frames, frame_time) = (clip.performance_frames, clip.bvh.frame_time);
    let target = app.target.nearest(frames, frame_time).unwrap_or(0);
    let ratio = target as f64 / frames.max(1) as f64;
    let onunit = link.callback(|e: Event| {
        Msg::Unit(Unit::parse(&e.target_unchecked_into::<web_sys::HtmlSelectElement>().value()).unwrap_or(Unit::Frames))
    });
    // An unfinished number ("1.") reads as NaN and is ignored until it parses.
    let onvalue = link.callback(|e: InputEvent| Msg::Length(e.target_unchecked_into::<HtmlInputElement>().value_as_number()));
    let onslider = {
        let unit = app.target.unit;
        link.callback(move |e: InputEvent| {
            let ratio = e.target_unchecked_into::<HtmlInputElement>().value_as_number();
            let wanted = length::convert(Length { unit: Unit::Ratio, value: ratio }, unit, frames, frame_time);
            Msg::Length(wanted.value)
        })
    };
    let onpreset = link.callback(|e: Event| Msg::Preset(e.target_unchecked_into::<web_sys::HtmlSelectElement>().value()));
    let running = matches!(app.training, Training::Running { .. });
    let unit_option = |label: &'static str, unit: Unit| {
        html! { <option value={unit.name()} selected={app.target.unit == unit}>{label}</option> }
    };
    html! {
        <section id="resize" aria-label="Resize">
            <h2>{"Resize"}</h2>
            <div class="row">
                <label for="length-value">{"Length"}</label>
                <input type="number" id="length-value" min="0" step="any" value={app.target.value.to_string()} oninput={onvalue}/>
                <select id="length-unit" aria-label="Length unit" onchange={onunit}>
                    { unit_option("frames", Unit::Frames) }
                    { unit_option("seconds", Unit::Seconds) }
                    { unit_option("× input", Unit::Ratio) }
                </select>
            </div>
            <div class="row">
                <input type="range" id="length-ratio" aria-label="Length as a ratio of the input" min={MIN_RATIO.to_string()}
                    max={MAX_RATIO.to_string()} step="0.05" value={ratio.to_string()} oninput={onslider}/>
            </div>
            <p class="muted" id="length-result">
                { format!("→ {target} frames, {:.2} s ({ratio:.2}× the input's {:.2} s)", duration(target, frame_time), duration(frames, frame_time)) }
            </p>
            <div class="row">
                <label for="preset">{"Preset"}</label>
                <select id="preset" onchange={onpreset} disabled={running}>
                    { for presets::NAMES.into_iter().map(|preset| html! {
                        <option value={preset} selected={app.preset == preset}>
                            { presets::label(preset) }
                        </option>
                    }) }
                </select>
            </div>
            <p class="muted" id="device">
                { app.device.clone().unwrap_or_else(|| match app.engine.as_ref().is_some_and(|engine| engine.started()) {
                    true => "Starting the engine: looking for WebGPU …".into(),
                    // The page works meanwhile; only training waits for the engine's own wasm.
                    false => "Starting the engine: engine loading …".into(),
                }) }
            </p>
            <div class="row">
                <button class="primary" id="train" onclick={link.callback(|_| Msg::Train)}
                    disabled={running || app.device.is_none()}>{"Train"}</button>
                if running { <button id="cancel" onclick={link.callback(|_| Msg::Cancel)}>{"Cancel"}</button> }
                <label class="muted">{"Load model: "}
                    <input type="file" id="load-model" accept=".motif-model" onchange={link.batch_callback(|e: Event| {
                        let input: HtmlInputElement = e.target_unchecked_into();
                        let file = input.files().and_then(|f| f.get(0));
                        input.set_value("");
                        file.map(Msg::LoadModel)
                    })}/>
                </label>
            </div>
            { training(app) }
        </section>
    }
}

fn training(app: &App) -> Html {
    let plot = html! { <canvas class="plot" ref={app.plot.clone()} aria-label="Loss per level: reconstruction (blue) and critic (orange), log scale"></canvas> };
    match &app.training {
        Training::Idle => html! { <p class="muted" id="train-state" data-state="idle">{"Not trained yet."}</p> },
        Training::Running { status } => {
            let text = match status {
                Some(s) => format!(
                    "level {} of {}, iteration {} / {}{}",
                    (s.level + 1).min(s.levels),
                    s.levels,
                    s.iteration,
                    s.iterations,
                    s.eta_s.map(|eta| format!(", about {} left", minutes_and_seconds(eta))).unwrap_or_default()
                ),
                None => "starting (building the pyramid, compiling GPU kernels) …".into(),
            };
            let fraction = status.as_ref().map(|s| s.fraction).unwrap_or(0.0);
            let retraining = status.as_ref().and_then(|s| s.retraining.as_ref());
            html! {
                <div id="train-state" data-state="running">
                    if let Some(why) = retraining {
                        <p class="warn" id="retraining">{why}</p>
                    }
                    <progress id="progress" max="1" value={fraction.to_string()}></progress>
                    <p id="progress-text">{text}</p>
                    { plot }
                </div>
            }
        }
        Training::Trained { levels, note } => html! {
            <div id="train-state" data-state="trained">
                <p class="ok">{format!("{note}: {levels} levels.")}</p>
                { stale_model(app) }
                { plot }
            </div>
        },
        Training::Failed(error) => {
            html! { <p class="error" id="train-state" data-state="failed" role="alert">{error}</p> }
        }
    }
}

pub fn result(app: &App, ctx: &Context<App>) -> Html {
    let Training::Trained { levels, .. } = &app.training else { return html! {} };
    let link = ctx.link();
    let onseed = link.batch_callback(|e: InputEvent| {
        let seed = e.target_unchecked_into::<HtmlInputElement>().value_as_number();
        (seed.is_finite() && seed >= 0.0).then(|| Msg::Seed(seed as u64))
    });
    let onstructure =
        link.callback(|e: Event| Msg::Structure(e.target_unchecked_into::<HtmlInputElement>().value_as_number() as usize));
    let levels = *levels;
    let onformat = link.batch_callback(|e: Event| {
        motif_export::Format::parse(&e.target_unchecked_into::<web_sys::HtmlSelectElement>().value()).map(Msg::Format)
    });
    let share_disabled = app.share().is_none();
    html! {
        <section id="result-panel" aria-label="Result">
            <h2>{"Result"}</h2>
            <div class="row">
                <button class="primary" id="generate" onclick={link.callback(|_| Msg::Generate)} disabled={app.generating()}
                    title="Generate at the target length (g)">{"Generate"}</button>
                <button id="variation" onclick={link.callback(|_| Msg::NewVariation)} disabled={app.generating()}
                    title="Generate with a new seed (n)">{"New variation"}</button>
                <label for="seed">{"Seed"}</label>
                <input type="number" id="seed" min="0" step="1" value={app.seed.to_string()} oninput={onseed}/>
            </div>
            <div class="row">
                <label for="structure" title="0: free recombination; higher levels keep more of the original's order">{"Structure"}</label>
                <input type="range" id="structure" min="0" max={levels.saturating_sub(1).to_string()} step="1"
                    value={app.structure.to_string()} onchange={onstructure}/>
                <span class="muted">{ structure_text(app.structure) }</span>
            </div>
            { super::locks::control(app, ctx) }
            if let Some(result) = &app.result {
                <p class="muted" id="result-info">
                    { format!("{} frames, {:.2} s, seed {}, made in {:.0} ms.", result.motion.frames(), result.motion.duration(), result.seed, result.millis) }
                </p>
            }
            <div class="row">
                <button id="download" onclick={link.callback(|_| Msg::Download)} disabled={app.result.is_none()}
                    title="Download the result in the format beside (d)">{"Download"}</button>
                <select id="download-format" aria-label="Download format" onchange={onformat}>
                    { for motif_export::Format::ALL.map(|f| html! {
                        <option value={f.name()} selected={f == app.format}>{f.label()}</option>
                    }) }
                </select>
                <button id="save-model" onclick={link.callback(|_| Msg::SaveModel)}>{"Save model"}</button>
                <button id="share" onclick={link.callback(|_| Msg::Share)} disabled={share_disabled}
                    title={if share_disabled { "Share links need the demo or a ?clip= URL, untrimmed: a dropped file stays on this computer" } else { "A link that reproduces this result" }}>
                    {"Share link"}
                </button>
            </div>
            if let Some(url) = &app.share_link {
                <input type="text" id="share-link" readonly={true} value={url.clone()} aria-label="Share link"/>
            }
        </section>
    }
}

/// Says so when the contact joints marked now are not those the model was trained on (or loaded
/// with): its results stand on the old ones until Train runs again.
fn stale_model(app: &App) -> Html {
    let (Some(model), Some(clip)) = (&app.model, &app.clip) else { return html! {} };
    if model.feet == clip.feet {
        return html! {};
    }
    let joints = &clip.motion.skeleton.joints;
    let names: Vec<&str> = model.feet.iter().map(|&j| joints[j].name.as_str()).collect();
    let names = if names.is_empty() { "none".to_string() } else { names.join(", ") };
    html! {
        <p class="warn" id="stale-model" role="status">
            { format!("The model stands on other feet ({names}) than those marked now: Train again to use the marked ones.") }
        </p>
    }
}

fn structure_text(level: usize) -> String {
    if level == 0 { "free: new order of moves".into() } else { format!("keep the original's order above level {level}") }
}

/// Seconds as "12 s" or "3 min 5 s".
fn minutes_and_seconds(seconds: f64) -> String {
    let s = seconds.round() as u64;
    if s < 60 { format!("{s} s") } else { format!("{} min {} s", s / 60, s % 60) }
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
    let app_keys = [
        ("g", "generate"),
        ("n", "new variation"),
        ("d", "download (BVH, glTF or CSV)"),
        ("c", "compare the methods"),
        ("v", "variations: many results at once"),
        ("drag", "orbit"),
        ("right-drag, shift-drag", "pan"),
        ("wheel", "zoom"),
    ];
    let keys = stage::KEYS.iter().chain(&selection::KEYS).chain(&app_keys);
    html! {
        <section id="shortcuts">
            <details>
                <summary>{"Keyboard shortcuts"}</summary>
                <dl class="summary">
                    { for keys.map(|(k, what)| html! { <><dt><kbd>{*k}</kbd></dt><dd>{*what}</dd></> }) }
                </dl>
            </details>
        </section>
    }
}
