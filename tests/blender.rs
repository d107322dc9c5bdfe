//! Blender as the real client: a BVH or .glb that Motif writes must import into Blender with the
//! joints where Motif's FK puts them. Runs only when `blender` is on PATH (skipped with a message
//! otherwise); each shared file that is absent is skipped with a message.

use glam::Vec3;
use motif_bvh as bvh;
use motif_export::{Conversion, glb};
use motif_motion::Motion;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Imports `argv[-2]` with Blender's own BVH importer at its default axis conversion and scale,
/// and prints `MOTIF frame bone x y z` (world head positions) for the frames listed in `argv[-1]`.
/// Debian's Blender 3.4 runs on Python 3.11, which rejects the importer's `open(path, 'rU')`.
const SCRIPT: &str = r#"
import builtins, sys
_open = builtins.open
builtins.open = lambda file, mode='r', *a, **k: _open(file, mode.replace('U', ''), *a, **k)
import bpy
path, frames = sys.argv[-2], [int(f) for f in sys.argv[-1].split(',')]
bpy.ops.import_anim.bvh(filepath=path, update_scene_duration=True)
scene = bpy.context.scene
armature = next(o for o in scene.objects if o.type == 'ARMATURE')
first, last = armature.animation_data.action.frame_range
print('MOTIF frames', int(first), int(last))
for f in frames:
    scene.frame_set(scene.frame_start + f)
    for bone in armature.pose.bones:
        p = armature.matrix_world @ bone.head
        print('MOTIF', f, bone.name, repr(p.x), repr(p.y), repr(p.z))
"#;

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(program).is_file()))
}

/// Imports `argv[-3]` with Blender's glTF importer at its defaults (Y up becomes Z up) after setting
/// the scene's rate to `argv[-1]` fps (the importer turns times into frames at that rate), and
/// prints the armature's world head positions for the frames in `argv[-2]` as `SCRIPT` does.
const GLTF_SCRIPT: &str = r#"
import sys, bpy
path, frames, fps = sys.argv[-3], [int(f) for f in sys.argv[-2].split(',')], int(sys.argv[-1])
scene = bpy.context.scene
scene.render.fps = fps
bpy.ops.import_scene.gltf(filepath=path)
armature = next(o for o in scene.objects if o.type == 'ARMATURE')
first, last = armature.animation_data.action.frame_range
print('MOTIF frames', int(first), int(last))
for f in frames:
    scene.frame_set(int(first) + f)
    for bone in armature.pose.bones:
        p = armature.matrix_world @ bone.head
        print('MOTIF', f, bone.name, repr(p.x), repr(p.y), repr(p.z))
"#;

/// Frames worth looking at: the first two, one past the start, the middle and the last.
fn sample_frames(motion: &Motion) -> [usize; 5] {
    let last = motion.frames() - 1;
    [0, 1.min(last), 17.min(last), last / 2, last]
}

/// Runs `script` in Blender on `file` (removed afterwards) with `args`; returns the frame count of
/// the imported action and every `(frame, bone, position)` it printed, turned back from Blender's
/// Z up to the Y up both importers converted from: (x, y, z) → (x, z, −y).
fn blender(script: &str, file: &Path, args: &[String]) -> (usize, Vec<(usize, String, Vec3)>) {
    let output = Command::new("blender")
        .args(["-b", "--factory-startup", "--python-expr", script, "--"])
        .arg(file)
        .args(args)
        .output()
        .expect("blender runs");
    std::fs::remove_file(file).ok();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "blender failed:\n{stdout}\n{}", String::from_utf8_lossy(&output.stderr));

    let range = stdout.lines().find_map(|l| l.strip_prefix("MOTIF frames ")).expect("Blender printed its frame range");
    let range: Vec<usize> = range.split(' ').map(|v| v.parse().unwrap()).collect();
    let mut points = Vec::new();
    for line in stdout.lines().filter_map(|l| l.strip_prefix("MOTIF ")).filter(|l| !l.starts_with("frames")) {
        let fields: Vec<&str> = line.split(' ').collect();
        let [x, y, z] = [2, 3, 4].map(|n| fields[n].parse::<f32>().unwrap());
        points.push((fields[0].parse().unwrap(), fields[1].to_string(), Vec3::new(x, z, -y)));
    }
    (range[1] - range[0] + 1, points)
}

