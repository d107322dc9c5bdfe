//! The real third-party BVH files in `../shared/bvh` beside the clone, for tests and benches.
//! They are never copied into the repository.
//!
//! Where a file (or another thing a test needs, such as lavapipe or Blender) is absent, tests
//! skip locally but **fail** under `CI=true` or `MOTIF_REQUIRE_SHARED=1`, so a green CI always
//! means the real thing was tested. A skip is written straight to stderr: libtest captures
//! `println!`/`eprintln!` of passing tests, which would hide it.

use motif_motion::locks::{Constraints, Lock, Loop};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `../shared/bvh` beside the workspace.
pub fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bvh")
}

/// True where an absent shared file or tool must fail the test run (CI, or asked for).
pub fn required() -> bool {
    let set = |name| std::env::var(name).is_ok_and(|v| !v.is_empty() && v != "0" && v != "false");
    set("CI") || set("MOTIF_REQUIRE_SHARED")
}

/// Reports that `what` is absent: a panic where it is required, else a visible skip.
pub fn absent(what: &str) {
    if required() {
        panic!("{what} is absent, and CI=true or MOTIF_REQUIRE_SHARED=1 requires it");
    }
    // Not eprintln!: that goes to the test harness's capture buffer.
    let _ = writeln!(std::io::stderr(), "skipped: {what} is absent");
}

/// The path of one shared file, or `None` (reported through [`absent`]) where it is missing.
pub fn path(name: &str) -> Option<PathBuf> {
    let path = dir().join(name);
    if path.is_file() {
        Some(path)
    } else {
        absent(&path.display().to_string());
        None
    }
}

/// The text of one shared file, or `None` where it is missing.
pub fn text(name: &str) -> Option<String> {
    path(name).map(|p| read(&p))
}

/// Every shared `.bvh` file's path, sorted; empty where the folder is absent.
pub fn paths() -> Vec<PathBuf> {
    let dir = dir();
    let Ok(entries) = std::fs::read_dir(&dir) else {
        absent(&dir.display().to_string());
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> =
        entries.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "bvh")).collect();
    paths.sort();
    if paths.is_empty() {
        absent(&format!("every .bvh file in {}", dir.display()));
    }
    paths
}

/// Every shared `.bvh` file as (file name, text), sorted by name.
pub fn all() -> Vec<(String, String)> {
    paths().iter().map(|p| (p.file_name().unwrap_or_default().to_string_lossy().into_owned(), read(p))).collect()
}

/// The lock and loop cases every engine is tested on, for a clip of `frames` frames (a few dozen
/// at least), as (result length, constraints): two locks in a longer result, a lock at the clip's
/// end in a shorter tiling loop, the whole clip locked, a lock placed with `at` in an in-place
/// loop, and a loop alone.
pub fn lock_cases(frames: usize) -> Vec<(usize, Constraints)> {
    let third = frames / 3;
    let lock = |range: std::ops::Range<usize>, at| Lock { frames: range, at };
    [
        (2 * frames, vec![lock(0..10, None), lock(third..2 * third, None)], None),
        (frames / 2, vec![lock(frames - 20..frames, None)], Some(Loop::Tile)),
        (frames, vec![lock(0..frames, None)], None),
        (3 * frames / 2, vec![lock(third..third + 30, Some(5))], Some(Loop::InPlace)),
        (frames, vec![], Some(Loop::Tile)),
    ]
    .into_iter()
    .map(|(length, locks, looping)| (length, Constraints { locks, looping }))
    .collect()
}

fn read(path: &Path) -> String {
    // Lossy: some real exporters write 8-bit joint names; the reader's own tests decide about those.
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    String::from_utf8_lossy(&bytes).into_owned()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_shared_folder_is_beside_the_clone() {
        assert!(super::dir().ends_with("shared/bvh"));
        // Under CI this fails when the data is gone, which is the point.
        let files = super::all();
        if super::required() {
            assert!(files.len() >= 8, "expected the 8 shared files, found {}", files.len());
        }
    }
}
