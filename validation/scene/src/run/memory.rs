//! The process's peak resident memory, for a run's `memory` record.
//!
//! Lives here: [`PeakMemory`] and the one reader of it (Linux
//! `/proc/self/status`, field `VmHWM`; `None` elsewhere or if unreadable).
//! It is the whole process's high-water mark, so it is recorded for
//! `latcon run` only, not for the cases of a sweep (which share a process).

use serde::{Deserialize, Serialize};

/// Peak resident memory of the process, in total and per mesh vertex.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeakMemory {
    pub peak_resident_bytes: u64,
    pub bytes_per_vertex: f64,
}

impl PeakMemory {
    /// The high-water mark so far, divided over `vertices`.
    pub fn now(vertices: usize) -> Option<Self> {
        let status = std::fs::read_to_string("/proc/self/status").ok()?;
        let bytes = parse_vm_hwm(&status)?;
        Some(Self {
            peak_resident_bytes: bytes,
            bytes_per_vertex: bytes as f64 / vertices.max(1) as f64,
        })
    }
}

/// `VmHWM:   1234 kB` → bytes.
fn parse_vm_hwm(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut words = line["VmHWM:".len()..].split_whitespace();
    let value: u64 = words.next()?.parse().ok()?;
    match words.next()? {
        "kB" => value.checked_mul(1024),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_high_water_mark_in_kibibytes() {
        let status = "Name:\tlatcon\nVmPeak:\t  9000 kB\nVmHWM:\t    2048 kB\nVmRSS:\t 1000 kB\n";
        assert_eq!(parse_vm_hwm(status), Some(2048 * 1024));
        assert_eq!(parse_vm_hwm("VmHWM: 12 MB\n"), None, "unknown unit");
        assert_eq!(parse_vm_hwm("VmRSS: 12 kB\n"), None, "no VmHWM line");
    }

    #[test]
    fn a_live_process_reports_at_least_its_buffer() {
        // a 64 MiB buffer touched page by page raises the high-water mark
        let buffer = vec![1u8; 64 << 20];
        let peak = PeakMemory::now(1000);
        assert!(buffer.iter().step_by(4096).all(|&b| b == 1));
        if let Some(p) = peak {
            assert!(p.peak_resident_bytes >= 64 << 20, "{p:?}");
            assert!((p.bytes_per_vertex - p.peak_resident_bytes as f64 / 1000.0).abs() < 1e-6);
        }
    }
}
