//! The messages between the web page and its engine worker: Rust types that serde writes as plain
//! JS objects (serde-wasm-bindgen, `js`) in the app and as JSON in the native tests.
//!
//! Every request carries the protocol version and an id; every reply carries the version and the
//! id of the request it answers, so that the page can drop answers it no longer waits for
//! (`waiting`). Motions cross as BVH text: the worker writes the file the user downloads, so what
//! is shown, downloaded and shared is the same text. Model files cross as bytes (a `Uint8Array`).

#[cfg(target_arch = "wasm32")]
pub mod clock;
#[cfg(target_arch = "wasm32")]
pub mod js;
pub mod presets;
pub mod variations;
pub mod waiting;

use serde::{Deserialize, Serialize};
use std::fmt::Display;

/// Changes whenever a message changes shape (2: the contact joints in `Train` and `Loaded`;
/// 3: `Variations`, and Compare's GAN row generated in the engine from the model; 4: `Crash`;
/// 5: the locks and loop in `Generate`; 6: `Pyramid`; 7: a lock's place in the result and the
/// in-place loop in `Generate`).
pub const VERSION: u32 = 8;

/// A request's number: the page counts up from 1, across engine restarts.
pub type Id = u32;

/// Page → worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ToWorker {
    pub version: u32,
    pub id: Id,
    pub request: Request,
}

/// Worker → page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FromWorker {
    pub version: u32,
    /// The request this answers; none for the worker's own notices (`Ready`, `Crashed`, and
    /// messages it could not read far enough to find an id in).
    pub id: Option<Id>,
    pub reply: Reply,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Request {
    /// Say where training runs (answered by `Device` once the worker has looked for WebGPU).
    Start,
    /// Train on `bvh`; `feet` names its contact joints where the user chose them (none: those
    /// found from the motion). The model file keeps them.
    Train { bvh: String, preset: String, feet: Option<Vec<String>> },
    /// Stop the training `training` early: it answers with the levels trained so far.
    Cancel { training: Id },
    /// Generate from the model that the request `model` (a training or a load) made, keeping
    /// `locks` verbatim; with `looping` the last frame flows into the first.
    Generate {
        model: Id,
        frames: usize,
        #[serde(with = "exact")]
        seed: u64,
        structure: usize,
        locks: Vec<LockRange>,
        looping: Option<Looping>,
    },
    /// A model file, for the clip `bvh`: refused when it was trained on another skeleton.
    LoadModel {
        #[serde(with = "serde_bytes")]
        bytes: Vec<u8>,
        name: String,
        bvh: String,
    },
    /// Every method on `bvh` at `frames`; with `gan`, the GAN's row joins, generated from that
    /// model at the same length and seed.
    Compare {
        bvh: String,
        frames: usize,
        #[serde(with = "exact")]
        seed: u64,
        gan: Option<GanRow>,
    },
    /// `count` results from the model `model`, with the seeds `seed`, `seed + 1`, …, each scored
    /// against the clip `bvh` (answered by `Varied`).
    Variations {
        model: Id,
        bvh: String,
        frames: usize,
        #[serde(with = "exact")]
        seed: u64,
        count: usize,
        structure: usize,
    },
    /// Panic, as a bug would: the browser tests' way to check that the page restarts the worker
    /// with the clip and the model kept. The page itself never sends it.
    Crash,
    /// Every trained level of the model `model`: its reconstruction and a sample with `seed`
    /// (answered by `Levels`).
    Pyramid {
        model: Id,
        #[serde(with = "exact")]
        seed: u64,
    },
}

/// Frames `start..end` of the clip (end exclusive) kept verbatim in a result, starting at its
/// frame `at`, or where none is given at the proportionally matching time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LockRange {
    pub start: usize,
    pub end: usize,
    pub at: Option<usize>,
}

