//! Helpers the bench binaries share.

/// CPU seconds (user + system) from a Linux `stat` file: `/proc/self/stat` for the process,
/// `/proc/thread-self/stat` for the calling thread; 0 where it cannot be read.
pub fn cpu_seconds(stat: &str) -> f64 {
    let stat = std::fs::read_to_string(stat).unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}
