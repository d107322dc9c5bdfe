//! The 3D skeleton viewer: a perspective orbit camera drawn with Canvas 2D, and the player clock.
//!
//! Canvas 2D is plenty for stick figures (a few hundred segments a frame) and needs no shaders.
//! Every track is sampled at the same time in seconds, so clips of different rates stay in sync.

use super::dom;
use crate::player::{Player, Selection};
use crate::view::{self, Camera, View, Viewport};
use glam::Vec3;
use motif_motion::Motion;
use motif_motion::contacts;
use motif_motion::features::FeatureOptions;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;
use web_sys::{HtmlCanvasElement, OffscreenCanvas, OffscreenCanvasRenderingContext2d as Context2d};

/// One clip ready to draw: world positions for every frame, and which feet are planted.
pub struct Track {
    pub label: String,
    pub parents: Vec<Option<usize>>,
    /// Skeleton joints: the points past them are end sites.
    pub joints: usize,
    /// The skeleton joints' names, for the hover label.
    pub names: Vec<String>,
    /// Row-major `frames × joints`.
    pub positions: Vec<Vec3>,
    pub frame_time: f64,
    /// Joint indices of the feet.
    pub feet: Vec<usize>,
    /// Row-major `frames × feet`: whether that foot is planted.
    pub planted: Vec<bool>,
}

impl Track {
    /// The clip as drawn ([`crate::view::figure`]), with `feet` marked where they are planted.
    pub fn from_motion(label: &str, motion: &Motion, feet: &[usize]) -> Track {
        let (parents, points) = view::figure(motion);
        let planted = contacts::contact_labels(motion, feet, FeatureOptions::default().contact_speed);
        let joints = motion.skeleton.len();
        Track {
            label: label.to_string(),
            parents,
            joints,
            names: motion.skeleton.joints.iter().map(|j| j.name.clone()).collect(),
            positions: points,
            frame_time: motion.frame_time,
            feet: feet.to_vec(),
            planted,
        }
    }

    pub fn frames(&self) -> usize {
        if self.parents.is_empty() { 0 } else { self.positions.len() / self.parents.len() }
    }

    /// How long the track plays: each frame shows for one frame time, so this is one frame time
    /// longer than the clip's duration (first frame to last).
    pub fn play_time(&self) -> f64 {
        self.frames() as f64 * self.frame_time
    }

    /// The frame shown at `time` seconds (the last one once the clip has ended).
    pub fn frame_at(&self, time: f64) -> usize {
        let frame = (time / self.frame_time).floor().max(0.0) as usize;
        frame.min(self.frames().saturating_sub(1))
    }

    fn pose(&self, frame: usize) -> &[Vec3] {
        let n = self.parents.len();
        &self.positions[frame * n..(frame + 1) * n]
    }

    /// The whole clip's extent: every frame, every point; or, for a camera that follows the root,
    /// every pose's extent about the root.
    fn bounds(&self, around_root: bool) -> (Vec3, Vec3) {
        if around_root { view::bounds_around_root(&self.positions, self.parents.len()) } else { view::bounds(&self.positions) }
    }

    /// The root's place on the floor at `frame`.
    fn root_on_floor(&self, frame: usize) -> Vec3 {
        let root = self.pose(frame)[0];
        Vec3::new(root.x, 0.0, root.z)
    }
}

/// How tracks share the canvas.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// One viewport per track, in a row (or grid when there are many).
    SideBySide,
    /// Every track in one viewport.
    Overlay,
}

/// Everything a drawn frame depends on besides the tracks (a new set of tracks always redraws).
#[derive(Clone, Copy, PartialEq)]
struct Signature {
    time: f64,
    camera: [f32; 6],
    size: (i32, i32, f64),
    overlay: bool,
    follow_root: bool,
    trail: bool,
    dark: bool,
}

/// A mouse button held on the canvas: where it went down and where it was last.
struct Drag {
    from: (f64, f64),
    at: (f64, f64),
    pan: bool,
}

/// A press released within this many CSS pixels of where it went down is a click, not a drag.
const CLICK_SLOP: f64 = 4.0;
/// A click picks the joint drawn nearest to it within this many CSS pixels.
const PICK_RADIUS: f64 = 12.0;

