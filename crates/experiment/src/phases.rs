//! One line for a run's phase split: the engine's own timers
//! ([`dem_core::PhaseTimes`], built in with `dem-core/phase-timers`) and
//! the rest of the run's wall time.

use intruder::ImpactRecord;

/// `pair … s, neighbour … s (… rebuilds, … rows kept), kick … s, drift … s,
/// rest … s`, where the rest is the wall time outside the four phases (the
/// set-up, the first list, the per-step record and the stop rule); `None`
/// when the engine was built without its timers (every phase reads zero).
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use intruder::{ImpactSpec, run_impact};
/// use bed_prep::settle;
/// use dem_core::{Dim2, Parallelism};
/// let mut spec = ImpactSpec::paper_fig3a(200, 0.1);
/// spec.stop.max_steps = Some(50);
/// let bed = settle::<Dim2>(&spec.bed, Parallelism::Sequential, |_| {})?;
/// let record = run_impact(&spec, &bed, Parallelism::Sequential)?;
/// if let Some(line) = experiment::phases::split(&record) {
///     assert!(line.starts_with("pair "));
/// }
/// # Ok(())
/// # }
/// ```
pub fn split(record: &ImpactRecord) -> Option<String> {
    let t = record.engine.times;
    let timed = t.total();
    if timed.is_zero() {
        return None;
    }
    let rest = (record.wall_seconds - timed.as_secs_f64()).max(0.0);
    Some(format!(
        "pair {:.2} s, neighbour {:.2} s ({} rebuilds, {} rows kept), kick {:.2} s, drift {:.2} s, rest {rest:.2} s",
        t.pair.as_secs_f64(),
        t.neighbor.as_secs_f64(),
        record.engine.rebuilds,
        record.engine.kept_rows,
        t.kick.as_secs_f64(),
        t.drift.as_secs_f64(),
    ))
}