/// How a looping result's root travel repeats: tiled (each repetition starts where the last
/// ended) or in place (the net travel taken out).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Looping {
    Tile,
    InPlace,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Reply {
    /// The worker's handler is in place: what the page posts from now on is read.
    Ready,
    /// Where training runs.
    Device {
        label: String,
    },
    /// The GPU was lost: the training goes on on this device.
    Moved {
        label: String,
    },
    /// Boxed: the most frequent message stays small.
    Progress(Box<Status>),
    /// A training ended, finished or cancelled; the page keeps the model file (to save it, and to
    /// give it back to a restarted worker).
    Trained {
        levels: usize,
        note: String,
        #[serde(with = "serde_bytes")]
        bytes: Vec<u8>,
    },
    /// A model file was loaded; `feet` are the contact joints it was trained with, where they were chosen.
    Loaded {
        levels: usize,
        feet: Option<Vec<String>>,
    },
    Generated {
        bvh: String,
        #[serde(with = "exact")]
        seed: u64,
        structure: usize,
        millis: f64,
    },
    Compared {
        frames: usize,
        rows: Vec<CompareRow>,
    },
    Varied {
        frames: usize,
        structure: usize,
        variations: Vec<Variation>,
    },
    /// The pyramid, coarsest level first.
    Levels {
        #[serde(with = "exact")]
        seed: u64,
        levels: Vec<Level>,
    },
    /// The request could not be done, or read: a sentence for the page.
    Failed {
        message: String,
    },
    /// The worker panicked, or stopped: it cannot go on.
    Crashed {
        message: String,
    },
}

/// Where training stands, for the progress bar and the loss plot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Status {
    pub level: usize,
    pub levels: usize,
    pub iteration: usize,
    pub iterations: usize,
    pub fraction: f64,
    pub eta_s: Option<f64>,
    /// A new loss reading, when this chunk produced one.
    pub loss: Option<Point>,
    /// Why training started over, when the last finished model failed the pace check.
    pub retraining: Option<String>,
    pub done: bool,
}

/// One loss reading during training.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub level: usize,
    pub reconstruction: f32,
    /// The critic's Wasserstein estimate (its loss, sign flipped), which falls as G improves.
    pub critic: f32,
}

/// One method's row of the Compare table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompareRow {
    pub name: String,
    pub label: String,
    pub bvh: String,
    pub millis: f64,
    /// `Metrics::values`: `None` where a clip is too short for a window.
    pub metrics: [Option<f64>; motif_metrics::COLUMN_COUNT],
}

/// The model whose result is Compare's GAN row, and the structure level to generate it at.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GanRow {
    pub model: Id,
    pub structure: usize,
}

/// One result of `Variations`, scored against the clip.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variation {
    pub bvh: String,
    #[serde(with = "exact")]
    pub seed: u64,
    /// Generation time (scoring excluded).
    pub millis: f64,
    /// `Metrics::values`, as in `CompareRow`.
    pub metrics: [Option<f64>; motif_metrics::COLUMN_COUNT],
}

/// One level of `Levels`, as the network outputs it there (no drift control, no foot fix).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Level {
    pub frames: usize,
    pub fps: f64,
    /// The standard deviation of the noise the level's generator gets (normalised units).
    pub amplitude: f32,
    /// BVH text of the level's reconstruction of the clip, at its frame rate.
    pub reconstruction: String,
    /// BVH text of a sample from fresh noise, at its frame rate.
    pub sample: String,
}

impl ToWorker {
    pub fn new(id: Id, request: Request) -> ToWorker {
        ToWorker { version: VERSION, id, request }
    }
}

impl FromWorker {
    pub fn answer(id: Id, reply: Reply) -> FromWorker {
        FromWorker { version: VERSION, id: Some(id), reply }
    }

    pub fn notice(reply: Reply) -> FromWorker {
        FromWorker { version: VERSION, id: None, reply }
    }

    fn failed(id: Option<Id>, message: String) -> FromWorker {
        FromWorker { version: VERSION, id, reply: Reply::Failed { message } }
    }
}

impl Reply {
    /// Whether the request answered is over: progress and a change of device come while it runs.
    pub fn ends_request(&self) -> bool {
        !matches!(self, Reply::Progress(_) | Reply::Moved { .. })
    }
}

/// What every message starts with, read before the rest: a message from another version is
/// refused as such (not as malformed), and a malformed one is answered under its id.
#[derive(Deserialize)]
pub struct Header {
    pub version: u32,
    pub id: Option<Id>,
}

