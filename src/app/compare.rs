//! The Compare view: every length-changing method on the same clip and length, played side by side
//! in the viewer, with the metric table under them (exportable as CSV).

use super::{App, Msg, dom};
use motif_metrics::Metrics;
use motif_motion::Motion;
use motif_protocol::CompareRow;
use yew::prelude::*;

pub struct Row {
    pub label: String,
    pub name: String,
    pub motion: Motion,
    pub metrics: Metrics,
    /// Wall time of the method itself (the GAN's is its generation time, training excluded).
    pub millis: f64,
}

pub struct Outcome {
    pub frames: usize,
    pub rows: Vec<Row>,
}

impl Outcome {
    /// The page's side: the worker's rows back as motions to play.
    pub fn from_rows(frames: usize, rows: Vec<CompareRow>) -> Result<Outcome, String> {
        let rows = rows
            .into_iter()
            .map(|row| {
                let parsed =
                    motif_protocol::read_bvh(&row.bvh).map_err(|e| format!("the engine wrote a bad {} file: {e}", row.name))?;
                Ok(Row {
                    motion: Motion::from_bvh(&parsed),
                    metrics: Metrics::from_values(row.metrics),
                    label: row.label,
                    name: row.name,
                    millis: row.millis,
                })
            })
            .collect::<Result<_, String>>()?;
        Ok(Outcome { frames, rows })
    }
}

fn csv(outcome: &Outcome) -> String {
    let mut text = String::from("method,frames,wall_ms");
    for column in Metrics::COLUMNS {
        text.push(',');
        text.push_str(column.name);
    }
    text.push('\n');
    for row in &outcome.rows {
        text.push_str(&format!("{},{},{:.1}", row.name, outcome.frames, row.millis));
        for value in row.metrics.values() {
            text.push(',');
            if let Some(value) = value {
                text.push_str(&format!("{value:.6}"));
            }
        }
        text.push('\n');
    }
    text
}

pub fn panel(app: &App, ctx: &Context<App>) -> Html {
    let Some(clip) = &app.clip else { return html! {} };
    let link = ctx.link();
    let comparing = app.comparing();
    let Some(outcome) = &app.compare else {
        return html! {
            <section id="compare-panel" aria-label="Compare methods">
                <h2>{"Compare methods"}</h2>
                <p class="muted">{"Every method at the target length, side by side, with quality metrics. \
                    The GAN joins once a model is trained or loaded: \
                    the engine generates its row at the same length, with the seed and structure of the Result panel."}</p>
                <button id="compare" onclick={link.callback(|_| Msg::Compare)} disabled={comparing}>
                    { if comparing { "Running the methods …" } else { "Compare" } }
                </button>
            </section>
        };
    };
    let name = format!("{}-{}f-compare.csv", clip.source.stem(), outcome.frames);
    let text = csv(outcome);
    let export = Callback::from(move |_: MouseEvent| {
        let _ = dom::download(&name, "text/csv", text.as_bytes());
    });
    html! {
        <section id="compare-panel" aria-label="Compare methods">
            <h2>{format!("Compare: {} frames", outcome.frames)}</h2>
            <p class="muted">{"The viewer shows the original and each method in order. Hover a column name for how to read it."}</p>
            <div class="table-scroll">
                <table id="compare-table">
                    <thead>
                        <tr>
                            <th>{"method"}</th>
                            <th title="wall time of the method (the GAN: generation only)">{"ms"}</th>
                            { for Metrics::COLUMNS.iter().map(|c| html! { <th title={c.reading}>{c.label}</th> }) }
                        </tr>
                    </thead>
                    <tbody>
                        { for outcome.rows.iter().map(|row| html! {
                            <tr>
                                <td>{&row.label}</td>
                                <td>{format!("{:.0}", row.millis)}</td>
                                { for row.metrics.formatted().into_iter().map(|v| html! { <td>{v}</td> }) }
                            </tr>
                        }) }
                    </tbody>
                </table>
            </div>
            <div class="row">
                <button id="export-csv" onclick={export}>{"Export CSV"}</button>
                <button id="compare" onclick={link.callback(|_| Msg::Compare)} disabled={comparing}>{"Run again"}</button>
                <button id="close-compare" onclick={link.callback(|_| Msg::CloseCompare)}>{"Close"}</button>
            </div>
        </section>
    }
}
