//! The training loop, run in the engine worker: one iteration at a time, reporting progress and
//! letting the worker's event loop turn now and then so that Cancel gets through.

use crate::compute::Compute;
use crate::engine::{TrainedModel, TrainingRun};
use motif_gan::TrainError;
use motif_motion::Motion;
use motif_protocol::Status;
use motif_protocol::clock::{now_ms, yield_now};
use std::cell::Cell;

/// How long the loop runs before it lets messages (Cancel) in, in ms. The page is never blocked:
/// this runs off its main thread.
const SLICE_MS: f64 = 50.0;
/// Progress goes to the page at most this often (ms).
const REPORT_MS: f64 = 100.0;

/// What the loop tells the worker as it goes.
pub enum Event {
    Progress(Status),
    /// The GPU went away and training moved to this device.
    Moved(Compute),
}

/// Training ended: finished or cancelled.
pub struct Finished {
    pub model: TrainedModel,
    pub note: String,
}

/// Trains `motion` with a preset and its contact joints (none: those found) on `compute`, calling
/// `report` as it goes. When the GPU is lost, training goes on on the CPU from the levels trained so far.
pub async fn run(
    motion: &Motion,
    (preset, feet): (&str, Option<Vec<String>>),
    compute: &Compute,
    cancel: &Cell<bool>,
    report: impl Fn(Event),
) -> Result<Finished, String> {
    let mut compute = compute.clone();
    let mut training = TrainingRun::start(motion, preset, feet, &compute)?;
    let mut slice_start = now_ms();
    let mut last_report = f64::MIN;
    let mut moved = None;
    loop {
        if cancel.get() {
            break;
        }
        let step = match compute.is_lost() {
            true => Err(TrainError::Device("the device was lost".into())),
            false => training.step().await,
        };
        let status = match step {
            Ok(status) => status,
            Err(TrainError::Device(error)) if compute.gpu => {
                let level = training.level();
                compute = Compute::cpu("the GPU device was lost");
                training = training.continue_on(&compute).map_err(|e| format!("the GPU was lost, and on the CPU {e}"))?;
                // wgpu's message runs to many lines of causes; the first says what happened.
                let error = error.lines().next().unwrap_or_default().to_string();
                moved = Some(format!("the GPU was lost during level {} ({error}); training went on on the CPU", level + 1));
                report(Event::Moved(compute.clone()));
                continue;
            }
            Err(error) => return Err(error.to_string()),
        };
        let now = now_ms();
        if status.done || status.loss.is_some() || now - last_report >= REPORT_MS {
            last_report = now;
            report(Event::Progress(status.clone()));
        }
        if status.done {
            break;
        }
        if now - slice_start >= SLICE_MS {
            yield_now().await;
            slice_start = now_ms();
        }
    }
    let cancelled = cancel.get().then(|| match training.has_finished_model() {
        true => "cancelled: the calmest finished training is used".to_string(),
        false => "cancelled: the levels trained so far are used".to_string(),
    });
    let notes = moved.into_iter().chain(training.notes()).chain(cancelled);
    let note = notes.collect::<Vec<_>>().join("; ");
    let note = if note.is_empty() { "trained".into() } else { note };
    training.finish().map(|model| Finished { model, note })
}
