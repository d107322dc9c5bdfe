//! The pyramid view, for a class: every trained level's length, frame rate and noise amplitude in a
//! table, and its reconstruction and a random sample played side by side in the viewer at that
//! level's own rate (made in the engine worker), with what the structure slider does explained.

use super::viewer::Track;
use super::{App, Msg};
use motif_motion::Motion;
use motif_protocol::Level;
use yew::prelude::*;

pub struct Shown {
    pub frames: usize,
    pub fps: f64,
    pub amplitude: f32,
    pub reconstruction: Motion,
    pub sample: Motion,
}

pub struct Pyramid {
    pub seed: u64,
    /// Coarsest first.
    pub levels: Vec<Shown>,
}

impl Pyramid {
    /// The page's side of `Reply::Levels`: the worker's BVH text back as motions to play.
    pub fn from_reply(seed: u64, levels: Vec<Level>) -> Result<Pyramid, String> {
        let motion = |text: &str, what: &str, level: usize| {
            let parsed =
                motif_protocol::read_bvh(text).map_err(|e| format!("the engine wrote a bad {what} of level {level}: {e}"))?;
            Ok::<_, String>(Motion::from_bvh(&parsed))
        };
        let levels = levels
            .into_iter()
            .enumerate()
            .map(|(k, level)| {
                Ok(Shown {
                    frames: level.frames,
                    fps: level.fps,
                    amplitude: level.amplitude,
                    reconstruction: motion(&level.reconstruction, "reconstruction", k)?,
                    sample: motion(&level.sample, "sample", k)?,
                })
            })
            .collect::<Result<_, String>>()?;
        Ok(Pyramid { seed, levels })
    }

    /// The reconstructions coarsest first, then the samples: after the original they fill the
    /// viewer's two rows as "reconstructions" above and "samples" below.
    pub fn tracks(&self, feet: &[usize]) -> Vec<Track> {
        // Three short lines, to fit a small viewport (the viewer stacks a label's lines).
        let head = |k: usize, level: &Shown| format!("level {k}\n{} f, {:.1} fps", level.frames, level.fps);
        let reconstructions =
            self.levels.iter().enumerate().map(|(k, level)| {
                Track::from_motion(&format!("{}\nreconstruction", head(k, level)), &level.reconstruction, feet)
            });
        let samples = self.levels.iter().enumerate().map(|(k, level)| {
            Track::from_motion(&format!("{}\nsample, seed {}", head(k, level), self.seed), &level.sample, feet)
        });
        reconstructions.chain(samples).collect()
    }
}

pub fn panel(app: &App, ctx: &Context<App>) -> Html {
    if !matches!(app.training, super::Training::Trained { .. }) {
        return html! {};
    }
    let link = ctx.link();
    let building = app.building_pyramid();
    html! {
        <section id="pyramid-panel" aria-label="Pyramid">
            <h2>{"Pyramid"}</h2>
            <p class="muted">{"Each level of the trained model, coarse to fine: its length and frame rate (every level spans \
                the whole clip), the spread of the noise its generator gets, and in the viewer its reconstruction of the \
                clip and a random sample (the Result panel's seed), each played at that level's own rate."}</p>
            <div class="row">
                <button id="pyramid" onclick={link.callback(|_| Msg::Pyramid)} disabled={building}>
                    { if building { "Running the levels …" } else { "Show the pyramid" } }
                </button>
                if app.pyramid.is_some() {
                    <button id="close-pyramid" onclick={link.callback(|_| Msg::ClosePyramid)}>{"Close"}</button>
                }
            </div>
            if let Some(pyramid) = &app.pyramid {
                <div class="table-scroll">
                    <table id="pyramid-table">
                        <thead>
                            <tr>
                                <th>{"level"}</th>
                                <th>{"frames"}</th>
                                <th>{"fps"}</th>
                                <th title="standard deviation of the noise added at this level, in units of the clip's spread">{"noise"}</th>
                            </tr>
                        </thead>
                        <tbody>
                            { for pyramid.levels.iter().enumerate().map(|(k, level)| html! {
                                <tr data-frames={level.frames.to_string()} data-fps={format!("{:.6}", level.fps)}>
                                    <td>{k}</td>
                                    <td>{level.frames}</td>
                                    <td>{format!("{:.1}", level.fps)}</td>
                                    <td>{format!("{:.3}", level.amplitude)}</td>
                                </tr>
                            }) }
                        </tbody>
                    </table>
                </div>
            }
            <p class="muted" id="structure-explained">{"Structure k (the Result panel's slider) generates from level k: \
                the levels below it are not run, the original brought down to level k − 1's length stands in for them. \
                So the order of moves up to that coarseness is the original's, and levels k and up invent only finer \
                detail. At 0 the coarsest level runs from noise, so the moves come in a new order."}</p>
        </section>
    }
}
