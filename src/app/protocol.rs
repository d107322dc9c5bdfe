//! Messages between the page and the engine worker, as plain JS objects `{ kind, ... }`.
//!
//! Motions cross as BVH text: the worker writes the file the user downloads, so what is shown,
//! downloaded and shared is the same text.

use super::engine::Status;
use super::plot;
use js_sys::{Array, Object, Reflect, Uint8Array};
use motif_metrics::Metrics;
use wasm_bindgen::JsValue;

/// Page → worker.
pub enum Request {
    Train {
        bvh: String,
        preset: String,
    },
    Cancel,
    Generate {
        frames: usize,
        seed: u64,
        structure: usize,
    },
    SaveModel,
    LoadModel {
        bytes: Vec<u8>,
        name: String,
    },
    /// Every method on `bvh` at `frames`; the GAN's current result (BVH, generation ms) joins.
    Compare {
        bvh: String,
        frames: usize,
        seed: u64,
        gan: Option<(String, f64)>,
    },
}

/// One method's row of the Compare table.
pub struct CompareRow {
    pub name: String,
    pub label: String,
    pub bvh: String,
    pub millis: f64,
    pub metrics: Metrics,
}

/// Worker → page.
pub enum Reply {
    /// Where training runs, said once the worker has looked for WebGPU.
    Device {
        label: String,
    },
    Progress(Status),
    /// A model is ready: trained (fully or not), or loaded.
    Trained {
        levels: usize,
        note: String,
    },
    Generated {
        bvh: String,
        seed: u64,
        structure: usize,
        millis: f64,
    },
    Model {
        bytes: Vec<u8>,
    },
    Compared {
        frames: usize,
        rows: Vec<CompareRow>,
    },
    Failed {
        message: String,
    },
}

struct Writer(Object);

impl Writer {
    fn new(kind: &str) -> Writer {
        let w = Writer(Object::new());
        w.set("kind", kind.into())
    }

    fn set(self, key: &str, value: JsValue) -> Writer {
        let _ = Reflect::set(&self.0, &key.into(), &value);
        self
    }

    fn num(self, key: &str, value: f64) -> Writer {
        self.set(key, value.into())
    }

    fn bytes(self, key: &str, value: &[u8]) -> Writer {
        self.set(key, Uint8Array::from(value).into())
    }

    /// Missing numbers cross as `null`.
    fn numbers(self, key: &str, values: &[Option<f64>]) -> Writer {
        let array: Array = values.iter().map(|v| v.map_or(JsValue::NULL, JsValue::from)).collect();
        self.set(key, array.into())
    }
}

struct Reader(JsValue);

impl Reader {
    fn get(&self, key: &str) -> JsValue {
        Reflect::get(&self.0, &key.into()).unwrap_or(JsValue::UNDEFINED)
    }

    fn str(&self, key: &str) -> String {
        self.get(key).as_string().unwrap_or_default()
    }

    fn num(&self, key: &str) -> f64 {
        self.get(key).as_f64().unwrap_or(f64::NAN)
    }

    fn count(&self, key: &str) -> usize {
        self.num(key).max(0.0) as usize
    }

    fn bytes(&self, key: &str) -> Vec<u8> {
        Uint8Array::new(&self.get(key)).to_vec()
    }

    fn numbers<const N: usize>(&self, key: &str) -> [Option<f64>; N] {
        let array = Array::from(&self.get(key));
        std::array::from_fn(|k| array.get(k as u32).as_f64())
    }

    fn list(&self, key: &str) -> Vec<Reader> {
        Array::from(&self.get(key)).iter().map(Reader).collect()
    }
}

impl Request {
    pub fn to_js(&self) -> JsValue {
        match self {
            Request::Train { bvh, preset } => Writer::new("train").set("bvh", bvh.into()).set("preset", preset.into()),
            Request::Cancel => Writer::new("cancel"),
            Request::Generate { frames, seed, structure } => Writer::new("generate")
                .num("frames", *frames as f64)
                .num("seed", *seed as f64)
                .num("structure", *structure as f64),
            Request::SaveModel => Writer::new("save-model"),
            Request::LoadModel { bytes, name } => Writer::new("load-model").bytes("bytes", bytes).set("name", name.into()),
            Request::Compare { bvh, frames, seed, gan } => {
                let w = Writer::new("compare").set("bvh", bvh.into()).num("frames", *frames as f64).num("seed", *seed as f64);
                match gan {
                    Some((text, millis)) => w.set("gan", text.into()).num("ganMillis", *millis),
                    None => w,
                }
            }
        }
        .0
        .into()
    }

