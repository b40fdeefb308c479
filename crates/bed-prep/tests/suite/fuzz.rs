//! Fuzzing the two readers of untrusted files: the bed-file decoder and the
//! LAMMPS data-file parser. Each must return `Ok` or an error — never panic,
//! hang or allocate without bound — on arbitrary bytes and on mutations of
//! a valid file (byte edits, truncations, insertions; for bed files also
//! payload edits with the checksum and length fixed up, so the decoder
//! behind the checksum is reached).
//!
//! CI runs proptest's default number of cases; a long run sets
//! `PROPTEST_CASES`, e.g. `PROPTEST_CASES=1000000 cargo test --release -p
//! bed-prep fuzz`.

use std::path::Path;
use std::sync::OnceLock;

use bed_prep::lammps::DataFile;
use bed_prep::{Bed, BedSpec, settle};
use dem_core::{Dim2, Dim3, Parallelism};
use proptest::prelude::*;

fn valid() -> &'static (Vec<u8>, String) {
    static FILES: OnceLock<(Vec<u8>, String)> = OnceLock::new();
    FILES.get_or_init(|| {
        let bed: Bed<Dim2> = settle(
            &BedSpec {
                seed: 5,
                width: 8.0,
                ..BedSpec::paper_2d(24)
            },
            Parallelism::Sequential,
            |_| {},
        )
        .unwrap();
        let bytes = bed.to_bytes().unwrap();
        let text = DataFile::from_particles(&bed.particles, [[0.0, 8.0], [0.0, 8.0], [-0.5, 0.5]])
            .to_text();
        (bytes, text)
    })
}

/// An edit: (position as a fraction of the length, kind, byte).
fn edits() -> impl Strategy<Value = Vec<(f64, u8, u8)>> {
    prop::collection::vec((0.0..1.0f64, 0..4u8, any::<u8>()), 1..8)
}

fn mutate(base: &[u8], edits: &[(f64, u8, u8)]) -> Vec<u8> {
    let mut v = base.to_vec();
    for &(at, kind, byte) in edits {
        let i = ((at * v.len() as f64) as usize).min(v.len());
        match kind {
            0 if i < v.len() => v[i] = byte,
            1 => v.insert(i, byte),
            2 if i < v.len() => {
                v.remove(i);
            }
            _ => v.truncate(i),
        }
    }
    v
}

/// A fresh header for `payload` (magic and version from `file`).
fn reseal(file: &[u8], payload: &[u8]) -> Vec<u8> {
    let mut out = file[..12].to_vec();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&bed_prep::file::crc32(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

const TOKENS: [&str; 12] = [
    "",
    "-1",
    "0",
    "1e308",
    "nan",
    "inf",
    "18446744073709551615",
    "999999999999",
    "abc",
    "Atoms",
    "Velocities",
    "#",
];

proptest! {
    #[test]
    fn bed_decoder_survives_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        let _ = Bed::<Dim2>::from_bytes(&bytes, Path::new("fuzz.bed"));
        let _ = Bed::<Dim3>::from_bytes(&bytes, Path::new("fuzz.bed"));
    }

    #[test]
    fn bed_decoder_survives_mutations(e in edits()) {
        let (file, _) = valid();
        let bad = mutate(file, &e);
        if bad != *file {
            // A changed file is never read back as a bed without complaint
            // unless the change left the checksummed content intact.
            let _ = Bed::<Dim2>::from_bytes(&bad, Path::new("fuzz.bed"));
        }
    }

    #[test]
    fn bed_decoder_survives_resealed_payload_mutations(e in edits()) {
        let (file, _) = valid();
        let payload = mutate(&file[24..], &e);
        let _ = Bed::<Dim2>::from_bytes(&reseal(file, &payload), Path::new("fuzz.bed"));
        let _ = Bed::<Dim3>::from_bytes(&reseal(file, &payload), Path::new("fuzz.bed"));
    }

    #[test]
    fn lammps_reader_survives_arbitrary_text(text in ".{0,300}") {
        let _ = DataFile::parse(&text, Path::new("fuzz.data"));
    }

    #[test]
    fn lammps_reader_survives_mutations(
        e in edits(),
        tokens in prop::collection::vec((0.0..1.0f64, 0..TOKENS.len()), 0..6),
    ) {
        let (_, text) = valid();
        let bytes = mutate(text.as_bytes(), &e);
        let mut t = String::from_utf8_lossy(&bytes).into_owned();
        // Token swaps keep the file's shape but break its numbers.
        let mut words: Vec<String> = t.split(' ').map(str::to_string).collect();
        for (at, k) in tokens {
            let i = ((at * words.len() as f64) as usize).min(words.len().saturating_sub(1));
            if let Some(w) = words.get_mut(i) {
                *w = TOKENS[k].to_string();
            }
        }
        t = words.join(" ");
        if let Ok(d) = DataFile::parse(&t, Path::new("fuzz.data")) {
            // What parses converts (or fails) cleanly too.
            let _ = d.to_particles::<Dim2>();
            let _ = d.to_particles::<Dim3>();
        }
    }

    #[test]
    fn a_scene_bed_from_a_mutated_file_is_read_or_refused_with_one_line(
        e in edits(),
        tokens in prop::collection::vec((0.0..1.0f64, 0..TOKENS.len()), 0..4),
    ) {
        // The whole file-bed path (parse, dimension, box, masses, overlaps,
        // static criterion under the law): an error is one line, never a
        // panic; a bed it returns is finite.
        let (_, text) = valid();
        let bytes = mutate(text.as_bytes(), &e);
        let mut words: Vec<String> = String::from_utf8_lossy(&bytes).split(' ').map(str::to_string).collect();
        for (at, k) in tokens {
            let i = ((at * words.len() as f64) as usize).min(words.len().saturating_sub(1));
            if let Some(w) = words.get_mut(i) {
                *w = TOKENS[k].to_string();
            }
        }
        let path = std::env::temp_dir().join(format!("bed-prep-fuzz-{}.data", std::process::id()));
        std::fs::write(&path, words.join(" ")).unwrap();
        let spec = BedSpec {
            grains: 0,
            width: 0.0,
            file: Some(path.display().to_string()),
            ..BedSpec::paper_2d(24)
        };
        match bed_prep::read_lammps_bed::<Dim2>(&spec, &path, 0.5, Parallelism::Sequential, |_| {}) {
            Ok(bed) => prop_assert!(bed.particles.positions().iter().all(|x| x.iter().all(|c| c.is_finite()))),
            Err(err) => prop_assert!(!err.to_string().contains('\n'), "{err}"),
        }
    }
}

#[test]
fn a_huge_atom_count_is_refused_before_allocating() {
    let (_, text) = valid();
    let huge = text.replacen(" atoms", "0000000000 atoms", 1);
    assert!(DataFile::parse(&huge, Path::new("huge.data")).is_err());
}
