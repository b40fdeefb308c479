//! `granimpact carry`: printing around `experiment::carry`.

use std::path::Path;

use experiment::RunStore;
use experiment::carry::{self, Setup};

/// Carries the runs of `from` in `store` to this build's code version if
/// the sample's re-runs match bit for bit (`plan_only`: print the sample).
pub fn carry(
    store: &Path,
    from: &str,
    jobs: usize,
    threads: usize,
    plan_only: bool,
) -> Result<(), String> {
    if jobs == 0 {
        return Err("invalid `--jobs` = 0: must be >= 1".into());
    }
    let store = RunStore::new(store);
    let cache = experiment::bed_cache();
    let plan = carry::plan(&store, from, &cache).map_err(|e| e.to_string())?;
    let stored: f64 = plan.checks.iter().map(|c| c.stored_wall_seconds).sum();
    say!(
        "{} finished runs in {} series under {from}; re-running {} ({} on a bed made from nothing), {stored:.0} s of stored wall time; {} series not checked (bed not in {})",
        plan.runs,
        plan.groups,
        plan.checks.len(),
        plan.checks.iter().filter(|c| c.fresh_bed).count(),
        plan.groups - plan.checks.len(),
        cache.dir().display()
    );
    if plan_only {
        for c in &plan.checks {
            say!(
                "{} {} bodies, {:.1} s{}",
                c.scene_hash,
                c.bodies,
                c.stored_wall_seconds,
                if c.fresh_bed {
                    ", bed made from nothing"
                } else {
                    ""
                }
            );
        }
        return Ok(());
    }
    let to = experiment::CODE_VERSION;
    let scratch = store.dir().join(".carry-beds");
    let setup = Setup {
        to,
        cache: &cache,
        scratch: &scratch,
        jobs,
    };
    let rerun = carry::rerun_with(to, (threads / jobs).max(1));
    let done = carry::carry(&store, &plan, &setup, &rerun, |k, n, c, s| {
        eprintln!(
            "[{k}/{n}] {} ({} bodies) re-run in {s:.1} s",
            c.scene_hash, c.bodies
        );
    })
    .map_err(|e| e.to_string())?;
    say!(
        "carried {} files from {from} to {to}: all {} re-runs matched bit for bit ({:.0} s); record in {}",
        done.files,
        done.checks.len(),
        done.wall_seconds,
        store.version_dir(to).join(carry::CARRIED).display()
    );
    Ok(())
}
