//! Carrying a store's finished runs over to a new code version, only where
//! re-runs under the new build give the same bits.
//!
//! The code version ([`crate::CODE_VERSION`]) changes with any edit to the
//! engine's sources, so a change meant to leave every number as it was (a
//! faster pass over the same arithmetic, a refactor) would orphan every
//! stored run. [`carry`] checks the promise on a sample instead of taking it
//! on trust, by this rule, fixed before any carry is made:
//!
//! 1. The old version's finished runs are grouped by scene with the
//!    intruder's speed and lateral position left out: one group per series
//!    of a study.
//! 2. From each group whose bed is in the cache, the run that took the
//!    least wall time is re-run. In each dimension, the group on the
//!    smallest bed (fewest grains; the first by bed key among equals) is
//!    re-run on a bed made from nothing in a scratch cache, so that bed
//!    preparation is checked as well.
//! 3. A re-run matches when its summary (every field but the code version
//!    and the wall time) and, where one is stored, its trace are equal as
//!    JSON text. Floats are written in shortest round-trip form, so equal
//!    text means equal bits.
//! 4. If every re-run matches, every file of the old version is written
//!    under the new one (summaries with the new code version, files already
//!    there kept), with `CARRIED.json` beside them naming the check
//!    ([`Carried`]). If any differs, nothing is written, and the first
//!    difference is named.
//!
//! Groups whose bed is neither in the cache nor the smallest are not
//! re-run; [`Carried::unchecked`] counts them. A sample is evidence, not
//! proof: the record says which groups were checked.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use bed_prep::BedCache;
use intruder::ImpactSpec;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{Error, invalid};
use crate::store::{RunStore, RunSummary, Trace};

/// One sampled run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Check {
    /// The run's scene hash.
    pub scene_hash: String,
    /// Bodies in the run.
    pub bodies: usize,
    /// Its stored wall time (s).
    pub stored_wall_seconds: f64,
    /// Whether it is re-run on a bed made from nothing.
    pub fresh_bed: bool,
    /// The scene.
    #[serde(skip)]
    pub scene: Option<ImpactSpec>,
}

/// The sample of [`plan`]: what [`carry`] will re-run.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The old version.
    pub from: String,
    /// Finished runs under it.
    pub runs: usize,
    /// Groups (series) among them.
    pub groups: usize,
    /// The runs to re-run, the cheapest first.
    pub checks: Vec<Check>,
}

/// What a carry did, kept as `CARRIED.json` in the new version's folder.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Carried {
    /// The old version.
    pub from: String,
    /// The new version.
    pub to: String,
    /// Files written under the new version.
    pub files: usize,
    /// Finished runs under the old version.
    pub runs: usize,
    /// Groups (series) among them.
    pub groups: usize,
    /// Groups not re-run (their bed neither cached nor the smallest).
    pub unchecked: usize,
    /// The re-runs, every one of which matched bit for bit.
    pub checks: Vec<Check>,
    /// Wall time of the re-runs (s).
    pub wall_seconds: f64,
}

/// The first difference between a stored run and its re-run.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// The scene hash.
    pub scene_hash: String,
    /// The field (`f_max_raw`, `trace.force`, …).
    pub field: String,
    /// Its stored value.
    pub stored: String,
    /// Its value now.
    pub now: String,
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "run {}: `{}` was {} and is now {}",
            self.scene_hash, self.field, self.stored, self.now
        )
    }
}

/// The group of a scene: its JSON with the intruder's speed and lateral
/// position taken out.
fn group_key(scene: &ImpactSpec) -> String {
    let mut v = serde_json::to_value(scene).expect("a scene always encodes");
    if let Some(i) = v.get_mut("intruder").and_then(Value::as_object_mut) {
        i.remove("speed");
        i.remove("lateral");
    }
    v.to_string()
}

