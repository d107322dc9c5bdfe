//! The `motif` binary as a user runs it: exit codes and one-line `FILE:LINE: message` errors.

use std::path::PathBuf;
use std::process::{Command, Output};

fn motif(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_motif")).args(args).output().expect("the motif binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("motif-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const TINY: &str = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n  JOINT LeftFoot\n  {\n    OFFSET 1 -5 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n    End Site\n    {\n      OFFSET 0 -1 1\n    }\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n0 5 0 0 0 0 0 0 0\n1 5 0 0 10 0 0 0 5\n";

#[test]
fn malformed_file_fails_with_one_line_naming_file_and_line() {
    let path = scratch("bad.bvh");
    // A short line in the middle is an error (only a short last line reads as a truncated file).
    std::fs::write(&path, TINY.replace("1 5 0 0 10 0 0 0 5\n", "1 5 0 0 10 0 0 0\n2 5 0 0 20 0 0 0 9\n")).unwrap();
    let out = motif(&["inspect", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    let line = stderr.trim_end();
    assert_eq!(line.lines().count(), 1, "one line: {line:?}");
    assert!(line.starts_with(&format!("{}:20: ", path.display())), "{line}");
    assert!(line.contains("expected 9 values, found 8"), "{line}");
}

#[test]
fn missing_file_fails_cleanly() {
    let out = motif(&["inspect", "/nonexistent/clip.bvh"]);
    assert!(!out.status.success());
    assert!(String::from_utf8(out.stderr).unwrap().starts_with("/nonexistent/clip.bvh: "));
}

#[test]
fn inspect_prints_summary_and_convert_changes_rate() {
    let input = scratch("tiny.bvh");
    std::fs::write(&input, TINY).unwrap();
    let out = motif(&["inspect", input.to_str().unwrap()]);
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("joints:     2"), "{stdout}");
    assert!(stdout.contains("frames:     2"), "{stdout}");
    assert!(stdout.contains("feet:       LeftFoot"), "{stdout}");

    let output = scratch("tiny60.bvh");
    let out = motif(&["convert", input.to_str().unwrap(), "-o", output.to_str().unwrap(), "--fps", "60"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let converted = motif_bvh::read(&std::fs::read_to_string(&output).unwrap()).unwrap();
    assert_eq!(converted.frames(), 3);
    assert!((converted.frame_time - 1.0 / 60.0).abs() < 1e-6);
}

#[test]
fn inspect_reads_every_shared_file() {
    for path in motif_testdata::paths() {
        let out = motif(&["inspect", path.to_str().unwrap()]);
        assert!(out.status.success(), "{}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn demo_writes_a_clip_and_rejects_bad_lengths() {
    let output = scratch("demo.bvh");
    let out = motif(&["demo", "-o", output.to_str().unwrap(), "--seconds", "6", "--seed", "5"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let clip = motif_bvh::read(&std::fs::read_to_string(&output).unwrap()).unwrap();
    assert_eq!((clip.joints.len(), clip.frames()), (31, 180));

    let out = motif(&["demo", "-o", output.to_str().unwrap(), "--seconds", "1"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("seconds"), "{stderr}");
}

/// TINY's skeleton with `frames` frames of a swinging foot.
fn swinging(frames: usize) -> String {
    swinging_at(frames, 1.0)
}

/// [`swinging`] with every length times `scale`.
fn swinging_at(frames: usize, scale: f32) -> String {
    let header = TINY
        .split("Frames:")
        .next()
        .unwrap()
        .replace("OFFSET 1 -5 0", &format!("OFFSET {scale} {} 0", -5.0 * scale))
        .replace("OFFSET 0 -1 1", &format!("OFFSET 0 {} {scale}", -scale));
    let rows: String = (0..frames)
        .map(|f| {
            let (x, y) = (f as f32 * 0.1 * scale, 5.0 * scale);
            format!("{x} {y} 0 {} 0 0 {} 0 0\n", (f as f32 * 0.3).sin() * 20.0, (f as f32 * 0.2).cos() * 30.0)
        })
        .collect();
    format!("{header}Frames: {frames}\nFrame Time: 0.0333333\n{rows}")
}

fn swinging_file(name: &str, frames: usize) -> String {
    let path = scratch(name);
    std::fs::write(&path, swinging(frames)).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn eval_prints_every_metric() {
    let file = swinging_file("swing-eval.bvh", 90);
    let out = motif(&["eval", &file, &file]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].contains("100.0%"), "a clip covers itself: {text}");
    assert_eq!(lines.len(), motif_metrics::Metrics::COLUMNS.len() + 2, "{text}");
    assert_eq!(lines.last(), Some(&"every stretch of the original shows up in a result"), "{text}");
}

#[test]
fn eval_of_several_results_prints_a_table_and_inter_sample_diversity() {
    let file = swinging_file("swing-many.bvh", 90);
    let out = motif(&["eval", &file, &file, &file]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with(&format!("| {file} |"))).count(), 2, "{text}");
    assert!(text.contains("inter-sample diversity 0.000"), "two copies: {text}");
}

#[test]
fn eval_per_joint_finds_the_joint_that_jumps() {
    let file = swinging_file("swing-joints.bvh", 90);
    let text = std::fs::read_to_string(&file).unwrap();
    // One frame of the hips turned 15° further: the foot below jumps there and back.
    let rows: Vec<&str> = text.lines().collect();
    let at = rows.len() - 90 + 45;
    let jumped: Vec<String> = rows[at].split(' ').map(String::from).collect();
    let turned = format!(
        "{} {} {} {} {}",
        jumped[0],
        jumped[1],
        jumped[2],
        jumped[3].parse::<f32>().unwrap() + 15.0,
        jumped[4..].join(" ")
    );
    let spiked = scratch("swing-joints-spiked.bvh");
    std::fs::write(&spiked, text.replace(rows[at], &turned)).unwrap();
    let out = motif(&["eval", &file, spiked.to_str().unwrap(), "--joints"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8(out.stdout).unwrap();
    let first = table.lines().find(|l| l.starts_with("| ") && !l.starts_with("| joint")).unwrap();
    let cells: Vec<&str> = first.split('|').map(str::trim).collect();
    assert_eq!(cells[1], "LeftFoot", "the jerkiest joint first: {table}");
    assert!(cells[3].parse::<f64>().unwrap() > 2.0, "its jitter over the original's: {table}");
    let frame: usize = cells[5].parse().unwrap();
    assert!((45..=48).contains(&frame), "the jerk peaks at the turned frame: {table}");
}

#[test]
fn eval_refuses_a_result_on_an_unrelated_skeleton() {
    let file = swinging_file("swing-unrelated.bvh", 90);
    let other = scratch("other.bvh");
    std::fs::write(&other, swinging(40).replace("LeftFoot", "RightFoot")).unwrap();
    let out = motif(&["eval", &file, other.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.contains("share 1 joint name(s); at least 2 are needed"), "{stderr}");
}

#[test]
fn compare_prints_every_method() {
    let file = swinging_file("swing-compare.bvh", 90);
    let out = motif(&["compare", &file, "--ratio", "1.5", "--seed", "3", "--no-gan"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8(out.stdout).unwrap();
    for method in motif_methods::Method::ALL {
        assert!(table.contains(&format!("| {} |", method.label())), "{} missing:\n{table}", method.label());
    }
    assert!(table.contains("→ 135 frames"), "{table}");
    assert!(!motif(&["compare", &file]).status.success(), "a length is required");
}

#[test]
fn resize_with_a_method_writes_the_requested_length() {
    let file = swinging_file("swing-resize.bvh", 90);
    let resized = scratch("seam.bvh");
    let out = motif(&["resize", &file, "--frames", "50", "--method", "seam", "-o", resized.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = motif(&["inspect", resized.to_str().unwrap()]);
    assert!(String::from_utf8(out.stdout).unwrap().contains("frames:     50"));
}

#[test]
fn resize_names_the_methods_it_knows() {
    let file = swinging_file("swing-magic.bvh", 90);
    let resized = scratch("magic.bvh");
    let out = motif(&["resize", &file, "--frames", "50", "--method", "magic", "-o", resized.to_str().unwrap()]);
    assert!(String::from_utf8(out.stderr).unwrap().contains("unknown method \"magic\" (gan, resample, drop, seam, match)"));
}

#[test]
fn filmstrip_draws_one_row_per_clip() {
    let file = swinging_file("swing-strip.bvh", 90);
    let svg = scratch("strip.svg");
    let out = motif(&["filmstrip", &file, &file, "-o", svg.to_str().unwrap(), "--every", "0.5"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    // 90 frames at 30 fps: 2.97 s, so figures at 0, 0.5, … 2.5 s: 6 per row.
    assert_eq!(text.matches("<path").count(), 12, "{text}");
    let out = motif(&["filmstrip", &file, "-o", svg.to_str().unwrap(), "--every", "0"]);
    assert!(String::from_utf8(out.stderr).unwrap().contains("--every"));
}

#[test]
fn filmstrip_draws_a_clip_at_a_tenth_of_the_scale_as_tall_as_the_clip() {
    // Another tool's output may come at another scale (GANimator writes the CMU walk at 0.14×):
    // each row fills its own height, so the same motion draws the same figures a row lower.
    let small = scratch("swing-tenth.bvh");
    std::fs::write(&small, swinging_at(30, 0.1)).unwrap();
    let (file, svg) = (swinging_file("swing-full.bvh", 30), scratch("tenth-strip.svg"));
    let out = motif(&["filmstrip", &file, small.to_str().unwrap(), "-o", svg.to_str().unwrap(), "--every", "0.5"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let strip = std::fs::read_to_string(&svg).unwrap();
    let figures: Vec<Vec<f64>> = strip
        .split(" d=\"")
        .skip(1)
        .map(|path| {
            path.split('"').next().unwrap().split(['M', 'L', ' ']).filter(|v| !v.is_empty()).map(|v| v.parse().unwrap()).collect()
        })
        .collect();
    let (full, small) = figures.split_at(figures.len() / 2);
    assert!(!full.is_empty() && full.len() == small.len(), "{strip}");
    for (a, b) in full.iter().zip(small) {
        assert_eq!(a.len(), b.len());
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            // Points alternate x, y; a row is 112 units tall; coordinates are written to 0.1.
            let expected = if k % 2 == 0 { *x } else { x + 112.0 };
            assert!((y - expected).abs() <= 0.25, "point {k}: {x} in the clip's row, {y} in the tenth's\n{strip}");
        }
    }
}

#[test]
fn output_into_a_pipe_closed_early_ends_quietly() {
    // `motif eval … | head -1`: the reader is gone before the table is written.
    let file = swinging_file("swing-pipe.bvh", 90);
    let files: Vec<&str> = std::iter::repeat_n(file.as_str(), 12).collect();
    let mut child = Command::new(env!("CARGO_BIN_EXE_motif"))
        .arg("eval")
        .args(&files)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && stderr.is_empty(), "{:?}: {stderr}", out.status);
}

/// Runs `motif` on a 40-frame clip (`{}` in `args` is its path); the one-line error it must fail with.
fn refusal(args: &[&str]) -> String {
    // One file per call: tests run in parallel, and a rewrite would be read half-written.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let path = scratch(&format!("bounded-{}.bvh", CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed)));
    std::fs::write(&path, swinging(40)).unwrap();
    let args: Vec<&str> = args.iter().map(|a| if *a == "{}" { path.to_str().unwrap() } else { a }).collect();
    let out = motif(&args);
    assert!(!out.status.success(), "{args:?} succeeded");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr:?}");
    stderr.trim_end().to_string()
}

#[test]
fn convert_refuses_a_frame_rate_of_a_billion() {
    let out = scratch("fast.bvh");
    assert_eq!(
        refusal(&["convert", "{}", "-o", out.to_str().unwrap(), "--fps", "1e9"]),
        "motif: --fps: 1000000000 fps is above the 1000 fps limit"
    );
}

#[test]
fn convert_refuses_a_nan_frame_rate() {
    let out = scratch("nan.bvh");
    assert_eq!(
        refusal(&["convert", "{}", "-o", out.to_str().unwrap(), "--fps", "NaN"]),
        "motif: --fps: NaN is not a positive frame rate"
    );
}

#[test]
fn compare_refuses_a_ratio_of_a_million() {
    assert_eq!(refusal(&["compare", "{}", "--ratio", "1e6", "--no-gan"]), "motif: --ratio: 1000000× is outside 0.25×–8×");
}

#[test]
fn compare_refuses_zero_frames() {
    assert_eq!(
        refusal(&["compare", "{}", "--frames", "0", "--no-gan"]),
        "motif: --frames: 0 frames is outside 0.25×–8× of the input's 40 (10–320 frames)"
    );
}

#[test]
fn negative_or_fractional_frames_are_named_as_not_whole() {
    for frames in ["-5", "2.5"] {
        let line = refusal(&["compare", "{}", "--frames", frames, "--no-gan"]);
        assert!(line.ends_with(&format!("'--frames <FRAMES>': {frames} is not a whole number of frames")), "{line}");
    }
}

#[test]
fn compare_refuses_negative_seconds() {
    assert_eq!(refusal(&["compare", "{}", "--seconds", "-1", "--no-gan"]), "motif: --seconds: -1 is negative");
}

#[test]
fn resize_refuses_a_nan_ratio() {
    let out = scratch("nan-ratio.bvh");
    assert_eq!(
        refusal(&["resize", "{}", "--ratio", "nan", "--method", "drop", "-o", out.to_str().unwrap()]),
        "motif: --ratio: NaN is not a number"
    );
}

#[test]
fn demo_creatures_show_every_leg_in_inspect() {
    for (creature, legs) in [("quadruped", 4), ("hexapod", 6)] {
        let output = scratch(&format!("{creature}.bvh"));
        let out = motif(&["demo", "--creature", creature, "-o", output.to_str().unwrap(), "--seconds", "6"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let out = motif(&["inspect", output.to_str().unwrap()]);
        let stdout = String::from_utf8(out.stdout).unwrap();
        let feet = stdout.lines().find(|l| l.starts_with("feet:")).unwrap();
        assert!(feet.ends_with(&format!("({legs} legs)")), "{feet}");
        assert_eq!(feet.matches(", ").count(), 2 * legs - 1, "an ankle and a toe a leg: {feet}");
    }
    let line = refusal(&["demo", "--creature", "octopus", "-o", "{}"]);
    assert!(line.contains("unknown creature \"octopus\" (quadruped, hexapod)"), "{line}");
}

#[test]
fn resize_refuses_feet_the_clip_does_not_have() {
    let out = scratch("feet.bvh");
    let line = refusal(&["resize", "{}", "--ratio", "2", "--preset", "tiny", "--feet", "Hips,Nope", "-o", out.to_str().unwrap()]);
    assert_eq!(line, "motif: --feet: the clip has no joint named \"Nope\" (see motif inspect)");
}

#[test]
fn resize_refuses_a_structure_level_past_the_finest() {
    let out = scratch("structure.bvh");
    let line =
        refusal(&["resize", "{}", "--ratio", "2", "--preset", "tiny", "--keep-structure", "99", "-o", out.to_str().unwrap()]);
    assert!(line.starts_with("motif: --keep-structure: structure level 99 is past the pyramid's finest level"), "{line}");
}

#[test]
fn what_cannot_fit_webgpus_default_limits_is_refused_before_training() {
    // 33 000 frames at 30 fps train within 128 MiB per buffer (balanced: 128 channels wide at
    // most), but 8× of them, with an expansion's margins, does not.
    let clip = swinging_file("eighteen-minutes.bvh", 33_000);
    let out = scratch("too-long.bvh");
    // Without a runtime directory the Vulkan loader's Wayland probe prints its own complaint.
    let runtime = scratch("runtime");
    std::fs::create_dir_all(&runtime).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_motif"))
        .args(["resize", &clip, "--ratio", "8", "--device", "webgpu", "-o", out.to_str().unwrap()])
        .env("XDG_RUNTIME_DIR", &runtime)
        .output()
        .unwrap();
    let stderr = String::from_utf8(run.stderr).unwrap();
    if stderr.starts_with("no wgpu device") {
        // scripts/setup-test.sh installs lavapipe, so under CI this fails.
        return motif_testdata::absent(&format!("a wgpu device ({})", stderr.trim_end()));
    }
    assert!(!run.status.success() && !out.exists(), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr:?}");
    // 8 × 33 000 frames and 40 at each end (the coarsest level's receptive field), 4 bytes each.
    let line = stderr.trim_end();
    assert!(
        line.starts_with("motif: a result of 264000 frames needs a 128.9 MiB buffer (264080 frames × 128 channels"),
        "{line}"
    );
    assert!(line.contains("past this GPU's 128.0 MiB limit on one storage buffer (WebGPU's default is 128 MiB)"), "{line}");
    // What fits: the most frames whose run stays within the limit, under 8×.
    let fits: f64 = line.rsplit("at most ").next().and_then(|tail| tail.split(' ').next()?.parse().ok()).unwrap();
    assert!(line.ends_with(&format!("at most {fits} frames ({:.2}× the clip) fit", fits / 33_000.0)), "{line}");
    assert!((262_000.0..264_000.0).contains(&fits), "{line}");
}

#[test]
fn filmstrip_refuses_a_negative_or_infinite_step_by_its_value() {
    let svg = scratch("refused-strip.svg");
    for every in ["-1", "inf", "NaN", "0.001"] {
        let line = refusal(&["filmstrip", "{}", "-o", svg.to_str().unwrap(), "--every", every]);
        assert_eq!(line, format!("motif: --every: {} is not a number of seconds from 0.01 up", every.parse::<f64>().unwrap()));
    }
}

#[test]
fn a_negative_seed_is_a_one_line_usage_error() {
    let line = refusal(&["compare", "{}", "--ratio", "2", "--no-gan", "--seed", "-1"]);
    assert!(line.starts_with("motif: invalid value '-1' for '--seed <SEED>'"), "{line}");
}

#[test]
fn a_seed_past_u64_is_a_one_line_usage_error() {
    let line = refusal(&["compare", "{}", "--ratio", "2", "--no-gan", "--seed", "18446744073709551616"]);
    assert!(line.contains("'--seed <SEED>'") && line.contains("too large"), "{line}");
}

#[test]
fn the_largest_seed_resizes() {
    let path = scratch("seed-max-in.bvh");
    std::fs::write(&path, swinging(40)).unwrap();
    let output = scratch("seed-max.bvh");
    let out = motif(&[
        "resize",
        path.to_str().unwrap(),
        "--ratio",
        "2",
        "--method",
        "match",
        "--seed",
        "18446744073709551615",
        "-o",
        output.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(motif_bvh::read(&std::fs::read_to_string(&output).unwrap()).unwrap().frames(), 80);
}

#[test]
fn a_ratio_of_exactly_a_quarter_resizes() {
    // 0.25 × 41 rounds to 10, under the 11 frames a quarter allows: the end of the range still holds.
    let path = scratch("quarter-in.bvh");
    std::fs::write(&path, swinging(41)).unwrap();
    let output = scratch("quarter.bvh");
    let out =
        motif(&["resize", path.to_str().unwrap(), "--ratio", "0.25", "--method", "resample", "-o", output.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(motif_bvh::read(&std::fs::read_to_string(&output).unwrap()).unwrap().frames(), 11);
}

#[test]
fn seconds_count_from_the_first_frame_to_the_last() {
    let path = scratch("seconds-in.bvh");
    std::fs::write(&path, swinging(40)).unwrap();
    let out = motif(&["compare", path.to_str().unwrap(), "--seconds", "2", "--no-gan"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8(out.stdout).unwrap().contains("→ 61 frames"));
}

#[test]
fn a_latin1_joint_name_is_read_with_a_warning() {
    let path = scratch("latin1.bvh");
    let bytes = swinging(40).replace("LeftFoot", "Pied_GAUCHE_\u{1}").into_bytes();
    let bytes: Vec<u8> = bytes.into_iter().map(|b| if b == 1 { 0xe9 } else { b }).collect();
    std::fs::write(&path, bytes).unwrap();
    let out = motif(&["inspect", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8(out.stdout).unwrap().contains("Pied_GAUCHE_é"));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.starts_with(&format!("{}:6: warning: not UTF-8", path.display())), "{stderr}");
}

#[test]
fn a_binary_file_is_not_a_bvh_file_on_line_1() {
    let path = scratch("model.bin");
    std::fs::write(&path, [0x4d, 0x4f, 0x54, 0x49, 0x46, 0, 0, 1, 2, 3]).unwrap();
    let out = motif(&["inspect", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.trim_end(), format!("{}:1: not a BVH file (binary data: byte 0x00 at offset 5)", path.display()));
}

#[test]
fn a_device_without_end_is_refused_at_once() {
    let out = motif(&["inspect", "/dev/zero"]);
    assert!(!out.status.success());
    assert!(String::from_utf8(out.stderr).unwrap().starts_with("/dev/zero:1: not a BVH file (binary data"));
}

#[test]
fn a_model_for_another_skeleton_is_refused_in_one_line() {
    let clip = swinging_file("model-clip.bvh", 40);
    let (model, out) = (scratch("swinging.motif-model"), scratch("model-out.bvh"));
    let (model, out) = (model.to_str().unwrap(), out.to_str().unwrap());
    let trained = motif(&["resize", &clip, "--ratio", "2", "--preset", "tiny", "--save-model", model, "-o", out]);
    assert!(trained.status.success(), "{}", String::from_utf8_lossy(&trained.stderr));
    let renamed = scratch("renamed.bvh");
    std::fs::write(&renamed, swinging(40).replace("LeftFoot", "RightFoot")).unwrap();
    let run = motif(&["resize", renamed.to_str().unwrap(), "--ratio", "2", "--model", model, "-o", out]);
    assert!(!run.status.success());
    assert_eq!(String::from_utf8(run.stderr).unwrap(), format!("{model}: the model was trained on another skeleton\n"));
}

#[test]
fn the_coverage_search_is_on_unless_search_0_asks_for_the_seeds_own_draw() {
    let clip = swinging_file("search-clip.bvh", 40);
    let model = scratch("search.motif-model");
    let model = model.to_str().unwrap();
    let result = |name: &str, extra: &[&str]| {
        let out = scratch(name);
        let mut args = vec!["resize", &clip, "--ratio", "2", "--preset", "tiny", "-o", out.to_str().unwrap()];
        args.extend(extra);
        let run = motif(&args);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let default = result("search-default.bvh", &["--save-model", model]);
    assert_eq!(default, result("search-8.bvh", &["--model", model, "--search", "8"]));
    assert_ne!(default, result("search-2.bvh", &["--model", model, "--search", "2"]));
    assert_ne!(default, result("search-0.bvh", &["--model", model, "--search", "0"]));
    for rounds in ["65", "-1", "many"] {
        let line = refusal(&["resize", "{}", "--ratio", "2", "--search", rounds, "-o", model]);
        assert!(line.starts_with(&format!("motif: invalid value '{rounds}' for '--search <SEARCH>'")), "{line}");
        assert!(line.contains(&format!("\"{rounds}\" is not a number of rounds from 0 to 64")), "{line}");
    }
}

#[test]
fn a_bvh_file_given_as_a_model_is_refused_in_one_line() {
    let path = scratch("not-a-model-in.bvh");
    std::fs::write(&path, swinging(40)).unwrap();
    let output = scratch("not-a-model.bvh");
    let out = motif(&[
        "resize",
        path.to_str().unwrap(),
        "--ratio",
        "2",
        "--model",
        path.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with(&format!("{}: ", path.display())), "{stderr}");
}

#[test]
fn export_picks_the_format_from_the_extension_or_the_flag() {
    let input = scratch("tiny-export.bvh");
    std::fs::write(&input, TINY).unwrap();
    let input = input.to_str().unwrap();
    let glb = scratch("tiny.glb");
    let out = motif(&["export", input, "-o", glb.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("glTF (.glb), 2 joints, 2 frames"), "{stdout}");
    assert_eq!(&std::fs::read(&glb).unwrap()[..4], b"glTF");

    let table = scratch("tiny.txt");
    let out = motif(&["export", input, "-o", table.to_str().unwrap(), "--format", "csv", "--unit", "m"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&table).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "frame,time,Hips_x,Hips_y,Hips_z,LeftFoot_x,LeftFoot_y,LeftFoot_z,LeftFoot_end_x,LeftFoot_end_y,LeftFoot_end_z"
    );
    // Frame 0: the root at (0, 5, 0) in metres, the foot and its End Site at their offsets from there.
    assert_eq!(lines[1], "0,0.000000,0.000000,5.000000,0.000000,1.000000,0.000000,0.000000,1.000000,-1.000000,1.000000");
    assert!(lines[2].starts_with("1,0.033333,1.000000,5.000000,0.000000,"), "{}", lines[2]);

    let bvh = scratch("tiny-again.BVH");
    assert!(motif(&["export", input, "-o", bvh.to_str().unwrap()]).status.success());
    assert_eq!(motif_bvh::read(&std::fs::read_to_string(&bvh).unwrap()).unwrap().frames(), 2);
}

#[test]
fn export_refuses_an_unknown_extension() {
    let out = scratch("clip.obj");
    assert_eq!(
        refusal(&["export", "{}", "-o", out.to_str().unwrap()]),
        format!(
            "{}: cannot tell the format from the extension 'obj': name the file .glb, .csv or .bvh, or give --format",
            out.display()
        )
    );
}

#[test]
fn export_refuses_an_unknown_format_or_unit() {
    let out = scratch("clip.glb");
    let format = refusal(&["export", "{}", "-o", out.to_str().unwrap(), "--format", "fbx"]);
    assert!(format.contains("--format") && format.contains("'fbx' is not one of bvh, glb, csv"), "{format}");
    let unit = refusal(&["export", "{}", "-o", out.to_str().unwrap(), "--unit", "ft"]);
    assert!(unit.contains("--unit") && unit.contains("'ft' is not one of m, dm, cm, mm, in"), "{unit}");
}

#[test]
fn export_names_the_file_it_cannot_read_or_write() {
    let out = scratch("never.glb");
    let missing = motif(&["export", "/nonexistent/clip.bvh", "-o", out.to_str().unwrap()]);
    assert!(!missing.status.success());
    assert!(String::from_utf8(missing.stderr).unwrap().starts_with("/nonexistent/clip.bvh: "));
    assert!(refusal(&["export", "{}", "-o", "/nonexistent/dir/clip.glb"]).starts_with("/nonexistent/dir/clip.glb: "));
}

#[test]
fn resize_refuses_a_variation_count_out_of_bounds() {
    let out = scratch("crowd.bvh");
    for count in ["0", "33"] {
        let line = refusal(&["resize", "{}", "--ratio", "2", "--variations", count, "-o", out.to_str().unwrap()]);
        assert_eq!(line, format!("motif: --variations: {count} variations: from 1 to 32 at once"));
    }
}

/// Rows of the `--variations` table: file, seed and the metric cells, as printed.
fn variation_rows(stdout: &str) -> Vec<Vec<String>> {
    let rows = stdout.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| file"));
    rows.map(|l| l.trim_matches('|').split(" | ").map(|c| c.trim().to_string()).collect()).collect()
}

#[test]
fn resize_writes_numbered_variations_from_one_model_with_their_metrics() {
    let Some(input) = motif_testdata::path("pybvh_bvh_example_mixed_orders.bvh") else {
        return motif_testdata::absent("pybvh_bvh_example_mixed_orders.bvh");
    };
    let output = scratch("crowd-gan.bvh");
    let out = motif(&[
        "resize",
        input.to_str().unwrap(),
        "--frames",
        "100",
        "--preset",
        "tiny",
        "--seed",
        "41",
        "--variations",
        "3",
        "-o",
        output.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8(out.stdout).unwrap();
    let rows = variation_rows(&stdout);
    assert_eq!(rows.len(), 3, "{stdout}");
    let mut texts = Vec::new();
    for (k, row) in (1..).zip(&rows) {
        let path = scratch(&format!("crowd-gan-{k}.bvh"));
        assert_eq!(row[0], path.display().to_string());
        assert_eq!(row[1], (40 + k).to_string(), "consecutive seeds from --seed");
        assert_eq!(row.len(), 4 + motif_metrics::COLUMN_COUNT, "{row:?}");
        assert!(row[4].ends_with('%'), "coverage first: {row:?}");
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(motif_bvh::read(&text).unwrap().frames(), 100);
        texts.push(text);
    }
    assert!(!output.exists(), "only the numbered files are written");
    assert!(texts[0] != texts[1] && texts[1] != texts[2], "each seed makes another result");
    assert!(stdout.contains("\ninter-sample diversity "), "{stdout}");

    // --seed also seeds the training: alone, it makes the first variation's file.
    let single = scratch("crowd-single.bvh");
    let args = ["resize", input.to_str().unwrap(), "--frames", "100", "--preset", "tiny", "--seed", "41", "-o"];
    let out = motif(&[&args[..], &[single.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&single).unwrap(), texts[0]);
}

#[test]
fn resize_with_locks_and_a_loop_keeps_them_and_eval_scores_the_seams() {
    // The walk at 120 fps: 1s:2s is frames 120–239, placed at frame 300 of the 600; the dance at
    // 100 fps: frames 100–199.
    for (clip, method, lock_end) in [
        ("cmu_12_01_walk_pybvh.bvh", "match", 420),
        ("cmu_12_01_walk_pybvh.bvh", "gan", 420),
        ("rokoko_jesse_dance.bvh", "match", 400),
    ] {
        let Some(path) = motif_testdata::path(clip) else { continue };
        let input = path.to_str().unwrap();
        let out = scratch(&format!("{clip}-locked-{method}.bvh"));
        let locks = ["--lock", "0:10", "--lock", "1s:2s@300", "--loop", "--in-place"];
        let mut args =
            vec!["resize", input, "--frames", "600", "--method", method, "--preset", "tiny", "-o", out.to_str().unwrap()];
        args.extend(locks);
        let run = motif(&args);
        assert!(run.status.success(), "{clip} {method}: {}", String::from_utf8_lossy(&run.stderr));
        let mut args = vec!["eval", input, out.to_str().unwrap()];
        args.extend(locks);
        let eval = motif(&args);
        assert!(eval.status.success(), "{clip} {method}: {}", String::from_utf8_lossy(&eval.stderr));
        let text = String::from_utf8(eval.stdout).unwrap();
        let lock_end = format!("out of lock  at frame {lock_end} ");
        for seam in ["out of lock  at frame 10 ", "into lock    at frame 300 ", &lock_end, "loop         last → first"] {
            assert!(text.contains(seam), "{clip} {method}: no {seam:?} in\n{text}");
        }
        // Read back from the file: every locked frame is the original's.
        let error: f64 = text.split("locked frames off by at most ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        assert!(error < 1e-4, "{clip} {method}: locked frames off by {error} rad");
    }
}

#[test]
fn keep_ends_puts_the_clips_first_and_last_moments_at_the_results_ends() {
    // The walk at 120 fps: half a second is 60 frames, so the 600-frame result opens on the clip's
    // frames 0–59 and closes on its last 60 (result frames 540–599).
    let Some(path) = motif_testdata::path("cmu_12_01_walk_pybvh.bvh") else { return };
    let input = path.to_str().unwrap();
    let out = scratch("walk-kept-ends.bvh");
    let run =
        motif(&["resize", input, "--frames", "600", "--method", "match", "--keep-ends", "0.5s", "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let eval = motif(&["eval", input, out.to_str().unwrap(), "--keep-ends", "0.5s"]);
    assert!(eval.status.success(), "{}", String::from_utf8_lossy(&eval.stderr));
    let text = String::from_utf8(eval.stdout).unwrap();
    for seam in ["out of lock  at frame 60 ", "into lock    at frame 540 "] {
        assert!(text.contains(seam), "no {seam:?} in\n{text}");
    }
    let error: f64 = text.split("locked frames off by at most ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!(error < 1e-4, "locked frames off by {error} rad");
}

#[test]
fn bad_locks_are_one_line_errors() {
    let out = scratch("locks.bvh");
    let o = out.to_str().unwrap();
    let resize = |extra: &[&str]| {
        let mut args = vec!["resize", "{}", "--frames", "40", "--method", "match", "-o", o];
        args.extend(extra);
        refusal(&args)
    };
    assert_eq!(resize(&["--lock", "10:60"]), "motif: lock 10:60 ends past the clip's 40 frames");
    assert_eq!(resize(&["--lock", "20:10"]), "motif: lock 20:10 is empty (its end must come after its start)");
    assert_eq!(
        resize(&["--lock", "0:20", "--lock", "10:30"]),
        "motif: locks 0:20 and 10:30 overlap in the result (frames 10–19); place them apart with @AT"
    );
    assert_eq!(resize(&["--lock", "0:20@30"]), "motif: lock 0:20@30 ends past the 40-frame result");
    assert_eq!(
        resize(&["--lock", "0:40", "--loop"]),
        "motif: a loop needs unlocked frames at the result's start or end to close over"
    );
    assert_eq!(
        resize(&["--keep-ends", "21"]),
        "motif: --keep-ends: 21 frames at each end: at least 1 and at most half the clip's 40 frames"
    );
    assert!(resize(&["--keep-ends", "0"]).starts_with("motif: --keep-ends: 0 frames at each end"));
    assert!(resize(&["--keep-ends", "5", "--loop"]).contains("cannot be used with"));
    assert!(resize(&["--keep-ends", "1m"]).contains("\"1m\" is not a frame number or a time in seconds"));
    assert!(resize(&["--lock", "ten:20"]).contains("\"ten\" is not a frame number or a time in seconds"));
    assert!(resize(&["--lock", "10"]).contains("\"10\" is not START:END"));
    assert!(resize(&["--in-place"]).contains("--loop"));
    let line = refusal(&["resize", "{}", "--frames", "20", "--method", "gan", "--preset", "tiny", "--lock", "0:30", "-o", o]);
    assert_eq!(line, "motif: lock 0:30 (30 frames) is longer than the 20-frame result");
    let line = refusal(&["resize", "{}", "--frames", "40", "--method", "seam", "--loop", "-o", o]);
    assert_eq!(line, "motif: --lock, --keep-ends and --loop work with --method gan or match, not seam");
}