struct Theme {
    background: &'static str,
    grid: &'static str,
    shadow: &'static str,
    planted: &'static str,
    trail: &'static str,
    tracks: [&'static str; 6],
}

const LIGHT: Theme = Theme {
    background: "#eef0f4",
    grid: "rgba(60,70,90,0.22)",
    shadow: "rgba(0,0,0,0.18)",
    planted: "#e0561b",
    trail: "#c9a227",
    tracks: ["#2f6fde", "#8e3bd1", "#1e8a4c", "#c2410c", "#0e7490", "#a21caf"],
};

const DARK: Theme = Theme {
    background: "#161a21",
    grid: "rgba(190,200,220,0.18)",
    shadow: "rgba(0,0,0,0.45)",
    planted: "#ff9a4d",
    trail: "#d9b84a",
    tracks: ["#6b9cff", "#c084fc", "#5fd38d", "#fb923c", "#38bdf8", "#f472b6"],
};

pub struct Viewer {
    /// The element on the page: its size and its mouse events.
    canvas: HtmlCanvasElement,
    /// What is drawn on. Frames of an offscreen canvas go to the compositor on their own, without
    /// a main-thread commit; such commits wait on a busy GPU process (WebGPU training) for tens of ms.
    surface: OffscreenCanvas,
    context: Context2d,
    tracks: Vec<Track>,
    pub layout: Layout,
    pub player: Player,
    /// While following the root, `camera.target` is relative to the followed root on the floor.
    camera: Camera,
    /// The camera frames the clips again when they or the viewports change, until the user moves it.
    auto_frame: bool,
    /// The camera travels with the root of each viewport's first track (walks leave no frame).
    pub follow_root: bool,
    /// Each track's root path drawn on the floor.
    pub trail: bool,
    /// The viewport aspect the camera was last framed for.
    framed_aspect: f32,
    /// Ground height and grid cell, from the first track.
    ground: f32,
    cell: f32,
    drag: Option<Drag>,
    last_tick: Option<f64>,
    /// Frame index and play state last written to the readout, to touch the DOM only on change.
    shown: Option<(usize, bool)>,
    /// What the last drawn frame depended on: an unchanged scene is not drawn again.
    drawn: Option<Signature>,
    /// Called after every drawn frame, for the transport readout.
    pub on_frame: Option<FrameHook>,
}

/// Called with the player and the first track after each drawn frame.
pub type FrameHook = Box<dyn Fn(&Player, &Track)>;

impl Viewer {
    pub fn new(canvas: HtmlCanvasElement) -> Result<Viewer, String> {
        let surface = canvas.transfer_control_to_offscreen().map_err(|e| dom::js_error(&e))?;
        let context = surface
            .get_context_with_context_options("2d", &dom::software_canvas())
            .map_err(|e| dom::js_error(&e))?
            .ok_or("this browser has no 2D canvas")?
            .unchecked_into::<Context2d>();
        Ok(Viewer {
            canvas,
            surface,
            context,
            tracks: Vec::new(),
            layout: Layout::SideBySide,
            player: Player::default(),
            camera: Camera { target: Vec3::ZERO, yaw: 0.5, pitch: 0.25, distance: 5.0 },
            auto_frame: true,
            follow_root: false,
            trail: true,
            framed_aspect: 0.0,
            ground: 0.0,
            cell: 1.0,
            drag: None,
            last_tick: None,
            shown: None,
            drawn: None,
            on_frame: None,
        })
    }

    /// Replaces what is shown; `reframe` (a new clip, not a new result) rewinds and frames them
    /// even when the user has moved the camera.
    pub fn set_tracks(&mut self, tracks: Vec<Track>, reframe: bool) {
        self.tracks = tracks.into_iter().filter(|t| t.frames() > 0).collect();
        self.shown = None;
        self.drawn = None;
        if let Some(first) = self.tracks.first() {
            let (lo, hi) = first.bounds(false);
            self.ground = lo.y;
            self.cell = nice_cell((hi.y - lo.y).max(1e-3));
            if reframe {
                self.player.time = 0.0;
                self.auto_frame = true;
            }
            if self.auto_frame {
                self.fit();
            }
        }
        self.player.time = self.player.time.min(self.play_time());
    }

