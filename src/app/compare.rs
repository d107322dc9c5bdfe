//! The Compare view: every length-changing method on the same clip and length, played side by side
//! in the viewer, with the metric table under them (exportable as CSV).

use super::{App, Msg, dom};
use crate::methods::{self, Method};
use crate::metrics::{self, Metrics};
use crate::motion::Motion;
use yew::prelude::*;

pub struct Row {
    pub label: String,
    pub name: String,
    pub motion: Motion,
    pub metrics: Metrics,
    /// Wall time of the method itself.
    pub millis: f64,
}

pub struct Outcome {
    pub frames: usize,
    pub rows: Vec<Row>,
}

/// Runs every method, yielding to the browser between them so the page repaints its progress.
pub async fn run(original: &Motion, frames: usize, seed: u64) -> Outcome {
    let mut rows = Vec::new();
    for method in Method::ALL {
        dom::yield_now().await;
        let start = dom::now_ms();
        let motion = methods::run(method, original, frames, seed);
        let millis = dom::now_ms() - start;
        rows.push(Row {
            label: method.label().into(),
            name: method.name().into(),
            metrics: metrics::evaluate(original, &motion),
            motion,
            millis,
        });
    }
    Outcome { frames, rows }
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
    let comparing = app.comparing;
    let Some(outcome) = &app.compare else {
        return html! {
            <section id="compare-panel" aria-label="Compare methods">
                <h2>{"Compare methods"}</h2>
                <p class="muted">{"Every method at the target length, side by side, with quality metrics."}</p>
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
                            <th title="wall time of the method">{"ms"}</th>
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