/// Finished summaries (`<hash>.json`) under `version`, by file.
fn finished(store: &RunStore, version: &str) -> Result<Vec<RunSummary>, Error> {
    let dir = store.version_dir(version);
    let entries = std::fs::read_dir(&dir).map_err(|e| {
        invalid(
            "--from",
            format!(
                "{}: {e} (a code version with runs in the store)",
                dir.display()
            ),
        )
    })?;
    let mut names: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| is_summary(p))
        .collect();
    names.sort();
    let mut out = Vec::new();
    for p in names {
        let bytes = std::fs::read(&p).map_err(|source| Error::Io {
            path: p.display().to_string(),
            source,
        })?;
        let s: RunSummary = serde_json::from_slice(&bytes)
            .map_err(|e| Error::Input(format!("{}: {e}", p.display())))?;
        if s.incomplete.is_none() {
            out.push(s);
        }
    }
    Ok(out)
}

/// `<hash>.json` or `<hash>.incomplete.json` (not a trace, not the record).
fn is_summary(p: &Path) -> bool {
    let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
    name.is_some_and(|n| n.ends_with(".json") && !n.ends_with(".trace.json") && n != CARRIED)
}

/// The record's file name.
pub const CARRIED: &str = "CARRIED.json";

/// The sample the rule above takes from the runs of `from` (a code version
/// or its folder's name), with beds looked up in `cache`.
pub fn plan(store: &RunStore, from: &str, cache: &BedCache) -> Result<Plan, Error> {
    let runs = finished(store, from)?;
    if runs.is_empty() {
        return Err(invalid("--from", format!("no finished run under {from}")));
    }
    // The folder's name or the version itself may be given: the runs
    // name the version.
    let version = runs[0].code_version.clone();
    if let Some(other) = runs.iter().find(|r| r.code_version != version) {
        return Err(invalid(
            "--from",
            format!(
                "the folder holds runs of {version} and of {} (one version per folder)",
                other.code_version
            ),
        ));
    }
    let mut groups: BTreeMap<String, Vec<&RunSummary>> = BTreeMap::new();
    for r in &runs {
        groups.entry(group_key(&r.scene)).or_default().push(r);
    }
    // The smallest bed of each dimension, by (grains, bed key).
    let mut smallest: BTreeMap<u8, (usize, String)> = BTreeMap::new();
    for r in &runs {
        let b = &r.scene.bed;
        if b.file.is_some() {
            continue;
        }
        let key = (b.grains, r.bed_key.clone());
        let e = smallest.entry(b.dimension).or_insert_with(|| key.clone());
        if key < *e {
            *e = key;
        }
    }
    let mut fresh_done: Vec<u8> = Vec::new();
    let mut checks = Vec::new();
    for members in groups.values() {
        let cheapest = members
            .iter()
            .min_by(|a, b| {
                a.wall_seconds
                    .total_cmp(&b.wall_seconds)
                    .then_with(|| a.scene_hash.cmp(&b.scene_hash))
            })
            .expect("a group has a member");
        let dim = cheapest.scene.bed.dimension;
        let fresh = !fresh_done.contains(&dim)
            && smallest
                .get(&dim)
                .is_some_and(|(_, k)| *k == cheapest.bed_key);
        let cached = cheapest.scene.bed.file.is_some() || cache.path(&cheapest.scene.bed).exists();
        if fresh {
            fresh_done.push(dim);
        }
        if fresh || cached {
            checks.push(Check {
                scene_hash: cheapest.scene_hash.clone(),
                bodies: cheapest.bodies,
                stored_wall_seconds: cheapest.wall_seconds,
                fresh_bed: fresh,
                scene: Some(cheapest.scene.clone()),
            });
        }
    }
    checks.sort_by(|a, b| a.stored_wall_seconds.total_cmp(&b.stored_wall_seconds));
    Ok(Plan {
        from: version,
        runs: runs.len(),
        groups: groups.len(),
        checks,
    })
}

/// A summary as the JSON the comparison reads: code version and wall time
/// blanked (they are not physics).
fn physics(s: &RunSummary) -> Value {
    let mut v = serde_json::to_value(s).expect("summaries encode");
    if let Some(o) = v.as_object_mut() {
        o.insert("code_version".into(), Value::Null);
        o.insert("wall_seconds".into(), Value::Null);
    }
    v
}