/// Reads a message that `sender` posted: `header` and `body` read it as a [`Header`] and as `T`
/// (with serde-wasm-bindgen, or JSON in tests). A message that cannot be read becomes the failure
/// to pass on, under its id when it has one.
pub fn open<T, E: Display>(
    sender: &str,
    header: Result<Header, E>,
    body: impl FnOnce() -> Result<T, E>,
) -> Result<T, FromWorker> {
    let header =
        header.map_err(|e| FromWorker::failed(None, format!("{sender} posted a message without a version and id ({e})")))?;
    if header.version != VERSION {
        let message = format!(
            "{sender} speaks version {} of the engine protocol, this side version {VERSION}: reload the page",
            header.version
        );
        return Err(FromWorker::failed(header.id, message));
    }
    body().map_err(|e| FromWorker::failed(header.id, format!("{sender} posted a message that cannot be read ({e})")))
}

/// Reads BVH text as it crosses; the error gives the reader's line (and column) and message.
pub fn read_bvh(text: &str) -> Result<motif_bvh::Bvh, String> {
    motif_bvh::read(text).map_err(|error| bvh_error(&error))
}

/// A reader's error as the page shows it: line (and column), then the message.
pub fn bvh_error(error: &motif_bvh::ParseError) -> String {
    let column = error.column.map(|c| format!(", column {c}")).unwrap_or_default();
    format!("line {}{column}: {}", error.line, error.message)
}

