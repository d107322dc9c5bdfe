//! Exports for run.mjs: load a BVH clip, run one method, evaluate the last result; each returns
//! its wall time in milliseconds, measured with the host's `performance.now()`.

use motif_bvh as bvh;
use motif_methods as methods;
use motif_metrics as metrics;
use motif_motion::Motion;
use std::sync::Mutex;

unsafe extern "C" {
    fn now() -> f64;
}

struct State {
    text: Vec<u8>,
    clip: Option<Motion>,
    result: Option<Motion>,
}

static STATE: Mutex<State> = Mutex::new(State { text: Vec::new(), clip: None, result: None });

fn elapsed(work: impl FnOnce()) -> f64 {
    let start = unsafe { now() };
    work();
    unsafe { now() - start }
}

/// A buffer of `len` bytes for the BVH text; the host writes the file there.
#[unsafe(no_mangle)]
pub extern "C" fn text_buffer(len: usize) -> *mut u8 {
    let mut state = STATE.lock().unwrap();
    state.text = vec![0; len];
    state.text.as_mut_ptr()
}

/// Parses the text, keeps `frames` frames after the first `skip`, and relabels the frame rate
/// when `fps` > 0. Returns the number of frames kept, or −1 when the file does not parse.
#[unsafe(no_mangle)]
pub extern "C" fn load(skip: usize, frames: usize, fps: f64) -> i32 {
    let mut state = STATE.lock().unwrap();
    let Ok(bvh) = std::str::from_utf8(&state.text).map_err(|_| ()).and_then(|t| bvh::read(t).map_err(|_| ())) else {
        return -1;
    };
    let mut clip = Motion::from_bvh(&bvh);
    let joints = clip.skeleton.len();
    let end = (skip + frames).min(clip.frames());
    clip.rotations = clip.rotations[skip * joints..end * joints].to_vec();
    clip.translations = clip.translations[skip * joints..end * joints].to_vec();
    if fps > 0.0 {
        clip.frame_time = 1.0 / fps;
    }
    let kept = clip.frames() as i32;
    state.clip = Some(clip);
    kept
}

/// Runs method number `method` (in `Method::ALL` order) to `frames` frames; milliseconds.
#[unsafe(no_mangle)]
pub extern "C" fn run_method(method: usize, frames: usize, seed: u64) -> f64 {
    let mut state = STATE.lock().unwrap();
    let clip = state.clip.take().expect("load first");
    let mut result = None;
    let ms = elapsed(|| result = Some(methods::run(methods::Method::ALL[method], &clip, frames, seed)));
    state.clip = Some(clip);
    state.result = result;
    ms
}

/// Every metric of the last result against the clip; milliseconds.
#[unsafe(no_mangle)]
pub extern "C" fn evaluate_last() -> f64 {
    let state = STATE.lock().unwrap();
    let (clip, result) = (state.clip.as_ref().expect("load first"), state.result.as_ref().expect("run first"));
    elapsed(|| {
        std::hint::black_box(metrics::evaluate(clip, result));
    })
}