/// The first field where `a` and `b` differ (`prefix.field`), with both
/// values, or `None`.
fn first_difference(prefix: &str, a: &Value, b: &Value) -> Option<(String, String, String)> {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            keys.into_iter().find_map(|k| {
                let name = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                let (u, w) = (
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                );
                first_difference(&name, u, w)
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (u, w))| first_difference(&format!("{prefix}[{i}]"), u, w)),
        _ => (text(a) != text(b)).then(|| (prefix.to_string(), short(a), short(b))),
    }
}

/// A value as JSON text: floats in shortest round-trip form, so equal text
/// is equal bits (`-0.0` and `0.0` differ, as they should here).
fn text(v: &Value) -> String {
    v.to_string()
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 80 {
        format!("{}…", s.chars().take(80).collect::<String>())
    } else {
        s
    }
}

/// How a sampled scene is re-run: on beds from the given cache, giving its
/// summary under the new version and its trace.
pub type Rerun<'a> =
    dyn Fn(&ImpactSpec, &BedCache) -> Result<(RunSummary, Trace), Error> + Sync + 'a;

/// The re-run [`carry`] uses outside tests: [`crate::run_scene`] on
/// `threads` threads, summarised under `version`.
pub fn rerun_with(
    version: &str,
    threads: usize,
) -> impl Fn(&ImpactSpec, &BedCache) -> Result<(RunSummary, Trace), Error> + Sync + '_ {
    move |spec, cache| {
        let par = dem_core::Parallelism::Threads(threads.max(1));
        let rec = crate::run::run_scene(spec, cache, par, |_| {})?;
        let s = RunSummary::of(&rec, version)
            .ok_or_else(|| Error::Run("the intruder never touched the bed".into()))?;
        Ok((s, Trace::of(&rec)))
    }
}

/// Where and how [`carry`] re-runs.
#[derive(Clone, Debug)]
pub struct Setup<'a> {
    /// The new code version (this build's, outside tests).
    pub to: &'a str,
    /// The beds of the cached checks.
    pub cache: &'a BedCache,
    /// The scratch cache of the fresh beds: emptied first, removed after.
    pub scratch: &'a Path,
    /// Re-runs at a time (≥ 1).
    pub jobs: usize,
}

/// Re-runs `plan`'s sample as `setup` says and, if every re-run matches,
/// writes the old version's files under `setup.to` in `store`. `progress`
/// is told of each re-run as it ends (done, of, the check, its seconds).
pub fn carry(
    store: &RunStore,
    plan: &Plan,
    setup: &Setup<'_>,
    rerun: &Rerun<'_>,
    progress: impl Fn(usize, usize, &Check, f64) + Sync,
) -> Result<Carried, Error> {
    let Setup {
        to,
        cache,
        scratch,
        jobs,
    } = *setup;
    if plan.from == to {
        return Err(invalid(
            "--from",
            format!("{to} is this build's version already"),
        ));
    }
    if plan.checks.is_empty() {
        return Err(invalid(
            "--from",
            "nothing could be re-run: no run's bed is in the cache",
        ));
    }
    let _ = std::fs::remove_dir_all(scratch);
    let fresh = BedCache::new(scratch);
    let started = std::time::Instant::now();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let found: Mutex<Vec<(usize, Result<(), String>)>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, plan.checks.len()) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(c) = plan.checks.get(k) else { break };
                    let t = std::time::Instant::now();
                    let outcome = check_one(
                        store,
                        &plan.from,
                        c,
                        if c.fresh_bed { &fresh } else { cache },
                        rerun,
                    );
                    let n = done.fetch_add(1, Ordering::SeqCst) + 1;
                    progress(n, plan.checks.len(), c, t.elapsed().as_secs_f64());
                    found.lock().expect("no job panics").push((k, outcome));
                }
            });
        }
    });
    let _ = std::fs::remove_dir_all(scratch);
    let mut found = found.into_inner().expect("no job panics");
    found.sort_by_key(|(k, _)| *k);
    if let Some((_, Err(why))) = found.iter().find(|(_, r)| r.is_err()) {
        return Err(Error::Run(format!("not carried: {why}")));
    }
    let files = write_all(store, &plan.from, to)?;
    let record = Carried {
        from: plan.from.clone(),
        to: to.into(),
        files,
        runs: plan.runs,
        groups: plan.groups,
        unchecked: plan.groups - plan.checks.len(),
        checks: plan.checks.clone(),
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    let json = serde_json::to_vec_pretty(&record).expect("records encode");
    crate::error::write(&store.version_dir(to).join(CARRIED), &json)?;
    Ok(record)
}