    /// Frames every track's whole clip, and follows them again.
    pub fn reframe(&mut self) {
        self.auto_frame = true;
        self.fit();
    }

    /// Camera follow on or off; the camera is framed again for the new way of looking.
    pub fn toggle_follow_root(&mut self) {
        self.follow_root = !self.follow_root;
        self.reframe();
    }

    /// Playback loops inside `selection` (frames of the first track, the original), or the whole clip.
    pub fn set_loop_range(&mut self, selection: Option<Selection>) {
        let frame_time = self.tracks.first().map(|t| t.frame_time);
        self.player.range = selection.zip(frame_time).map(|(s, frame_time)| s.seconds(frame_time));
    }

    /// The name of a skeleton joint of the first track.
    pub fn joint_name(&self, joint: usize) -> Option<&str> {
        self.tracks.first()?.names.get(joint).map(String::as_str)
    }

    fn fit(&mut self) {
        let around_root = self.follow_root;
        let bounds = self.tracks.iter().map(|t| t.bounds(around_root));
        let Some((lo, hi)) = bounds.reduce(|(a, b), (c, d)| (a.min(c), b.max(d))) else {
            return;
        };
        self.framed_aspect = self.viewport_aspect();
        self.camera.frame(lo, hi, self.framed_aspect);
    }

    /// The longest track's play time in seconds.
    pub fn play_time(&self) -> f64 {
        self.tracks.iter().map(Track::play_time).fold(0.0, f64::max)
    }

    pub fn toggle_play(&mut self) {
        let play_time = self.play_time();
        self.player.toggle(play_time);
    }

    /// Moves by whole frames of the first track and pauses.
    pub fn step(&mut self, frames: i64) {
        let Some(first) = self.tracks.first() else { return };
        let current = first.frame_at(self.player.time + 1e-9) as i64;
        let target = (current + frames).clamp(0, first.frames() as i64 - 1);
        self.player.playing = false;
        self.show_frame(target as usize);
    }

    /// Shows `frame` of the first track (mid-frame, so rounding cannot show its neighbour).
    pub fn show_frame(&mut self, frame: usize) {
        if let Some(first) = self.tracks.first() {
            self.player.time = (frame.min(first.frames().saturating_sub(1)) as f64 + 0.5) * first.frame_time;
        }
    }

    pub fn seek(&mut self, time: f64) {
        self.player.time = time.clamp(0.0, self.play_time());
    }

    pub fn pointer_down(&mut self, x: f64, y: f64, pan: bool) {
        self.drag = Some(Drag { from: (x, y), at: (x, y), pan });
    }

    pub fn pointer_move(&mut self, x: f64, y: f64) {
        let Some(drag) = &mut self.drag else { return };
        let (dx, dy) = (x - drag.at.0, y - drag.at.1);
        drag.at = (x, y);
        if dx == 0.0 && dy == 0.0 {
            return;
        }
        self.auto_frame = false;
        let camera = &mut self.camera;
        if drag.pan {
            let forward = (camera.target - camera.eye()).normalize();
            let right = forward.cross(Vec3::Y).normalize_or_zero();
            let up = right.cross(forward);
            let scale = camera.distance * 0.0015;
            camera.target += (-right * dx as f32 + up * dy as f32) * scale;
        } else {
            camera.yaw -= (dx * 0.008) as f32;
            camera.pitch = (camera.pitch + (dy * 0.008) as f32).clamp(-1.45, 1.45);
        }
    }

    /// Whether a mouse button is held on the canvas.
    pub fn dragging(&self) -> bool {
        self.drag.is_some()
    }

    /// The frame of the first track (the original) shown now.
    pub fn current_frame(&self) -> Option<usize> {
        self.tracks.first().map(|t| t.frame_at(self.player.time))
    }

    /// Ends a drag; a left press released where it went down was a click, and gives where it was.
    pub fn pointer_up(&mut self) -> Option<(f64, f64)> {
        let drag = self.drag.take()?;
        let moved = (drag.at.0 - drag.from.0).hypot(drag.at.1 - drag.from.1);
        (moved <= CLICK_SLOP && !drag.pan).then_some(drag.from)
    }

