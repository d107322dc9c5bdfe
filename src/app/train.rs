//! The training loop, run in the engine worker: one iteration at a time, reporting progress and
//! letting the worker's event loop turn now and then so that Cancel gets through.

use super::compute::Compute;
use super::dom;
use super::engine::{Model, Status, Training};
use crate::motion::Motion;
use std::cell::Cell;

/// How long the loop runs before it lets messages (Cancel) in, in ms. The page is never blocked:
/// this runs off its main thread.
const SLICE_MS: f64 = 50.0;
/// Progress goes to the page at most this often (ms).
const REPORT_MS: f64 = 100.0;

/// Training ended: finished, cancelled, or cut short by the GPU going away.
pub struct Finished {
    pub model: Model,
    pub note: String,
    /// The GPU is gone: generate on the CPU from now on.
    pub gpu_lost: bool,
}

/// Trains `motion` with `preset` on `compute`, calling `report` as it goes.
pub async fn run(
    motion: &Motion,
    preset: &str,
    compute: &Compute,
    cancel: &Cell<bool>,
    report: impl Fn(Status),
) -> Result<Finished, String> {
    let mut training = Training::start(motion, preset, &compute.device)?;
    let mut slice_start = dom::now_ms();
    let mut last_report = f64::MIN;
    let mut note = String::from("trained");
    let mut gpu_lost = false;
    loop {
        if cancel.get() {
            note = "cancelled: the levels trained so far are used".into();
            break;
        }
        if compute.is_lost() {
            note = "the GPU device was lost: generating on the CPU with the levels trained so far".into();
            gpu_lost = true;
            break;
        }
        let status = match training.step().await {
            Ok(status) => status,
            Err(error) if !compute.gpu => return Err(error),
            Err(error) => {
                note = format!("the GPU failed ({error}): generating on the CPU with the levels trained so far");
                gpu_lost = true;
                break;
            }
        };
        let now = dom::now_ms();
        if status.done || status.loss.is_some() || now - last_report >= REPORT_MS {
            last_report = now;
            report(status.clone());
        }
        if status.done {
            break;
        }
        if now - slice_start >= SLICE_MS {
            dom::yield_now().await;
            slice_start = dom::now_ms();
        }
    }
    training.finish().map(|model| Finished { model, note, gpu_lost })
}