    pub fn from_js(value: JsValue) -> Option<Request> {
        let r = Reader(value);
        Some(match r.str("kind").as_str() {
            "train" => Request::Train { bvh: r.str("bvh"), preset: r.str("preset") },
            "cancel" => Request::Cancel,
            "generate" => {
                Request::Generate { frames: r.count("frames"), seed: r.num("seed") as u64, structure: r.count("structure") }
            }
            "save-model" => Request::SaveModel,
            "load-model" => Request::LoadModel { bytes: r.bytes("bytes"), name: r.str("name") },
            "compare" => Request::Compare {
                bvh: r.str("bvh"),
                frames: r.count("frames"),
                seed: r.num("seed") as u64,
                gan: r.get("gan").as_string().map(|text| (text, r.num("ganMillis"))),
            },
            _ => return None,
        })
    }
}

impl Reply {
    pub fn to_js(&self) -> JsValue {
        match self {
            Reply::Device { label } => Writer::new("device").set("label", label.into()),
            Reply::Progress(s) => {
                let w = Writer::new("progress")
                    .num("level", s.level as f64)
                    .num("levels", s.levels as f64)
                    .num("iteration", s.iteration as f64)
                    .num("iterations", s.iterations as f64)
                    .num("fraction", s.fraction)
                    .num("eta", s.eta_s.unwrap_or(f64::NAN))
                    .set("done", s.done.into());
                match s.loss {
                    Some(p) => w
                        .num("lossLevel", p.level as f64)
                        .num("reconstruction", p.reconstruction as f64)
                        .num("critic", p.critic as f64),
                    None => w,
                }
            }
            Reply::Trained { levels, note } => Writer::new("trained").num("levels", *levels as f64).set("note", note.into()),
            Reply::Generated { bvh, seed, structure, millis } => Writer::new("generated")
                .set("bvh", bvh.into())
                .num("seed", *seed as f64)
                .num("structure", *structure as f64)
                .num("millis", *millis),
            Reply::Model { bytes } => Writer::new("model").bytes("bytes", bytes),
            Reply::Compared { frames, rows } => {
                let list: Array = rows
                    .iter()
                    .map(|row| {
                        Writer::new("row")
                            .set("name", row.name.as_str().into())
                            .set("label", row.label.as_str().into())
                            .set("bvh", row.bvh.as_str().into())
                            .num("millis", row.millis)
                            .numbers("metrics", &row.metrics.values())
                            .0
                    })
                    .collect();
                Writer::new("compared").num("frames", *frames as f64).set("rows", list.into())
            }
            Reply::Failed { message } => Writer::new("failed").set("message", message.into()),
        }
        .0
        .into()
    }

    pub fn from_js(value: JsValue) -> Option<Reply> {
        let r = Reader(value);
        Some(match r.str("kind").as_str() {
            "device" => Reply::Device { label: r.str("label") },
            "progress" => Reply::Progress(Status {
                level: r.count("level"),
                levels: r.count("levels"),
                iteration: r.count("iteration"),
                iterations: r.count("iterations"),
                fraction: r.num("fraction"),
                eta_s: Some(r.num("eta")).filter(|e| e.is_finite()),
                loss: r.get("lossLevel").as_f64().map(|level| plot::Point {
                    level: level as usize,
                    reconstruction: r.num("reconstruction") as f32,
                    critic: r.num("critic") as f32,
                }),
                done: r.get("done").as_bool().unwrap_or(false),
            }),
            "trained" => Reply::Trained { levels: r.count("levels"), note: r.str("note") },
            "generated" => Reply::Generated {
                bvh: r.str("bvh"),
                seed: r.num("seed") as u64,
                structure: r.count("structure"),
                millis: r.num("millis"),
            },
            "model" => Reply::Model { bytes: r.bytes("bytes") },
            "compared" => Reply::Compared {
                frames: r.count("frames"),
                rows: r
                    .list("rows")
                    .into_iter()
                    .map(|row| CompareRow {
                        name: row.str("name"),
                        label: row.str("label"),
                        bvh: row.str("bvh"),
                        millis: row.num("millis"),
                        metrics: Metrics::from_values(row.numbers("metrics")),
                    })
                    .collect(),
            },
            "failed" => Reply::Failed { message: r.str("message") },
            _ => return None,
        })
    }
}