/// Seeds cross as decimal text: a JS number holds integers exactly only up to 2^53.
mod exact {
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<S: Serializer>(value: &u64, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(value)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<u64, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(|_| D::Error::custom(format!("seed `{text}` is not a whole number from 0 to 2^64 - 1")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{Value, json};

    /// What the other side reads: the message written and read back as JSON.
    fn cross<T: Serialize + serde::de::DeserializeOwned>(sender: &str, message: &T) -> Result<T, FromWorker> {
        read(sender, serde_json::to_value(message).unwrap())
    }

    fn read<T: serde::de::DeserializeOwned>(sender: &str, value: Value) -> Result<T, FromWorker> {
        open(sender, serde_json::from_value::<Header>(value.clone()), || serde_json::from_value::<T>(value))
    }

    #[test]
    fn seeds_cross_exactly_as_text() {
        for seed in [0, 1, (1 << 53) + 1, u64::MAX] {
            let request =
                ToWorker::new(7, Request::Generate { model: 3, frames: 120, seed, structure: 2, locks: vec![], looping: None });
            let value = serde_json::to_value(&request).unwrap();
            assert_eq!(value["request"]["seed"], json!(seed.to_string()), "a string, never a JS number");
            assert_eq!(cross("the page", &request), Ok(request));
            let reply = FromWorker::answer(7, Reply::Generated { bvh: "HIERARCHY".into(), seed, structure: 2, millis: 1.5 });
            assert_eq!(cross("the engine", &reply), Ok(reply));
        }
        // 2^53 + 1 as a number has already lost its last bit: refused, not rounded.
        let number = json!({ "version": VERSION, "id": 1, "request": { "kind": "generate", "model": 1, "frames": 9,
            "seed": 9007199254740993_u64, "structure": 0, "locks": [], "looping": null } });
        assert!(read::<ToWorker>("the page", number).is_err());
        let negative = json!({ "version": VERSION, "id": 2, "request": { "kind": "compare", "bvh": "", "frames": 9,
            "seed": "-1", "gan": null } });
        let failed = read::<ToWorker>("the page", negative).unwrap_err();
        assert_eq!(failed.id, Some(2));
        assert!(matches!(&failed.reply, Reply::Failed { message } if message.contains("seed `-1`")), "{failed:?}");
    }

    /// A progress report halfway through a level, with a loss reading.
    pub(super) fn progress() -> Reply {
        Reply::Progress(Box::new(Status {
            level: 1,
            levels: 4,
            iteration: 30,
            iterations: 200,
            fraction: 0.3,
            eta_s: None,
            loss: Some(Point { level: 1, reconstruction: 0.25, critic: -1.5 }),
            retraining: None,
            done: false,
        }))
    }

    #[test]
    fn every_message_round_trips() {
        let row = CompareRow {
            name: "gan".into(),
            label: "Pyramid GAN".into(),
            bvh: "HIERARCHY".into(),
            millis: 12.0,
            metrics: [Some(0.5), None, Some(1.0), Some(-0.25), Some(0.5), None, None, Some(-2.0), Some(3.0)],
        };
        let requests = [
            Request::Start,
            Request::Train { bvh: "HIERARCHY".into(), preset: "tiny".into(), feet: None },
            Request::Train { bvh: "HIERARCHY".into(), preset: "tiny".into(), feet: Some(vec!["LPaw".into(), "RPaw".into()]) },
            Request::Cancel { training: 4 },
            Request::Generate {
                model: 3,
                frames: 90,
                seed: 1,
                structure: 0,
                locks: vec![LockRange { start: 0, end: 10, at: None }, LockRange { start: 40, end: 55, at: Some(70) }],
                looping: Some(Looping::InPlace),
            },
            Request::Generate { model: 3, frames: 90, seed: 1, structure: 0, locks: vec![], looping: Some(Looping::Tile) },
            Request::LoadModel { bytes: vec![0, 1, 255], name: "a.motif-model".into(), bvh: "HIERARCHY".into() },
            Request::Compare { bvh: "HIERARCHY".into(), frames: 9, seed: 5, gan: Some(GanRow { model: 2, structure: 1 }) },
            Request::Variations { model: 2, bvh: "HIERARCHY".into(), frames: 9, seed: u64::MAX, count: 9, structure: 0 },
            Request::Compare { bvh: "HIERARCHY".into(), frames: 9, seed: 5, gan: None },
            Request::Crash,
            Request::Pyramid { model: 2, seed: 1 << 60 },
        ];
        for (id, request) in (1..).zip(requests) {
            let message = ToWorker::new(id, request);
            assert_eq!(cross("the page", &message), Ok(message));
        }
        let replies = [
            Reply::Ready,
            Reply::Device { label: "CPU".into() },
            Reply::Moved { label: "CPU".into() },
            progress(),
            Reply::Trained { levels: 3, note: "trained".into(), bytes: vec![7; 5] },
            Reply::Loaded { levels: 3, feet: None },
            Reply::Loaded { levels: 3, feet: Some(vec!["LeftToe".into()]) },
            Reply::Compared { frames: 9, rows: vec![row] },
            Reply::Varied {
                frames: 9,
                structure: 1,
                variations: vec![Variation { bvh: "HIERARCHY".into(), seed: 1 << 60, millis: 2.5, metrics: [Some(0.5); 9] }],
            },
            Reply::Levels {
                seed: 7,
                levels: vec![Level {
                    frames: 12,
                    fps: 7.5,
                    amplitude: 0.1,
                    reconstruction: "HIERARCHY".into(),
                    sample: "HIERARCHY".into(),
                }],
            },
            Reply::Failed { message: "no".into() },
            Reply::Crashed { message: "panicked".into() },
        ];
        for reply in replies {
            let message = FromWorker::answer(3, reply);
            assert_eq!(cross("the engine", &message), Ok(message));
        }
    }

    #[test]
    fn an_unreadable_message_becomes_a_sentence_under_its_id() {
        let unknown = json!({ "version": VERSION, "id": 5, "request": { "kind": "dance" } });
        let failed = read::<ToWorker>("the page", unknown).unwrap_err();
        assert_eq!(failed.id, Some(5));
        let Reply::Failed { message } = &failed.reply else { panic!("{failed:?}") };
        assert!(message.starts_with("the page posted a message that cannot be read (unknown variant `dance`"), "{message}");

        let missing = json!({ "version": VERSION, "id": 6, "request": { "kind": "train", "bvh": "HIERARCHY" } });
        assert!(matches!(read::<ToWorker>("the page", missing), Err(FromWorker { id: Some(6), .. })));

        // No id to answer under: the page shows it as the worker's own notice.
        let failed = read::<ToWorker>("the page", json!("hello")).unwrap_err();
        assert_eq!(failed.id, None);
        assert!(matches!(&failed.reply, Reply::Failed { message } if message.contains("without a version and id")));
    }

    #[test]
    fn another_version_is_refused_as_such() {
        let newer = json!({ "version": VERSION + 1, "id": null, "reply": { "kind": "ready", "extra": [] } });
        let failed = read::<FromWorker>("the engine", newer).unwrap_err();
        let expected = format!(
            "the engine speaks version {} of the engine protocol, this side version {VERSION}: reload the page",
            VERSION + 1
        );
        assert_eq!(failed, FromWorker::failed(None, expected));
    }

    #[test]
    fn only_progress_and_a_change_of_device_leave_a_request_open() {
        assert!(!progress().ends_request());
        assert!(!Reply::Moved { label: "CPU".into() }.ends_request());
        assert!(Reply::Loaded { levels: 1, feet: None }.ends_request());
        assert!(Reply::Failed { message: String::new() }.ends_request());
    }
}
