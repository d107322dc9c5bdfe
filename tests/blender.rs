//! Blender as the real client: a BVH that Motif writes must import into Blender with the joints
//! where Motif's FK puts them. Runs only when `blender` is on PATH (skipped with a message
//! otherwise); each shared file that is absent is skipped with a message.

use motif_bvh as bvh;
use motif_motion::Motion;
use std::path::PathBuf;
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

/// Writes `motion` with Motif, imports it into Blender and returns the largest distance between
/// Blender's joint positions and Motif's FK, in skeleton heights, with the number compared.
fn blender_error(motion: &Motion) -> (f32, usize) {
    let file: PathBuf = std::env::temp_dir().join(format!("motif-blender-{}.bvh", std::process::id()));
    std::fs::write(&file, bvh::write(&motion.to_bvh())).unwrap();
    let last = motion.frames() - 1;
    let frames = [0, 1, 17.min(last), last / 2, last];
    let list = frames.map(|f| f.to_string()).join(",");
    let output = Command::new("blender")
        .args(["-b", "--factory-startup", "--python-expr", SCRIPT, "--"])
        .arg(&file)
        .arg(&list)
        .output()
        .expect("blender runs");
    std::fs::remove_file(&file).ok();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "blender failed:\n{stdout}\n{}", String::from_utf8_lossy(&output.stderr));

    let range = stdout.lines().find_map(|l| l.strip_prefix("MOTIF frames ")).expect("Blender printed its frame range");
    let range: Vec<usize> = range.split(' ').map(|v| v.parse().unwrap()).collect();
    assert_eq!(range[1] - range[0] + 1, motion.frames(), "Blender's action covers every frame");

    let skeleton = &motion.skeleton;
    let positions = motion.world_positions();
    let mut worst = 0.0f32;
    let mut compared = 0;
    for line in stdout.lines().filter_map(|l| l.strip_prefix("MOTIF ")).filter(|l| !l.starts_with("frames")) {
        let fields: Vec<&str> = line.split(' ').collect();
        let frame: usize = fields[0].parse().unwrap();
        let joint = skeleton.find(fields[1]).unwrap_or_else(|| panic!("Blender bone {} is no joint", fields[1]));
        let [x, y, z] = [2, 3, 4].map(|n| fields[n].parse::<f32>().unwrap());
        // The importer's default axis conversion turns BVH's Y-up into Blender's Z-up: (x, −z, y).
        let blender_in_bvh_axes = glam::Vec3::new(x, z, -y);
        worst = worst.max(blender_in_bvh_axes.distance(positions[frame * skeleton.len() + joint]));
        compared += 1;
    }
    assert_eq!(compared, frames.len() * skeleton.len(), "every joint at every frame compared");
    (worst / skeleton.height(), compared)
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