/// The largest distance between Blender's bones and `expected` (row-major `frames × names`, the
/// points Motif wrote under `names`), in skeleton heights `height`, with the number compared.
fn worst(
    motion: &Motion,
    frames: usize,
    points: &[(usize, String, Vec3)],
    (names, expected): (&[String], &[Vec3]),
    height: f32,
) -> (f32, usize) {
    // Blender gives a one-key action the range of two frames.
    assert_eq!(frames, motion.frames().max(2), "Blender's action covers every frame");
    let mut worst = 0.0f32;
    for (frame, bone, p) in points {
        let point = names.iter().position(|n| n == bone).unwrap_or_else(|| panic!("Blender bone {bone} is no joint"));
        worst = worst.max(p.distance(expected[frame * names.len() + point]));
    }
    assert_eq!(points.len(), sample_frames(motion).len() * names.len(), "every point at every frame compared");
    (worst / height, points.len())
}

/// Writes `motion` with Motif, imports it into Blender and returns the largest distance between
/// Blender's joint positions and Motif's FK, in skeleton heights, with the number compared.
fn blender_error(motion: &Motion) -> (f32, usize) {
    let file: PathBuf = std::env::temp_dir().join(format!("motif-blender-{}.bvh", std::process::id()));
    std::fs::write(&file, bvh::write(&motion.to_bvh())).unwrap();
    let list = sample_frames(motion).map(|f| f.to_string()).join(",");
    let (frames, points) = blender(SCRIPT, &file, &[list]);
    let names: Vec<String> = motion.skeleton.joints.iter().map(|j| j.name.clone()).collect();
    worst(motion, frames, &points, (&names, &motion.world_positions()), motion.skeleton.height())
}

/// The same for the .glb Motif exports, against Motif's FK in glTF's metres and Y up: every joint
/// and every End Site (a bone of its own there, so the last bone of each chain has its length).
fn blender_gltf_error(motion: &Motion) -> (f32, usize, usize) {
    let file: PathBuf = std::env::temp_dir().join(format!("motif-blender-{}.glb", std::process::id()));
    let conversion = Conversion::of(motion);
    let bytes = glb(motion, conversion).unwrap();
    std::fs::write(&file, &bytes).unwrap();
    let list = sample_frames(motion).map(|f| f.to_string()).join(",");
    let (frames, points) = blender(GLTF_SCRIPT, &file, &[list, format!("{}", motion.fps().round())]);
    let height = motion.skeleton.height() * conversion.unit.metres();
    let names: Vec<String> = motif_export::points(&motion.skeleton).iter().map(|p| p.name(&motion.skeleton)).collect();
    let (error, compared) = worst(motion, frames, &points, (&names, &conversion.world_points(motion)), height);
    (error, compared, bytes.len())
}

#[test]
fn blender_imports_what_motif_writes() {
    if !on_path("blender") {
        motif_testdata::absent("blender on PATH (scripts/setup-test.sh installs it)");
        return;
    }
    // A walk resampled to 30 fps, four rotation orders in one file, and a YXZ rig at 100 fps.
    for file in ["cmu_12_01_walk_pybvh.bvh", "pybvh_bvh_example_mixed_orders.bvh", "rokoko_jesse_dance.bvh"] {
        let Some(text) = motif_testdata::text(file) else { continue };
        let source = bvh::read(&text).unwrap();
        let motion = Motion::from_bvh(&source).resample_fps(30.0);
        let (error, compared) = blender_error(&motion);
        println!("{file} at 30 fps: Blender vs Motif FK, {compared} joint positions, max error {error:.2e} × height");
        assert!(error <= 1e-3, "{file}: Blender's joints are {error} heights off");
    }
}

#[test]
fn blender_imports_the_gltf_motif_exports() {
    if !on_path("blender") {
        motif_testdata::absent("blender on PATH (scripts/setup-test.sh installs it)");
        return;
    }
    // Every shared clip at 30 fps (Blender's rate is a whole number of frames per second).
    for (name, text) in motif_testdata::all() {
        let motion = Motion::from_bvh(&bvh::read(&text).unwrap()).resample_fps(30.0);
        let (error, compared, size) = blender_gltf_error(&motion);
        println!(
            "{name} at 30 fps: .glb {size} bytes; Blender vs Motif FK, {compared} joint and End Site positions, max error {error:.2e} × height"
        );
        assert!(error <= 1e-3, "{name}: Blender's joints are {error} heights off");
    }
}
