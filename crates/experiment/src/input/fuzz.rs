//! Fuzzing the scene and study parsers: arbitrary text and mutations of
//! valid files (byte edits, truncations, insertions, token swaps) must give
//! a value or errors of one line each — never a panic, a hang or an unbounded
//! allocation (a study asking for 10^20 runs is refused before anything is
//! built).
//!
//! CI runs proptest's default number of cases; a long run sets
//! `PROPTEST_CASES`, e.g. `PROPTEST_CASES=1000000 cargo test --release -p
//! experiment fuzz`.

use std::path::Path;

use intruder::ImpactSpec;
use proptest::prelude::*;

use crate::study::{Scale, Study};

fn scene_text() -> String {
    toml::to_string(&super::default_scene()).expect("the default scene encodes")
}

/// A 3D scene with every law block set: Hertz, restitution dashpot, Mindlin
/// friction with a tangential dashpot, rolling resistance, and an intruder
/// law, so that mutations reach each law field.
fn law_scene_text() -> String {
    let mut spec = super::default_scene();
    spec.bed.dimension = 3;
    spec.bed.depth = spec.bed.width;
    spec.intruder.lateral = vec![0.5, 0.5];
    spec.bed.law = contact_laws::LawSpec {
        tangential_damping: Some(0.5),
        convention: Some(contact_laws::Convention::Lammps),
        rolling: Some(contact_laws::RollingResistance::new(100.0, 0.1, 0.05).unwrap()),
        ..contact_laws::LawSpec::hertz_mindlin(1.0e4, 0.5, 0.5, 0.3)
    };
    spec.intruder.law = Some(contact_laws::LawSpec {
        mu: 0.3,
        ..spec.bed.law
    });
    toml::to_string(&spec).expect("the scene encodes")
}

fn sweep_text() -> String {
    let mut s = String::from(
        "mu = [0.0, 0.5]\n\n[speed_ratio]\nfrom = 1e-3\nto = 1.0\ncount = 2\n\n[vary]\n\"bed.law.gamma_n\" = [0.5, 1.0]\n\"intruder.diameter\" = [5.0, 7.0]\n\n",
    );
    for line in scene_text().lines() {
        match line.strip_prefix('[') {
            Some(rest) => s.push_str(&format!("[base.{rest}\n")),
            None if s.contains("[base") => {
                s.push_str(line);
                s.push('\n');
            }
            None => {
                // Top-level scene keys go under [base].
                s.push_str("[base]\n");
                s.push_str(line);
                s.push('\n');
            }
        }
    }
    s
}

fn mutate(base: &str, edits: &[(f64, u8, u8)], tokens: &[(f64, usize)]) -> String {
    const TOKENS: [&str; 14] = [
        "",
        "-1",
        "0",
        "1e308",
        "-1e308",
        "nan",
        "inf",
        "1e20",
        "18446744073709551615",
        "\"x\"",
        "[]",
        "[1e9, 1e9]",
        "{}",
        "=",
    ];
    let mut v = base.as_bytes().to_vec();
    for &(at, kind, byte) in edits {
        let i = ((at * v.len() as f64) as usize).min(v.len());
        match kind {
            0 if i < v.len() => v[i] = byte,
            1 => v.insert(i, byte),
            2 if i < v.len() => {
                v.remove(i);
            }
            3 => v.truncate(i),
            _ => {}
        }
    }
    let text = String::from_utf8_lossy(&v).into_owned();
    let mut words: Vec<String> = text.split(' ').map(str::to_string).collect();
    for &(at, k) in tokens {
        let i = ((at * words.len() as f64) as usize).min(words.len().saturating_sub(1));
        if let Some(w) = words.get_mut(i) {
            *w = TOKENS[k % TOKENS.len()].to_string();
        }
    }
    words.join(" ")
}

fn check_scene(text: &str) {
    if let Err(e) = super::scene_from_text(text, Path::new("fuzz.toml")) {
        // Every error at once: at most ten lines, each naming the file.
        let msg = e.to_string();
        assert!(msg.lines().count() <= super::errors::MAX_ERRORS, "{msg}");
        assert!(msg.lines().all(|l| l.starts_with("fuzz.toml")), "{msg}");
    }
}

fn parse_sweep(text: &str) -> Result<Vec<ImpactSpec>, String> {
    Study::from_text(text, Path::new("sweep.toml"), Scale::Full)
        .map(|s| s.scenes().cloned().collect())
        .map_err(|e| e.to_string())
}

fn check_sweep(text: &str) {
    match parse_sweep(text) {
        Ok(scenes) => assert!(scenes.len() <= 100_000),
        Err(msg) => assert!(!msg.contains('\n'), "{msg}"),
    }
}

proptest! {
    #[test]
    fn scene_parser_survives_arbitrary_text(text in ".{0,400}") {
        check_scene(&text);
    }

    #[test]
    fn scene_parser_survives_mutations(
        edits in prop::collection::vec((0.0..1.0f64, 0..5u8, any::<u8>()), 0..6),
        tokens in prop::collection::vec((0.0..1.0f64, 0..14usize), 0..6),
    ) {
        check_scene(&mutate(&scene_text(), &edits, &tokens));
    }

    #[test]
    fn law_fields_survive_mutations(
        edits in prop::collection::vec((0.0..1.0f64, 0..5u8, any::<u8>()), 0..6),
        tokens in prop::collection::vec((0.0..1.0f64, 0..14usize), 0..6),
    ) {
        check_scene(&mutate(&law_scene_text(), &edits, &tokens));
    }

    #[test]
    fn sweep_parser_survives_arbitrary_text(text in ".{0,400}") {
        check_sweep(&text);
    }

    #[test]
    fn sweep_parser_survives_mutations(
        edits in prop::collection::vec((0.0..1.0f64, 0..5u8, any::<u8>()), 0..6),
        tokens in prop::collection::vec((0.0..1.0f64, 0..14usize), 0..6),
    ) {
        check_sweep(&mutate(&sweep_text(), &edits, &tokens));
    }
}

#[test]
fn the_unmutated_files_parse() {
    check_scene(&scene_text());
    super::scene_from_text(&law_scene_text(), Path::new("laws.toml")).unwrap();
    let scenes = parse_sweep(&sweep_text()).unwrap();
    // 2 speeds × 2 μ × 2 γ_n × 2 D.
    assert_eq!(scenes.len(), 16);
}

#[test]
fn a_sweep_of_too_many_runs_is_refused_before_it_is_built() {
    let text = format!(
        "[speed_ratio]\nfrom = 1e-3\nto = 1.0\ncount = 10000\n\n[vary]\n\"intruder.gap\" = [{}]\n\"intruder.density\" = [{}]\n",
        vec!["0.01"; 100].join(", "),
        vec!["4.0"; 100].join(", ")
    );
    let e = parse_sweep(&text).unwrap_err();
    assert!(e.contains("100000000 runs") && e.contains("at most"), "{e}");
}