/// Re-runs one check and compares it with the stored run.
fn check_one(
    store: &RunStore,
    from: &str,
    c: &Check,
    cache: &BedCache,
    rerun: &Rerun<'_>,
) -> Result<(), String> {
    let scene = c.scene.as_ref().expect("a planned check holds its scene");
    let stored = store
        .load(scene, from)
        .ok_or_else(|| format!("run {}: no longer in the store", c.scene_hash))?;
    let (now, trace) = rerun(scene, cache).map_err(|e| format!("run {}: {e}", c.scene_hash))?;
    let differ = |field: String, stored: String, now: String| {
        Mismatch {
            scene_hash: c.scene_hash.clone(),
            field,
            stored,
            now,
        }
        .to_string()
    };
    if let Some((f, a, b)) = first_difference("", &physics(&stored), &physics(&now)) {
        return Err(differ(f, a, b));
    }
    if let Some(old) = store.load_trace(scene, from) {
        let (a, b) = (
            serde_json::to_value(&old).expect("traces encode"),
            serde_json::to_value(&trace).expect("traces encode"),
        );
        if let Some((f, x, y)) = first_difference("trace", &a, &b) {
            return Err(differ(f, x, y));
        }
    }
    Ok(())
}

/// Writes every file of `from` under `to` (summaries re-versioned), keeping
/// any already there; returns how many were written.
fn write_all(store: &RunStore, from: &str, to: &str) -> Result<usize, Error> {
    let (src, dst) = (store.version_dir(from), store.version_dir(to));
    let io = |p: &Path, source| Error::Io {
        path: p.display().to_string(),
        source,
    };
    let mut names: Vec<PathBuf> = std::fs::read_dir(&src)
        .map_err(|e| io(&src, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .filter(|p| p.file_name().is_some_and(|n| n != CARRIED))
        .collect();
    names.sort();
    let mut written = 0;
    for p in names {
        let target = dst.join(p.file_name().expect("a listed file has a name"));
        if target.exists() {
            continue;
        }
        let bytes = std::fs::read(&p).map_err(|e| io(&p, e))?;
        let bytes = if is_summary(&p) {
            let mut s: RunSummary = serde_json::from_slice(&bytes)
                .map_err(|e| Error::Input(format!("{}: {e}", p.display())))?;
            s.code_version = to.into();
            serde_json::to_vec_pretty(&s).expect("summaries encode")
        } else {
            bytes
        };
        crate::error::write(&target, &bytes)?;
        written += 1;
    }
    Ok(written)
}

/// The carry record of `version` in `store`, if its runs were carried.
pub fn carried(store: &RunStore, version: &str) -> Option<Carried> {
    let bytes = std::fs::read(store.version_dir(version).join(CARRIED)).ok()?;
    serde_json::from_slice(&bytes).ok()
}

impl Carried {
    /// The report's sentence on where the runs come from.
    pub fn sentence(&self) -> String {
        let fresh = self.checks.iter().filter(|c| c.fresh_bed).count();
        format!(
            "**Carried runs.** The runs were stored under engine `{}` (made there or carried to it; git holds each earlier record) and carried to this one by `granimpact carry` (rule in `experiment::carry`): {} re-runs under this engine, the cheapest run of {} of the store's {} series ({fresh} of them on a bed made from nothing), matched the stored runs bit for bit. The other {} series were not re-run (their beds were not in the cache) and are carried on that evidence. Record: `{CARRIED}` in the runs' folder.",
            self.from,
            self.checks.len(),
            self.checks.len(),
            self.groups,
            self.unchecked,
        )
    }
}