    /// The skeleton joint of the first track (the original) drawn nearest to `(x, y)` in CSS
    /// pixels, when one is within reach of a click; end sites are no joints.
    pub fn joint_at(&self, x: f64, y: f64) -> Option<usize> {
        let track = self.tracks.first()?;
        let ratio = dom::window().device_pixel_ratio();
        let (width, height) = self.canvas_pixels(ratio);
        let (rect, shown) = self.viewports(width, height).into_iter().find(|(_, shown)| shown.contains(&0))?;
        let view = self.view(rect, &self.camera_for(&shown));
        let (x, y) = (x * ratio, y * ratio);
        let pose = &track.pose(track.frame_at(self.player.time))[..track.joints];
        let distance = |p: &Vec3| view.project(*p).map(|(px, py)| (px - x).hypot(py - y)).unwrap_or(f64::MAX);
        let (joint, nearest) = pose.iter().map(distance).enumerate().min_by(|a, b| a.1.total_cmp(&b.1))?;
        (nearest <= PICK_RADIUS * ratio).then_some(joint)
    }

    /// The track drawn alone in the viewport under `(x, y)` in CSS pixels; none where tracks
    /// share one (the overlay).
    pub fn track_at(&self, x: f64, y: f64) -> Option<usize> {
        let ratio = dom::window().device_pixel_ratio();
        let (width, height) = self.canvas_pixels(ratio);
        let (x, y) = (x * ratio, y * ratio);
        let inside = |((x0, y0, w, h), _): &Viewport| (*x0..x0 + w).contains(&x) && (*y0..y0 + h).contains(&y);
        match self.viewports(width, height).into_iter().find(inside)?.1.as_slice() {
            [track] => Some(*track),
            _ => None,
        }
    }

    /// The canvas size in device pixels, at `ratio` device pixels per CSS pixel.
    fn canvas_pixels(&self, ratio: f64) -> (f64, f64) {
        (self.canvas.client_width().max(1) as f64 * ratio, self.canvas.client_height().max(1) as f64 * ratio)
    }

    pub fn zoom(&mut self, delta: f64) {
        self.auto_frame = false;
        self.camera.distance *= (delta * 0.0012).exp() as f32;
    }

    /// Advances the clock by wall time and draws one frame.
    fn tick(&mut self, timestamp: f64) {
        let elapsed = self.last_tick.map(|t| (timestamp - t) / 1000.0).unwrap_or(0.0).min(0.25);
        self.last_tick = Some(timestamp);
        let play_time = self.play_time();
        self.player.advance(elapsed, play_time);
        // A result or a comparison joined, or the page was resized: the viewports changed shape.
        if self.auto_frame && (self.viewport_aspect() - self.framed_aspect).abs() > 1e-3 * self.framed_aspect {
            self.fit();
        }
        let signature = self.signature();
        if self.drawn != Some(signature) {
            self.drawn = Some(signature);
            self.draw();
        }
        if let (Some(first), Some(on_frame)) = (self.tracks.first(), &self.on_frame) {
            let shown = (first.frame_at(self.player.time), self.player.playing);
            if self.shown != Some(shown) {
                self.shown = Some(shown);
                on_frame(&self.player, first);
            }
        }
    }

    fn signature(&self) -> Signature {
        let c = &self.camera;
        Signature {
            time: self.player.time,
            camera: [c.target.x, c.target.y, c.target.z, c.yaw, c.pitch, c.distance],
            size: (self.canvas.client_width(), self.canvas.client_height(), dom::window().device_pixel_ratio()),
            overlay: self.layout == Layout::Overlay,
            follow_root: self.follow_root,
            trail: self.trail,
            dark: dom::prefers_dark(),
        }
    }

    /// Viewport rectangles in canvas pixels, and the tracks each one shows.
    fn viewports(&self, width: f64, height: f64) -> Vec<Viewport> {
        view::viewports(self.tracks.len(), self.layout == Layout::Overlay, width, height)
    }

