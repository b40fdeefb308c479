//! Study files: what they expand to, and the one-line errors they give.

use std::path::Path;

use experiment::study::{Scale, Study};

fn study(text: &str) -> Result<Study, String> {
    Study::from_text(text, Path::new("s.toml"), Scale::Full).map_err(|e| e.to_string())
}

#[test]
fn a_study_expands_series_by_speed_by_position() {
    let s = study(super::SMALL_STUDY).unwrap();
    assert_eq!(s.series.len(), 2);
    assert_eq!(s.series[0].label, "base");
    assert_eq!(s.series[1].label, "bed.law.mu=0.5");
    let sc = &s.series[1].scenes;
    assert_eq!(sc.len(), 6);
    // Speed outer, position inner.
    let v: Vec<f64> = sc.iter().map(|x| x.intruder.speed / x.vb()).collect();
    assert_eq!(v[0], v[1]);
    assert!(v[2] > v[1]);
    assert_eq!(sc[0].intruder.lateral, vec![0.3]);
    assert_eq!(sc[1].intruder.lateral, vec![0.7]);
    assert!((v[0] - 0.05).abs() < 1e-15 && (v[5] - 0.2).abs() < 1e-15);
    assert!(
        sc.iter()
            .all(|x| x.bed.grains == 300 && x.bed.law.mu == 0.5)
    );
    // The default figures: force, time, running exponent.
    assert_eq!(s.figures.len(), 3);
}

#[test]
fn a_scene_files_preset_decides_the_active_region_at_each_runs_speed() {
    // The scene file's speed (0.5 v_b) would switch the region on; each run
    // decides again at its own speed: off on the plateau, on at 0.5.
    let dir = std::env::temp_dir().join(format!("preset-study-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("scene.toml"),
        "accuracy = \"fast\"\n[intruder]\nspeed_ratio = 0.5\n",
    )
    .unwrap();
    let text = "scene = \"scene.toml\"\n[speed_ratio]\nlist = [0.001, 0.5]\n\n[[series]]\nlabel = \"preset\"\n\n[[series]]\nlabel = \"own region\"\nscene.active_region = 0.001\n";
    let s = Study::from_text(text, &dir.join("s.toml"), Scale::Full).unwrap();
    let regions = |k: usize| -> Vec<Option<f64>> {
        s.series[k].scenes.iter().map(|x| x.active_region).collect()
    };
    assert_eq!(regions(0), vec![None, Some(1e-2)]);
    // A series that sets the region itself keeps it at every speed.
    assert_eq!(regions(1), vec![Some(1e-3), Some(1e-3)]);
    assert!(
        s.series[0]
            .scenes
            .iter()
            .all(|x| x.dt_fraction == 1.0 / 20.0)
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn explicit_series_and_a_quick_variant() {
    let text = r#"
[speed_ratio]
list = [0.1, 1.0]
[[series]]
label = "D = 5"
scene.intruder.diameter = 5.0
[[series]]
label = "D = 7"
scene.intruder.diameter = 7.0
speed_ratio = { list = [0.5] }
[quick]
base.bed.grains = 400
"#;
    let s = study(text).unwrap();
    assert_eq!(s.series[0].scenes.len(), 2);
    assert_eq!(s.series[1].scenes.len(), 1);
    assert_eq!(s.series[1].scenes[0].intruder.diameter, 7.0);
    assert_eq!(s.series[0].scenes[0].bed.grains, 10_000);
    let q = Study::from_text(text, Path::new("s.toml"), Scale::Quick).unwrap();
    assert_eq!(q.series[0].scenes[0].bed.grains, 400);
}

#[test]
fn bad_study_fields_are_named_in_one_line() {
    for (text, want) in [
        (
            "[speed_ratio]\nfrom = 0.1\nto = 1.0\ncount = 0\n",
            "`speed_ratio.count`",
        ),
        (
            "[speed_ratio]\nfrom = -0.1\nto = 1.0\ncount = 3\n",
            "`speed_ratio.from`",
        ),
        (
            "[speed_ratio]\nfrom = 0.1\n",
            "give `from`, `to` and `count`",
        ),
        (
            "[vary]\n\"intruder.diamter\" = [5.0]\n",
            "did you mean `diameter`",
        ),
        (
            "[base.intruder]\ndiamter = 5.0\n",
            "s.toml:2: [base]: unknown field `diamter`",
        ),
        (
            "[base.intruder]\ndiameter = -5.0\n",
            "s.toml:2: invalid scene parameter `intruder.diameter`",
        ),
        ("positions = [2.0]\n", "`intruder.lateral`"),
        ("spead_ratio = 1\n", "unknown field `spead_ratio`"),
    ] {
        let e = study(text).unwrap_err();
        assert!(e.contains(want), "{text:?}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

#[test]
fn a_study_of_too_many_runs_is_refused_before_it_is_built() {
    let text = format!(
        "[speed_ratio]\nfrom = 1e-3\nto = 1.0\ncount = 10000\n\n[vary]\n\"intruder.gap\" = [{}]\n\"intruder.density\" = [{}]\n",
        vec!["0.01"; 100].join(", "),
        vec!["4.0"; 100].join(", ")
    );
    let e = study(&text).unwrap_err();
    assert!(e.contains("100000000 runs") && e.contains("at most"), "{e}");
}

/// The paper's study files all read, at both scales, into valid scenes.
#[test]
fn the_papers_study_files_read() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|x| x == "toml") {
            for scale in [Scale::Full, Scale::Quick] {
                let s = Study::read(&path, scale).unwrap_or_else(|e| panic!("{e}"));
                assert!(!s.is_empty(), "{}", path.display());
                assert!(s.scenes().all(|x| x.validate().is_ok()));
            }
            n += 1;
        }
    }
    assert!(n >= 9, "{n} study files");
}
