//! Variations: N results from the trained model with consecutive seeds, played at once in the
//! viewer as a crowd of small synced figures, each labelled with its diversity, foot skate and
//! coverage (scored in the engine worker). A click on a figure, or on its card, makes it the result.

use super::viewer::Track;
use super::{App, Msg, Resized};
use motif_metrics::Metrics;
use motif_motion::Motion;
use motif_protocol::Variation;
use motif_protocol::variations::{self, ms_per_thousand_frames};
use web_sys::HtmlInputElement;
use yew::prelude::*;

pub struct Member {
    pub motion: Motion,
    /// The BVH text the worker wrote: what Download writes once this one is picked.
    pub text: String,
    pub seed: u64,
    pub millis: f64,
    pub metrics: Metrics,
}

pub struct Crowd {
    pub frames: usize,
    pub structure: usize,
    pub members: Vec<Member>,
    /// The member that is the result now.
    pub chosen: Option<usize>,
}

/// The metrics each member is labelled with: `Metrics::COLUMNS` name and short label.
const SHOWN: [(&str, &str); 3] = [("global_diversity", "div"), ("foot_skating", "skate"), ("coverage", "cov")];

impl Crowd {
    /// The page's side of `Reply::Varied`: the worker's BVH text back as motions to play.
    pub fn from_reply(frames: usize, structure: usize, variations: Vec<Variation>) -> Result<Crowd, String> {
        let members = variations
            .into_iter()
            .map(|v| {
                let parsed = motif_protocol::read_bvh(&v.bvh)
                    .map_err(|e| format!("the engine wrote a bad variation (seed {}): {e}", v.seed))?;
                Ok(Member {
                    motion: Motion::from_bvh(&parsed),
                    text: v.bvh,
                    seed: v.seed,
                    millis: v.millis,
                    metrics: Metrics::from_values(v.metrics),
                })
            })
            .collect::<Result<_, String>>()?;
        Ok(Crowd { frames, structure, members, chosen: None })
    }

    /// Mean generation time of one variation, per 1 000 frames of it.
    pub fn ms_per_thousand_frames(&self) -> f64 {
        let total: f64 = self.members.iter().map(|m| ms_per_thousand_frames(m.millis, m.motion.frames())).sum();
        total / self.members.len().max(1) as f64
    }

    /// One track per member, in order, labelled with its seed and scores, two to a line, to fit a
    /// small viewport (the chosen one marked).
    pub fn tracks(&self, feet: &[usize]) -> Vec<Track> {
        let tracks = self.members.iter().enumerate().map(|(k, member)| {
            let mark = if self.chosen == Some(k) { "✓ " } else { "" };
            let scores: Vec<String> = scores(&member.metrics).iter().map(|(label, value)| format!("{label} {value}")).collect();
            let lines: Vec<String> = scores.chunks(2).map(|pair| pair.join(" · ")).collect();
            Track::from_motion(&format!("{mark}seed {}\n{}", member.seed, lines.join("\n")), &member.motion, feet)
        });
        tracks.collect()
    }

    /// Makes member `index` the result.
    pub fn choose(&mut self, index: usize) -> Option<Resized> {
        let member = self.members.get(index)?;
        self.chosen = Some(index);
        Some(Resized {
            motion: member.motion.clone(),
            text: member.text.clone(),
            seed: member.seed,
            structure: self.structure,
            millis: member.millis,
        })
    }
}

/// The shown metrics of `metrics`: short label and formatted value.
fn scores(metrics: &Metrics) -> Vec<(&'static str, String)> {
    let values = metrics.formatted();
    let column = |name| Metrics::COLUMNS.iter().position(|c| c.name == name);
    SHOWN.iter().filter_map(|&(name, short)| column(name).map(|k| (short, values[k].clone()))).collect()
}

pub fn panel(app: &App, ctx: &Context<App>) -> Html {
    if !matches!(app.training, super::Training::Trained { .. }) {
        return html! {};
    }
    let link = ctx.link();
    let varying = app.varying();
    let oncount = link.batch_callback(|e: InputEvent| {
        let count = e.target_unchecked_into::<HtmlInputElement>().value_as_number();
        (count.is_finite() && count >= 1.0).then(|| Msg::VariationCount(count as usize))
    });
    let readings = SHOWN.map(|(name, _)| Metrics::COLUMNS.iter().find(|c| c.name == name).map_or("", |c| c.reading));
    html! {
        <section id="variations-panel" aria-label="Variations">
            <h2>{"Variations"}</h2>
            <p class="muted">{format!(
                "Many results at once from this model, with the seeds {} on, side by side. Click a figure (or its card) \
                 to make it the result: Download and Share link then take that one.",
                app.seed
            )}</p>
            <div class="row">
                <label for="variation-count">{"How many"}</label>
                <input type="number" id="variation-count" min="1" max={variations::MAX_COUNT.to_string()} step="1"
                    value={app.variation_count.to_string()} oninput={oncount}/>
                <button id="variations" onclick={link.callback(|_| Msg::Variations)} disabled={varying}
                    title="Generate many variations at once (v)">
                    { if varying { "Generating …" } else { "Variations" } }
                </button>
                if app.crowd.is_some() {
                    <button id="close-variations" onclick={link.callback(|_| Msg::CloseVariations)}>{"Close"}</button>
                }
            </div>
            if let Some(crowd) = &app.crowd {
                <p class="muted" id="variations-info" data-ms-per-thousand={format!("{:.3}", crowd.ms_per_thousand_frames())}>
                    { format!(
                        "{} variations of {} frames: {:.1} ms per variation per 1 000 frames (generation; scoring excluded).",
                        crowd.members.len(), crowd.frames, crowd.ms_per_thousand_frames()
                    ) }
                </p>
                <ol id="variation-list" class="variations">
                    { for crowd.members.iter().enumerate().map(|(k, member)| html! {
                        <li>
                            <button class="variation" data-seed={member.seed.to_string()} aria-pressed={(crowd.chosen == Some(k)).to_string()}
                                onclick={link.callback(move |_| Msg::PickVariation(k))}>
                                <strong>{format!("seed {}", member.seed)}</strong>
                                { for scores(&member.metrics).into_iter().zip(readings).map(|((label, value), reading)| html! {
                                    <span title={reading}>{format!(" {label} {value}")}</span>
                                }) }
                            </button>
                        </li>
                    }) }
                </ol>
            }
        </section>
    }
}