    /// The camera of a viewport showing `shown`: while following, it stands by the root of the
    /// first of them.
    fn camera_for(&self, shown: &[usize]) -> Camera {
        let mut camera = self.camera;
        if let Some(track) = shown.first().and_then(|&i| self.tracks.get(i)).filter(|_| self.follow_root) {
            camera.target += track.root_on_floor(track.frame_at(self.player.time));
        }
        camera
    }

    fn view(&self, (x0, y0, w, h): (f64, f64, f64, f64), camera: &Camera) -> View {
        View { matrix: camera.matrix((w / h) as f32), x0, y0, w, h }
    }

    fn viewport_aspect(&self) -> f32 {
        let (width, height) = (self.canvas.client_width().max(1) as f64, self.canvas.client_height().max(1) as f64);
        let viewports = self.viewports(width, height);
        viewports.first().map(|((_, _, w, h), _)| (w / h) as f32).unwrap_or(1.0)
    }

    fn draw(&mut self) {
        let ratio = dom::window().device_pixel_ratio();
        let (css_w, css_h) = (self.canvas.client_width().max(1), self.canvas.client_height().max(1));
        let (width, height) = ((css_w as f64 * ratio) as u32, (css_h as f64 * ratio) as u32);
        if self.surface.width() != width || self.surface.height() != height {
            self.surface.set_width(width);
            self.surface.set_height(height);
        }
        let theme = if dom::prefers_dark() { &DARK } else { &LIGHT };
        let c = &self.context;
        c.set_fill_style_str(theme.background);
        c.fill_rect(0.0, 0.0, width as f64, height as f64);
        if self.tracks.is_empty() {
            return;
        }
        let multi = self.tracks.len() > 1;
        for (rect, shown) in self.viewports(width as f64, height as f64) {
            let (x0, y0, w, h) = rect;
            c.save();
            c.begin_path();
            c.rect(x0, y0, w, h);
            c.clip();
            let camera = self.camera_for(&shown);
            let view = self.view(rect, &camera);
            self.draw_grid(&view, camera.target, theme, ratio);
            if self.trail {
                for &index in &shown {
                    self.draw_trail(&self.tracks[index], &view, theme, ratio);
                }
            }
            for &index in &shown {
                self.draw_track(index, &view, theme, ratio);
            }
            if multi {
                c.set_font(&format!("{}px system-ui, sans-serif", (13.0 * ratio).round()));
                let mut y = y0 + 18.0 * ratio;
                for &index in &shown {
                    c.set_fill_style_str(theme.tracks[index % theme.tracks.len()]);
                    // A label's lines (a variation's scores) stack, to fit a small viewport.
                    for line in self.tracks[index].label.lines() {
                        let _ = c.fill_text(line, x0 + 10.0 * ratio, y);
                        y += 16.0 * ratio;
                    }
                }
            }
            c.restore();
            if multi && self.layout == Layout::SideBySide {
                c.set_stroke_style_str(theme.grid);
                c.stroke_rect(x0, y0, w, h);
            }
        }
    }

    /// The floor's grid about `target`.
    fn draw_grid(&self, view: &View, target: Vec3, theme: &Theme, ratio: f64) {
        let c = &self.context;
        let cells = 8;
        let (cx, cz) = ((target.x / self.cell).round(), (target.z / self.cell).round());
        let half = cells as f32 * self.cell;
        c.set_stroke_style_str(theme.grid);
        c.set_line_width(ratio);
        c.begin_path();
        for i in -cells..=cells {
            let offset = i as f32 * self.cell;
            let (x, z) = (cx * self.cell + offset, cz * self.cell + offset);
            segment(view, c, Vec3::new(x, self.ground, cz * self.cell - half), Vec3::new(x, self.ground, cz * self.cell + half));
            segment(view, c, Vec3::new(cx * self.cell - half, self.ground, z), Vec3::new(cx * self.cell + half, self.ground, z));
        }
        c.stroke();
    }

