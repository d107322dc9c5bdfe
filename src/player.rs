//! The player's clock and the timeline selection, free of the DOM so that native tests reach them:
//! playback speed, loop range, scrubbing and frame steps.

/// A frame range of the original clip, `start..end` (never empty): the loop range on the
/// timeline, what "Trim to selection" keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Selection {
    pub start: usize,
    pub end: usize,
}

impl Selection {
    /// The frames from `a` to `b`, both included, in either order, within a clip of `frames`.
    pub fn between(a: usize, b: usize, frames: usize) -> Option<Selection> {
        let last = frames.checked_sub(1)?;
        let (a, b) = (a.min(last), b.min(last));
        Some(Selection { start: a.min(b), end: a.max(b) + 1 })
    }

    pub fn frames(&self) -> usize {
        self.end - self.start
    }

    /// The seconds it plays in: each frame shows for one frame time.
    pub fn seconds(&self, frame_time: f64) -> (f64, f64) {
        (self.start as f64 * frame_time, self.end as f64 * frame_time)
    }

    /// "frames 13–40 (28 frames)", counting from 1 as the readout does.
    pub fn describe(&self) -> String {
        format!("frames {}–{} ({} frames)", self.start + 1, self.end, self.frames())
    }
}

/// The playback speeds offered, slowest first; the shortcuts step through them.
pub const SPEEDS: [f64; 8] = [0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0];

/// The next offered speed above (`up`) or below `speed`, or the end one.
pub fn next_speed(speed: f64, up: bool) -> f64 {
    let next = if up { SPEEDS.iter().find(|&&s| s > speed + 1e-9) } else { SPEEDS.iter().rev().find(|&&s| s < speed - 1e-9) };
    next.copied().unwrap_or(if up { SPEEDS[SPEEDS.len() - 1] } else { SPEEDS[0] })
}

/// The playback clock shared by all tracks.
pub struct Player {
    pub time: f64,
    pub playing: bool,
    pub speed: f64,
    /// Whether the whole clip starts again at its end (a loop range always loops).
    pub looping: bool,
    /// The loop range in seconds, `start..end`: playback stays inside it.
    pub range: Option<(f64, f64)>,
    /// While the scrub bar is held: whether playback resumes when it is let go.
    resume_after_scrub: Option<bool>,
}

impl Default for Player {
    fn default() -> Player {
        Player { time: 0.0, playing: true, speed: 1.0, looping: true, range: None, resume_after_scrub: None }
    }
}

impl Player {
    /// Moves the clock on by `elapsed` wall seconds (times the speed), in a clip that plays for `play_time`.
    pub fn advance(&mut self, elapsed: f64, play_time: f64) {
        if !self.playing || play_time <= 0.0 {
            return;
        }
        self.time += elapsed * self.speed;
        if let Some((start, end)) = self.range.filter(|(start, end)| end > start) {
            if self.time < start || self.time >= end {
                // Just short of `end`, which would show the frame after the range.
                self.time = (start + (self.time - start).rem_euclid(end - start)).min(end - (end - start) * 1e-6);
            }
        } else if self.time >= play_time {
            if self.looping {
                self.time %= play_time;
            } else {
                self.time = play_time;
                self.playing = false;
            }
        }
    }

    /// Play or pause; play at the end of a clip that has stopped starts it again (or the loop range).
    pub fn toggle(&mut self, play_time: f64) {
        if !self.playing && self.time >= play_time - 1e-9 {
            self.time = self.range.map(|(start, _)| start).unwrap_or(0.0);
        }
        self.playing = !self.playing;
    }

    /// The scrub bar is held: playback pauses until it is let go.
    pub fn begin_scrub(&mut self) {
        if self.resume_after_scrub.is_none() {
            self.resume_after_scrub = Some(self.playing);
            self.playing = false;
        }
    }

    /// The scrub bar is let go: playback resumes if it was playing when it was taken.
    pub fn end_scrub(&mut self) {
        if let Some(resume) = self.resume_after_scrub.take() {
            self.playing = resume;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drag_either_way_selects_the_frames_it_covers() {
        assert_eq!(Selection::between(40, 12, 100), Some(Selection { start: 12, end: 41 }));
        assert_eq!(Selection::between(12, 40, 100), Selection::between(40, 12, 100));
        assert_eq!(Selection::between(7, 7, 100).map(|s| s.frames()), Some(1));
        assert_eq!(Selection::between(90, 500, 100), Some(Selection { start: 90, end: 100 }));
        assert_eq!(Selection::between(0, 3, 0), None);
        assert_eq!(Selection { start: 12, end: 40 }.describe(), "frames 13–40 (28 frames)");
    }

    #[test]
    fn speed_scales_the_clock() {
        for speed in [0.1, 1.0, 4.0] {
            let mut player = Player { speed, ..Player::default() };
            player.advance(0.5, 100.0);
            assert!((player.time - 0.5 * speed).abs() < 1e-12, "{speed}: {}", player.time);
        }
    }

    #[test]
    fn the_speed_shortcuts_step_through_the_offered_speeds_and_stop_at_the_ends() {
        assert_eq!(next_speed(1.0, true), 1.5);
        assert_eq!(next_speed(1.0, false), 0.5);
        assert_eq!(next_speed(4.0, true), 4.0);
        assert_eq!(next_speed(0.1, false), 0.1);
        assert_eq!(next_speed(0.3, false), 0.25);
    }

    #[test]
    fn a_loop_range_keeps_the_clock_inside_it() {
        let frame_time = 1.0 / 30.0;
        let selection = Selection { start: 30, end: 45 };
        let (start, end) = selection.seconds(frame_time);
        let mut player = Player { time: 0.2, range: Some((start, end)), ..Player::default() };
        for step in 0..500 {
            player.advance(0.013 * (1 + step % 7) as f64, 30.0);
            let frame = (player.time / frame_time).floor() as usize;
            assert!((selection.start..selection.end).contains(&frame), "step {step}: frame {frame} at {} s", player.time);
        }
        assert!(player.playing);
    }

    #[test]
    fn without_a_range_the_clip_loops_or_stops_at_its_end() {
        let mut player = Player { time: 9.5, ..Player::default() };
        player.advance(1.0, 10.0);
        assert!((player.time - 0.5).abs() < 1e-9 && player.playing);
        let mut player = Player { time: 9.5, looping: false, ..Player::default() };
        player.advance(1.0, 10.0);
        assert_eq!((player.time, player.playing), (10.0, false));
        player.toggle(10.0);
        assert_eq!((player.time, player.playing), (0.0, true));
    }

    #[test]
    fn scrubbing_pauses_and_resumes_only_what_was_playing() {
        let mut player = Player::default();
        player.begin_scrub();
        assert!(!player.playing && player.resume_after_scrub.is_some());
        player.begin_scrub(); // a second press while held changes nothing
        player.end_scrub();
        assert!(player.playing && player.resume_after_scrub.is_none());
        player.playing = false;
        player.begin_scrub();
        player.end_scrub();
        assert!(!player.playing);
        player.end_scrub(); // a release without a press
        assert!(!player.playing);
    }
}
