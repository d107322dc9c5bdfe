//! Time resampling: the whole clip stretched or squeezed to the new length and played at the
//! original frame rate. Every move is kept, in order; only the speed changes.

use motif_motion::Motion;

pub fn resample(motion: &Motion, frames: usize) -> Motion {
    Motion { frame_time: motion.frame_time, ..motion.resample_frames(frames) }
}
