//! Runs training in bounded chunks, yielding to the browser between them so the page never
//! freezes, and reports progress to the app. Cancel and device loss are checked between chunks.

use super::compute::Compute;
use super::dom;
use super::engine::{Model, Status, Training};
use crate::motion::Motion;
use std::cell::Cell;
use std::rc::Rc;

/// How long one uninterrupted run of chunks may take before the browser gets a turn (ms); a
/// chunk is a single iteration, so a task stays well under the 50 ms "long task" mark.
const SLICE_MS: f64 = 12.0;
/// Progress is sent at most this often (ms): redrawing the panel costs main-thread time too.
const REPORT_MS: f64 = 100.0;

pub enum Update {
    Progress(Status),
    Done(Result<Finished, String>),
}

/// Training ended: finished, cancelled, or cut short by the GPU going away.
pub struct Finished {
    pub model: Model,
    pub note: String,
    /// The GPU is gone: generate on the CPU from now on.
    pub gpu_lost: bool,
}

/// Trains `motion` with `preset` on `compute`, calling `report` as it goes.
pub async fn run(
    motion: Rc<Motion>,
    preset: String,
    compute: Compute,
    cancel: Rc<Cell<bool>>,
    report: impl Fn(Update),
) {
    let mut training = match Training::start(&motion, &preset, &compute.device) {
        Ok(training) => training,
        Err(error) => return report(Update::Done(Err(error))),
    };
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
            Err(error) if !compute.gpu => return report(Update::Done(Err(error))),
            Err(error) => {
                note = format!("the GPU failed ({error}): generating on the CPU with the levels trained so far");
                gpu_lost = true;
                break;
            }
        };
        let now = dom::now_ms();
        if status.done || now - last_report >= REPORT_MS {
            last_report = now;
            report(Update::Progress(status.clone()));
        }
        if status.done {
            break;
        }
        if now - slice_start >= SLICE_MS {
            dom::yield_now().await;
            slice_start = dom::now_ms();
        }
    }
    report(Update::Done(training.finish().map(|model| Finished { model, note, gpu_lost })));
}
