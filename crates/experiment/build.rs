//! The code version of the physics, `GRANIMPACT_ENGINE`: the crate version
//! and FNV-1a-64 over the paths and bytes of every source file that can
//! change a stored run's numbers (the engine crates' `src/` folders, the
//! dimensionless groups, this crate's runner and run summary, and
//! `Cargo.lock`). A change to tests, the CLI, the fits, the charts or the
//! report keeps the version, so finished runs stay reusable; a change to the
//! engine, committed or not, gives a new one, and so does a build for
//! another target CPU. No git is needed, so a source tarball gets the same
//! version as its checkout.

use std::path::{Path, PathBuf};

/// The sources that make a run's physics, relative to the workspace root.
const ENGINE: [&str; 8] = [
    "crates/contact-laws/src",
    "crates/dem-core/src",
    "crates/bed-prep/src",
    "crates/intruder/src",
    "crates/scaling-fit/src/groups.rs",
    "crates/experiment/src/run.rs",
    "crates/experiment/src/store.rs",
    "Cargo.lock",
];

fn fnv(hash: &mut u64, bytes: &[u8]) {
    for &b in bytes {
        *hash ^= u64::from(b);
        *hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
}

fn files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(path)
            .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        entries.sort();
        for e in entries {
            files(&e, out);
        }
    } else if path.is_file() {
        out.push(path.to_path_buf());
    }
}

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let root = manifest
        .parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| manifest.clone());
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    let mut seen = 0;
    for part in ENGINE {
        let path = root.join(part);
        println!("cargo:rerun-if-changed={}", path.display());
        let mut list = Vec::new();
        files(&path, &mut list);
        for f in list {
            let rel = f.strip_prefix(&root).unwrap_or(&f);
            fnv(&mut hash, rel.to_string_lossy().as_bytes());
            fnv(&mut hash, &std::fs::read(&f).unwrap_or_default());
            seen += 1;
        }
    }
    // Code generation can change the bits: built with `-C
    // target-cpu=x86-64-v3`, scene (c) gave an F_max 5e-15 away from the
    // default build's. A build given a target CPU or features therefore
    // hashes its target features too, so that its runs are stored apart
    // from the default build's; a default build keeps its version.
    println!("cargo:rerun-if-env-changed=CARGO_ENCODED_RUSTFLAGS");
    let flags = std::env::var("CARGO_ENCODED_RUSTFLAGS").unwrap_or_default();
    if flags.contains("target-cpu") || flags.contains("target-feature") {
        let features = std::env::var("CARGO_CFG_TARGET_FEATURE").unwrap_or_default();
        fnv(&mut hash, features.as_bytes());
    }
    let version = env!("CARGO_PKG_VERSION");
    // Outside the workspace (a published crate) only this crate's runner is
    // there to hash: the version says so.
    let tag = if seen > 2 { "engine" } else { "crate" };
    println!(
        "cargo:rustc-env=GRANIMPACT_ENGINE={version}+{tag}:{:012x}",
        hash >> 16
    );
}