    /// The root's path over the whole clip, on the floor.
    fn draw_trail(&self, track: &Track, view: &View, theme: &Theme, ratio: f64) {
        let c = &self.context;
        c.set_stroke_style_str(theme.trail);
        c.set_line_width(2.0 * ratio);
        c.begin_path();
        let mut drawing = false;
        for p in view::ground_path(&track.positions, track.parents.len()) {
            match view.project(p + Vec3::Y * self.ground) {
                Some((x, y)) if drawing => c.line_to(x, y),
                Some((x, y)) => {
                    c.move_to(x, y);
                    drawing = true;
                }
                None => drawing = false,
            }
        }
        c.stroke();
    }

    fn draw_track(&self, index: usize, view: &View, theme: &Theme, ratio: f64) {
        let track = &self.tracks[index];
        let frame = track.frame_at(self.player.time);
        let pose = track.pose(frame);
        let c = &self.context;

        // The root's shadow: a disc on the ground under it.
        let root = pose[0];
        let radius = self.cell * 0.35;
        c.set_fill_style_str(theme.shadow);
        c.begin_path();
        for k in 0..24 {
            let angle = k as f32 / 24.0 * std::f32::consts::TAU;
            let p = Vec3::new(root.x + radius * angle.cos(), self.ground, root.z + radius * angle.sin());
            if let Some((x, y)) = view.project(p) {
                if k == 0 { c.move_to(x, y) } else { c.line_to(x, y) }
            }
        }
        c.close_path();
        c.fill();

        let color = theme.tracks[index % theme.tracks.len()];
        c.set_stroke_style_str(color);
        c.set_line_width(3.0 * ratio);
        c.set_line_cap("round");
        c.begin_path();
        for (joint, parent) in track.parents.iter().enumerate() {
            if let Some(parent) = parent {
                segment(view, c, pose[*parent], pose[joint]);
            }
        }
        c.stroke();

        c.set_fill_style_str(color);
        c.begin_path();
        for p in pose {
            if let Some((x, y)) = view.project(*p) {
                c.move_to(x + 3.5 * ratio, y);
                let _ = c.arc(x, y, 3.5 * ratio, 0.0, std::f64::consts::TAU);
            }
        }
        c.fill();

        // Planted feet: a larger ring in the contact colour.
        let planted = &track.planted[frame * track.feet.len()..(frame + 1) * track.feet.len()];
        c.set_stroke_style_str(theme.planted);
        c.set_fill_style_str(theme.planted);
        c.set_line_width(2.0 * ratio);
        c.begin_path();
        for (&foot, _) in track.feet.iter().zip(planted).filter(|(_, on)| **on) {
            if let Some((x, y)) = view.project(pose[foot]) {
                c.move_to(x + 7.0 * ratio, y);
                let _ = c.arc(x, y, 7.0 * ratio, 0.0, std::f64::consts::TAU);
            }
        }
        c.stroke();
    }
}

/// The segment from `a` to `b`, where both are in front of the camera.
fn segment(view: &View, c: &Context2d, a: Vec3, b: Vec3) {
    if let (Some(a), Some(b)) = (view.project(a), view.project(b)) {
        c.move_to(a.0, a.1);
        c.line_to(b.0, b.1);
    }
}

/// A round grid cell (1, 2 or 5 × 10^k) of about half the skeleton's height.
fn nice_cell(height: f32) -> f32 {
    let rough = height * 0.5;
    let power = 10f32.powf(rough.log10().floor());
    let mantissa = rough / power;
    power
        * if mantissa < 2.0 {
            1.0
        } else if mantissa < 5.0 {
            2.0
        } else {
            5.0
        }
}

/// Starts the requestAnimationFrame loop that drives `viewer` for the page's lifetime.
pub fn run(viewer: Rc<RefCell<Viewer>>) {
    type Frame = Closure<dyn FnMut(f64)>;
    let slot: Rc<RefCell<Option<Frame>>> = Rc::new(RefCell::new(None));
    let again = slot.clone();
    *slot.borrow_mut() = Some(Closure::new(move |timestamp: f64| {
        viewer.borrow_mut().tick(timestamp);
        if let Some(frame) = again.borrow().as_ref() {
            let _ = dom::window().request_animation_frame(frame.as_ref().unchecked_ref());
        }
    }));
    if let Some(frame) = slot.borrow().as_ref() {
        let _ = dom::window().request_animation_frame(frame.as_ref().unchecked_ref());
    };
}
