//! Throughput of `bvh::read` and `bvh::write` on large files made from the real samples in
//! `../shared/bvh`: each file's header, then its data lines repeated to the target size, so the
//! exporters' own formatting (CRLF, trailing spaces, column widths) is what gets measured.
//!
//! `cargo bench --bench bvh_read [-- MEGABYTES]` (default 64; 1 MB = 10^6 bytes).

use motif_bvh as bvh;
use std::time::{Duration, Instant};

fn main() {
    let megabytes: f64 = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(64.0);
    let paths = motif_testdata::paths();
    let mut totals = [Totals::default(); 2];
    println!("{:<36} {:>7}   {:>20}   {:>20}", "file (enlarged)", "MB", "read MB/s (CPU)", "write MB/s (CPU)");
    for path in paths {
        let text = std::fs::read_to_string(&path).expect("readable sample");
        let big = enlarge(&text, (megabytes * 1e6) as usize);
        let (parsed, read, read_cpu) = best_of_3(|| bvh::read(&big).expect("enlarged sample reads"));
        let (written, write, write_cpu) = best_of_3(|| bvh::write(&parsed));
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        let runs = [Totals::one(big.len(), read, read_cpu), Totals::one(written.len(), write, write_cpu)];
        println!("{name:<36} {:>7.1}   {}   {}", mb(big.len()), runs[0], runs[1]);
        for (total, run) in totals.iter_mut().zip(runs) {
            total.add(run);
        }
    }
    println!("{:<36} {:>7.1}   {}   {}", "all", mb(totals[0].bytes), totals[0], totals[1]);
}

/// Bytes handled and the wall and CPU time it took.
#[derive(Clone, Copy, Default)]
struct Totals {
    bytes: usize,
    wall: Duration,
    cpu: Option<Duration>,
}

impl Totals {
    fn one(bytes: usize, wall: Duration, cpu: Option<Duration>) -> Self {
        Totals { bytes, wall, cpu }
    }

    fn add(&mut self, other: Totals) {
        let cpu = self.cpu.unwrap_or_default();
        *self = Totals { bytes: self.bytes + other.bytes, wall: self.wall + other.wall, cpu: other.cpu.map(|c| c + cpu) };
    }
}

impl std::fmt::Display for Totals {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rate = |time: Duration| mb(self.bytes) / time.as_secs_f64();
        match self.cpu.filter(|c| !c.is_zero()) {
            Some(cpu) => write!(f, "{:>10.0} ({:>6.0})", rate(self.wall), rate(cpu)),
            None => write!(f, "{:>10.0} {:>8}", rate(self.wall), "(-)"),
        }
    }
}

/// The file's hierarchy and frame time, then its data lines repeated until about `size` bytes.
/// The Node benchmark of the wasm reader (benches/wasm-reader/bench.mjs) builds the same text.
fn enlarge(text: &str, size: usize) -> String {
    let motion = text.find("MOTION").expect("sample has MOTION");
    // MOTION, Frames: and Frame Time: take three lines; the data follows.
    let header: Vec<&str> = text[motion..].splitn(4, '\n').collect();
    let [_, _, time_line, data] = header[..] else { panic!("sample has no data after Frame Time") };
    let copies = size.div_ceil(data.len()).max(1);
    let frames = copies * data.lines().filter(|l| !l.trim().is_empty()).count();
    let mut big = String::with_capacity(motion + copies * data.len() + 64);
    big.push_str(&text[..motion]);
    big.push_str(&format!("MOTION\nFrames: {frames}\n{time_line}\n"));
    (0..copies).for_each(|_| big.push_str(data));
    big
}

/// The result of the fastest of three runs, and its wall and CPU time. The CPU time tells the
/// reader's own speed from a machine busy with other work (this one has two shared cores).
fn best_of_3<T>(mut run: impl FnMut() -> T) -> (T, Duration, Option<Duration>) {
    let mut best = None::<(T, Duration, Option<Duration>)>;
    for _ in 0..3 {
        let (start, cpu_start) = (Instant::now(), cpu_time());
        let result = std::hint::black_box(run());
        let (took, cpu) = (start.elapsed(), cpu_time().zip(cpu_start).map(|(end, start)| end - start));
        if best.as_ref().is_none_or(|(_, b, _)| took < *b) {
            best = Some((result, took, cpu));
        }
    }
    best.expect("ran three times")
}

/// CPU time of this thread (Linux: utime + stime from /proc, in 1/100 s ticks).
fn cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // Fields after the ")" that ends the command name start at field 3 (state); utime and stime are 14 and 15.
    let fields: Vec<&str> = stat.rsplit(')').next()?.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

fn mb(bytes: usize) -> f64 {
    bytes as f64 / 1e6
}
