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
    let header = TINY.split("Frames:").next().unwrap();
    let rows: String = (0..frames)
        .map(|f| format!("{} 5 0 {} 0 0 {} 0 0\n", f as f32 * 0.1, (f as f32 * 0.3).sin() * 20.0, (f as f32 * 0.2).cos() * 30.0))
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
    assert!(text.lines().next().unwrap().contains("100.0%"), "a clip covers itself: {text}");
    assert_eq!(text.lines().count(), motif_metrics::Metrics::COLUMNS.len());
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
