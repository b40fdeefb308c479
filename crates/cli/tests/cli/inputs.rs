//! Bad input, and scene files choosing each law.

use crate::*;

#[test]
fn bad_input_gives_one_clear_line_and_a_failure_code() {
    let out = bin()
        .args(["impact", "--speed-ratio", "-1"])
        .output()
        .unwrap();
    // (clap accepts the negative number; the range check rejects it.)
    assert!(!out.status.success());
    let t = text(&out);
    assert!(t.contains("--speed-ratio") && t.contains("> 0"), "{t}");
    assert_eq!(t.trim().lines().count(), 1, "{t}");

    let out = bin()
        .args(["impact", "--accuracy", "exact"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let t = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        t.contains("--accuracy") && t.contains("fast, balanced or precise"),
        "{t}"
    );

    let dir = tmp("bad");
    let path = dir.join("bad.toml");
    let good = String::from_utf8(
        bin()
            .args(["scene", "--print-default"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    std::fs::write(&path, good.replace("gap = 0.01", "gapp = 0.01")).unwrap();
    let out = bin()
        .args(["impact", "--scene", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(text(&out).contains("gapp"), "{}", text(&out));
    assert!(
        text(&out).contains("(did you mean `gap`?)"),
        "{}",
        text(&out)
    );
    // Each range rule: one line naming the field, its value and range, at
    // the TOML line that sets it.
    let cases = [
        ("grains = 10000", "grains = 0", "bed.grains"),
        ("width = 114.0", "width = -1.0", "bed.width"),
        ("gravity = 0.1", "gravity = 0.0", "bed.gravity"),
        ("density = 1.0", "density = -1.0", "bed.density"),
        ("modulus = 785.0", "modulus = 0.0", "bed.law.modulus"),
        ("alpha = 1.0", "alpha = -1.0", "bed.law.alpha"),
        ("mu = 0.0", "mu = -0.5", "bed.law.mu"),
        ("ratio = 1.4", "ratio = 0.5", "bed.sizes.ratio"),
        (
            "kinetic_threshold = 0.00000001",
            "kinetic_threshold = 0.0",
            "bed.protocol.kinetic_threshold",
        ),
        ("density = 4.0", "density = 0.0", "intruder.density"),
        ("gap = 0.01", "gap = -1.0", "intruder.gap"),
        (
            "dt_fraction = 0.02\nmax",
            "dt_fraction = 0.5\nmax",
            "dt_fraction",
        ),
        ("max_overlap = 1.0", "max_overlap = 3.0", "max_overlap"),
        ("skin = 0.3", "skin = 0.0", "skin"),
        ("hold_factor = 2.0", "hold_factor = 0.0", "stop.hold_factor"),
    ];
    for (from, to, field) in cases {
        assert!(good.contains(from), "{from}");
        let bad = good.replacen(from, to, 1);
        let line = bad[..bad.find(to).unwrap()].matches('\n').count() + 1;
        std::fs::write(&path, &bad).unwrap();
        let out = bin()
            .args(["impact", "--scene", path.to_str().unwrap()])
            .output()
            .unwrap();
        let t = text(&out);
        assert!(!out.status.success(), "{field}: {t}");
        assert_eq!(t.trim().lines().count(), 1, "{t}");
        assert!(t.contains(&format!("`{field}`")), "{field}: {t}");
        assert!(
            t.contains(&format!("bad.toml:{line}:")),
            "{field} at line {line}: {t}"
        );
        assert!(t.contains("must be"), "{t}");
    }
    // A tiling that cannot divide the bed (10,000 disks into 3 copies).
    std::fs::write(
        &path,
        good.replacen(
            "kinetic_threshold = 0.00000001",
            "kinetic_threshold = 0.00000001\ntile = 3",
            1,
        ),
    )
    .unwrap();
    let out = bin()
        .args(["impact", "--scene", path.to_str().unwrap()])
        .output()
        .unwrap();
    let t = text(&out);
    assert!(!out.status.success(), "{t}");
    assert_eq!(t.trim().lines().count(), 1, "{t}");
    assert!(
        t.contains("`bed.protocol.tile`")
            && t.contains("divide `grains`")
            && t.contains("bad.toml:"),
        "{t}"
    );
    std::fs::write(&path, good.replace("diameter = 7.0", "diameter = -7.0")).unwrap();
    let out = bin()
        .args(["impact", "--scene", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(text(&out).contains("intruder.diameter"), "{}", text(&out));
    let out = bin()
        .args(["sweep", path.to_str().unwrap(), "--shard", "3/2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_scene_file_chooses_each_law() {
    // A small 3D bed under the law LAMMPS/LIGGGHTS/EDEM users run —
    // Hertz, restitution dashpot, Mindlin friction — with rolling
    // resistance, chosen in the scene file alone; and a 2D scene with the
    // LAMMPS-Hertz dashpot refused for α = 1 with the field named.
    let dir = tmp("laws");
    let printed = String::from_utf8(
        bin()
            .args(["scene", "--print-default"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    // The printed scene names the choices and their alternatives.
    for s in [
        "damping = \"viscous\"",
        "\"hertz-viscous\"",
        "\"restitution\"",
        "tangential = \"linear\"",
        "\"mindlin\"",
        "[bed.law.rolling]",
    ] {
        assert!(printed.contains(s), "print-default lacks {s}");
    }
    let mut scene: toml::Table = toml::from_str(&printed).unwrap();
    let bed = scene["bed"].as_table_mut().unwrap();
    for (k, v) in [
        ("dimension", toml::Value::from(3)),
        ("grains", 500.into()),
        ("width", 8.0.into()),
        ("depth", 8.0.into()),
        ("gravity", 1.0.into()),
    ] {
        bed.insert(k.into(), v);
    }
    let law: toml::Table = toml::from_str(
        "modulus = 1.0e4\nalpha = 1.5\ndamping = \"restitution\"\nrestitution = 0.5\nmu = 0.5\n\
         tangential = \"mindlin\"\npoisson = 0.3\ntangential_damping = 0.5\n\
         [rolling]\nstiffness = 100.0\ndamping = 0.1\nmu = 0.05\n",
    )
    .unwrap();
    bed.insert("law".into(), law.into());
    let intruder = scene["intruder"].as_table_mut().unwrap();
    intruder.insert("diameter".into(), 3.0.into());
    intruder.insert("speed".into(), 10.0.into());
    intruder.insert(
        "lateral".into(),
        toml::Value::Array(vec![0.5.into(), 0.5.into()]),
    );
    let path = dir.join("hertz_mindlin.toml");
    std::fs::write(&path, toml::to_string(&scene).unwrap()).unwrap();
    let out = bin()
        .args([
            "impact",
            "--scene",
            path.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/summary.json")).unwrap()).unwrap();
    let law = &summary["scene"]["bed"]["law"];
    assert_eq!(law["damping"], "restitution");
    assert_eq!(law["tangential"], "mindlin");
    assert_eq!(law["rolling"]["mu"], 0.05);
    assert!(summary["f_max_raw"].as_f64().unwrap() > 0.0);

    let bad = |edits: &[(&str, &str)]| {
        let p = dir.join("bad.toml");
        let mut t = printed.clone();
        for (from, to) in edits {
            assert!(t.contains(from), "{from}");
            t = t.replacen(from, to, 1);
        }
        std::fs::write(&p, t).unwrap();
        let out = bin()
            .args(["impact", "--scene", p.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(!out.status.success());
        let t = text(&out);
        assert_eq!(t.trim().lines().count(), 1, "{t}");
        t
    };
    let t = bad(&[("damping = \"viscous\"", "damping = \"hertz-viscous\"")]);
    assert!(t.contains("`bed.law.alpha`") && t.contains("1.5"), "{t}");
    let t = bad(&[("damping = \"viscous\"", "damping = \"restitution\"")]);
    assert!(
        t.contains("`bed.law.restitution`") && t.contains("(missing)"),
        "{t}"
    );
    let t = bad(&[("damping = \"viscous\"", "damping = \"tsuji\"")]);
    assert!(
        t.contains("unknown variant `tsuji`") && t.contains("`restitution`"),
        "{t}"
    );
    // A field of another choice is refused, not ignored.
    let t = bad(&[("mu = 0.0", "mu = 0.5\npoisson = 0.3")]);
    assert!(t.contains("`bed.law.poisson`"), "{t}");
    // Mindlin friction needs a sphere contact: refused in a 2D scene.
    let t = bad(&[
        ("alpha = 1.0", "alpha = 1.5"),
        ("mu = 0.0", "mu = 0.5"),
        (
            "tangential = \"linear\"",
            "tangential = \"mindlin\"\npoisson = 0.3",
        ),
    ]);
    assert!(
        t.contains("`bed.law.tangential`") && t.contains("dimension 3"),
        "{t}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// A field that does not apply is refused, not ignored.
#[test]
fn a_scene_file_changes_only_what_it_gives() {
    // (A partial scene read in full: `experiment::input`'s tests.)
    let dir = tmp("partial");
    let depth = dir.join("depth.toml");
    std::fs::write(&depth, "[bed]\ndepth = 20.0\n").unwrap();
    let out = bin()
        .args(["impact", "--scene", depth.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let t = text(&out);
    assert!(
        t.contains("`bed.depth`") && t.contains("absent in 2D"),
        "{t}"
    );
    assert!(t.contains("depth.toml:2:"), "{t}");
    assert_eq!(t.trim().lines().count(), 1, "{t}");
    // Every error at once, one line each.
    let two = dir.join("two.toml");
    std::fs::write(
        &two,
        "[bed]\ndepth = 20.0\n[intruder]\nspeed = -1.0\ndiamter = 3.0\n",
    )
    .unwrap();
    let out = bin()
        .args(["impact", "--scene", two.to_str().unwrap()])
        .output()
        .unwrap();
    let t = text(&out);
    assert_eq!(t.trim().lines().count(), 3, "{t}");
    assert!(t.lines().all(|l| l.starts_with("granimpact: ")), "{t}");
    assert!(
        t.contains("did you mean `diameter`")
            && t.contains("`intruder.speed`")
            && t.contains("`bed.depth`"),
        "{t}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn carry_from_a_version_with_no_runs_is_one_line_naming_the_field() {
    let dir = tmp("carry-bad");
    let store = dir.join("runs");
    let out = bin()
        .args(["carry", "--from", "no-such-version", "--store"])
        .arg(&store)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let t = text(&out);
    assert!(t.contains("invalid `--from`"), "{t}");
    assert_eq!(t.trim().lines().count(), 1, "{t}");
    let out = bin()
        .args(["carry", "--from", "x", "--jobs", "0", "--store"])
        .arg(&store)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(text(&out).contains("--jobs"), "{}", text(&out));
}
