//! The benchmark report: the machine and the date, the table of
//! measurements, and its section of `BENCHMARKS.md`.

use std::path::Path;
use std::process::Command;

use super::{Measurement, Options};

pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cores}-core VM, {cpu}")
}

pub fn date() -> String {
    Command::new("date")
        .arg("-u")
        .arg("+%Y-%m-%d %H:%M UTC")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown date".into())
}

pub(super) fn table(rows: &[Measurement], o: &Options) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "- **Date:** {}", date());
    let _ = writeln!(s, "- **Machine:** {}", machine());
    let _ = writeln!(
        s,
        "- **Command:** `cargo xtask bench{}{}`",
        if o.args.is_empty() { "" } else { " " },
        o.args
    );
    let _ = writeln!(
        s,
        "- Each scene ran in a fresh process. ns/particle-step = wall time of the run / (bodies × steps); the split is the engine's own phase timers (`dem_core::PhaseTimes`: neighbour-list rebuilds, the force pass, the closing kick, the drift), \"other\" is the rest of the run (setup, recording the intruder, stop rule). Peak memory is the process's peak resident set (`VmHWM`, including the loaded bed) per body; \"above start\" subtracts the resident set the child had before it read anything (the binary's pages and the runtime, a fixed ~MB that dominates small scenes). \"Engine holds\" is the simulation's own heap at the end of the run (`dem_core::Memory`, from its arrays' capacities: bodies / neighbour list / contact springs / step scratch), per body; the resident peak also holds the rebuild's old and new lists at once, the caller's bed and record, and freed blocks the allocator keeps.\n"
    );
    if !rows.is_empty() {
        s.push_str(&table_rows(rows));
    }
    s
}

pub(super) fn table_rows(rows: &[Measurement]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| scene | bodies | steps | threads | ns / particle-step | neighbour | pair | kick | drift | other | 2-thread speed-up | rebuilds | listed pairs / body | peak memory / body | above start / body | engine holds / body (bodies / list / history / scratch) |"
    );
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (k, r) in rows.iter().enumerate() {
        let ns = |x: f64| r.ns_per_particle_step(x);
        let other = (r.wall - r.neighbor - r.pair - r.kick - r.drift).max(0.0);
        let speedup = if r.threads > 1 {
            rows[..k]
                .iter()
                .rev()
                .find(|b| b.scene == r.scene && b.threads == 1)
                .map(|b| format!("{:.2}", b.wall / r.wall))
                .unwrap_or_default()
        } else {
            String::new()
        };
        let mem = r
            .peak_rss
            .map(|b| format!("{:.0} B", b as f64 / r.bodies as f64))
            .unwrap_or_else(|| "n/a".into());
        let above = match (r.peak_rss, r.start_rss) {
            (Some(p), Some(s0)) => {
                format!("{:.0} B", p.saturating_sub(s0) as f64 / r.bodies as f64)
            }
            _ => "n/a".into(),
        };
        let held = match r.held {
            Some(h) => {
                let per = |b: u64| b as f64 / r.bodies as f64;
                format!(
                    "{:.0} B ({:.0} / {:.0} / {:.0} / {:.0})",
                    per(h.iter().sum()),
                    per(h[0]),
                    per(h[1]),
                    per(h[2]),
                    per(h[3])
                )
            }
            None => "n/a".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} | {:.2} | {} | {} | {} |",
            r.scene,
            r.bodies,
            r.steps,
            r.threads,
            ns(r.wall),
            ns(r.neighbor),
            ns(r.pair),
            ns(r.kick),
            ns(r.drift),
            ns(other),
            speedup,
            r.rebuilds,
            r.listed_pairs as f64 / r.bodies as f64,
            mem,
            above,
            held
        );
    }
    s
}

/// Replaces the section of `path` marked for this selection of scenes
/// (`key`, e.g. `a,b,c,d + scaling`), or appends it, atomically: runs of
/// different selections keep their own sections.
pub fn write_section(path: &Path, key: &str, report: &str) -> Result<(), String> {
    let begin = format!("<!-- cargo xtask bench [{key}]: begin -->");
    let end = format!("<!-- cargo xtask bench [{key}]: end -->");
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let section =
        format!("{begin}\n## Standard scenes (`cargo xtask bench`: {key})\n\n{report}\n{end}");
    let new = match (old.find(&begin), old.find(&end)) {
        (Some(a), Some(b)) if b > a => {
            format!("{}{}{}", &old[..a], section, &old[b + end.len()..])
        }
        _ => format!("{}\n\n{section}\n", old.trim_end()),
    };
    dem_core::io::write_atomic(path, new.as_bytes()).map_err(|e| e.to_string())
}
