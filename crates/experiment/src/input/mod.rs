//! Scene files (TOML) and what they start from.
//!
//! A scene file changes only the fields it gives: it is laid over the
//! embedded default scene ([`default_scene`], the paper's Fig. 3a at
//! `v0/v_b = 0.1`) table by table, so a file holding only
//!
//! ```toml
//! [intruder]
//! diameter = 14.0
//! ```
//!
//! is a whole scene. Two fields belong to the file, not to the scene:
//! `accuracy = "fast" | "balanced" | "precise"` sets the time step and the
//! active region ([`intruder::accuracy`]) and contradicts a `dt_fraction`
//! given beside it; `[intruder] speed_ratio = 0.1` gives the impact speed as
//! `v0/v_b` instead of `speed` (in scene units). Every error is one line,
//! `file:line: what is wrong`.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("experiment-doc-scene-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("scene.toml");
//! std::fs::write(&path, "accuracy = \"balanced\"\n[intruder]\ndiameter = 14.0\n").unwrap();
//! let scene = experiment::input::read_scene(Some(&path)).unwrap();
//! assert_eq!(scene.intruder.diameter, 14.0);
//! assert_eq!(scene.dt_fraction, 1.0 / 100.0);
//! assert_eq!(scene.bed, experiment::input::default_scene().bed);
//! std::fs::write(&path, "[intruder]\ndiamter = 14.0\n").unwrap();
//! let e = experiment::input::read_scene(Some(&path)).unwrap_err().to_string();
//! assert!(e.ends_with("scene.toml:2: unknown field `diamter`, expected one of `diameter`, `density`, `speed`, `lateral`, `gap`, `law` (did you mean `diameter`?)"), "{e}");
//! ```

pub mod errors;
#[cfg(test)]
mod fuzz;
pub mod suggest;
pub mod toml_file;

use std::path::Path;

use intruder::ImpactSpec;
use intruder::accuracy::Accuracy;

use crate::error::Error;

/// The embedded default scene: the paper's Fig. 3a (2D, D = 7, d = 1,
/// σ_g = 1, K = 785, σ_i = 4, g = 0.1, μ = 0, α = 1) at `v0/v_b = 0.1` on a
/// 10,000-disk bed.
pub fn default_scene() -> ImpactSpec {
    ImpactSpec::paper_fig3a(10_000, 0.1)
}

/// A scene as a TOML table.
pub fn scene_table(spec: &ImpactSpec) -> toml::Table {
    toml::Table::try_from(spec).expect("a scene always encodes")
}

/// Choices that make other fields of their table meaningless: when `over`
/// sets the choice (table name, key) to a new value, the fields listed are
/// dropped from `into` unless `over` gives them too, so that a file turning
/// the default law into Hertz–Mindlin, or the default bed into a file bed,
/// does not inherit the default's numbers for the options it left.
const CHOICES: [(&str, &str, &[&str]); 3] = [
    ("law", "damping", &["gamma_n", "restitution"]),
    (
        "law",
        "tangential",
        &[
            "stiffness_ratio",
            "gamma_t",
            "poisson",
            "tangential_damping",
            "convention",
        ],
    ),
    (
        "bed",
        "file",
        &["grains", "width", "depth", "sizes", "placement"],
    ),
];

/// `over` laid onto `into`: tables merge field by field, anything else
/// replaces; a changed choice (the law's `damping` or `tangential`, the
/// bed's `file`) drops the default's fields it makes meaningless.
pub fn merge(into: &mut toml::Table, over: &toml::Table) {
    merge_in("", into, over);
}

fn merge_in(table: &str, into: &mut toml::Table, over: &toml::Table) {
    for (name, key, dependents) in CHOICES {
        if name == table
            && let Some(v) = over.get(key)
            && into.get(key) != Some(v)
        {
            for d in dependents {
                if !over.contains_key(*d) {
                    into.remove(*d);
                }
            }
        }
    }
    for (k, v) in over {
        match (into.get_mut(k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge_in(k, a, b),
            _ => {
                into.insert(k.clone(), v.clone());
            }
        }
    }
}

/// The 1-based line of the first key named `name` in `text` (for errors
/// that name a field but not where it is).
fn line_of_key(text: &str, name: &str) -> Option<usize> {
    text.lines()
        .position(|raw| {
            let line = raw.split('#').next().unwrap_or("");
            line.split([',', '{']).any(|part| {
                part.split_once('=').is_some_and(|(k, _)| {
                    k.trim().trim_matches('"').rsplit('.').next() == Some(name)
                })
            })
        })
        .map(|k| k + 1)
}

/// The scene `over` describes, laid over `start`; `text` and `path` are the
/// file's, and `prefix` the table it sits under there (`""` or `"base"`),
/// for the error lines. Not validated.
pub fn scene_over(
    start: &ImpactSpec,
    over: &toml::Table,
    text: &str,
    path: &Path,
    prefix: &str,
) -> Result<ImpactSpec, Error> {
    let mut table = scene_table(start);
    merge(&mut table, over);
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| {
            let message = e.message().trim().replace('\n', " ");
            let at = toml_file::hint(&message);
            let line = message
                .split('`')
                .nth(1)
                .and_then(|name| line_of_key(text, name))
                .map(|l| format!(":{l}"))
                .unwrap_or_default();
            let table = if prefix.is_empty() {
                String::new()
            } else {
                format!(" [{prefix}]:")
            };
            Error::Input(format!("{}{line}:{table} {message}{at}", path.display()))
        })
}

/// Reads a scene file (or, with `None`, the embedded default): laid over
/// the default, the `accuracy` preset applied, every field checked, and a
/// bed file named relative to the scene file.
pub fn read_scene(path: Option<&Path>) -> Result<ImpactSpec, Error> {
    read_scene_and_preset(path).map(|(spec, _)| spec)
}

/// [`read_scene`], with the file's `accuracy` preset, so that a caller who
/// changes the impact speed can let the preset follow it
/// ([`Accuracy::follow_speed`]).
pub fn read_scene_and_preset(path: Option<&Path>) -> Result<(ImpactSpec, Option<Accuracy>), Error> {
    let Some(path) = path else {
        return Ok((default_scene(), None));
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Input(format!("{}: {e}", path.display())))?;
    let (mut spec, preset) = scene_and_preset_from_text(&text, path)?;
    if let Some(file) = &spec.bed.file
        && Path::new(file).is_relative()
    {
        let dir = path.parent().unwrap_or(Path::new("."));
        spec.bed.file = Some(dir.join(file).display().to_string());
    }
    Ok((spec, preset))
}

/// The scene of a scene file's `text` (`path` names it in errors): laid
/// over the default, the `accuracy` preset applied, every field checked.
///
/// Every error is reported at once, one line each (up to
/// [`errors::MAX_ERRORS`]; see [`errors`]).
pub fn scene_from_text(text: &str, path: &Path) -> Result<ImpactSpec, Error> {
    scene_and_preset_from_text(text, path).map(|(spec, _)| spec)
}

/// [`scene_from_text`], with the file's `accuracy` preset.
pub fn scene_and_preset_from_text(
    text: &str,
    path: &Path,
) -> Result<(ImpactSpec, Option<Accuracy>), Error> {
    let mut table: toml::Table = toml_file::parse(text, path).map_err(Error::Input)?;
    let accuracy = take_accuracy(&mut table, text, path)?;
    let speed_ratio = take_speed_ratio(&mut table, text, path)?;
    let mut lines = Vec::new();
    let spec = loop {
        match scene_over(&default_scene(), &table, text, path, "") {
            Ok(spec) => break Some(spec),
            Err(e) => {
                let line = e.to_string();
                let unknown = errors::unknown_field(&line).map(str::to_string);
                lines.push(line);
                let removed = unknown.is_some_and(|name| errors::remove_key(&mut table, &name));
                if !removed || lines.len() >= errors::MAX_ERRORS {
                    break None;
                }
            }
        }
    };
    if let Some(mut spec) = spec {
        if let Some(r) = speed_ratio {
            spec.intruder.speed = r * spec.vb();
        }
        // After the speed: a preset's active region depends on it.
        if let Some(a) = accuracy {
            a.apply(&mut spec);
        }
        let room = errors::MAX_ERRORS - lines.len();
        lines.extend(
            errors::range_error_lines(&spec, text, path, "")
                .into_iter()
                .take(room),
        );
        if lines.is_empty() {
            return Ok((spec, accuracy));
        }
    }
    Err(Error::Input(lines.join("\n")))
}

/// Takes `intruder.speed_ratio` (the impact speed as `v0/v_b`, a field of
/// the file, not of the scene) out of `table`; with `intruder.speed` also
/// given, the two contradict.
pub fn take_speed_ratio(
    table: &mut toml::Table,
    text: &str,
    path: &Path,
) -> Result<Option<f64>, Error> {
    let Some(intruder) = table.get_mut("intruder").and_then(|t| t.as_table_mut()) else {
        return Ok(None);
    };
    let Some(value) = intruder.remove("speed_ratio") else {
        return Ok(None);
    };
    let line = toml_file::locate(text, "intruder.speed_ratio").unwrap_or(1);
    let at = format!("{}:{line}", path.display());
    let r = value
        .as_float()
        .or_else(|| value.as_integer().map(|i| i as f64))
        .filter(|r| r.is_finite() && *r > 0.0)
        .ok_or_else(|| {
            Error::Input(format!(
                "{at}: invalid scene parameter `intruder.speed_ratio` = {value}: must be finite and > 0 (v0/v_b)"
            ))
        })?;
    if intruder.contains_key("speed") {
        return Err(Error::Input(format!(
            "{at}: `intruder.speed_ratio` and `intruder.speed` both set the impact speed: give one"
        )));
    }
    Ok(Some(r))
}

/// Takes the file's `accuracy` field out of `table` (it is not a scene
/// field); with `dt_fraction` also given, the two contradict.
pub fn take_accuracy(
    table: &mut toml::Table,
    text: &str,
    path: &Path,
) -> Result<Option<Accuracy>, Error> {
    let Some(value) = table.remove("accuracy") else {
        return Ok(None);
    };
    let line = toml_file::locate(text, "accuracy").unwrap_or(1);
    let at = format!("{}:{line}", path.display());
    let name = value.as_str().ok_or_else(|| {
        Error::Input(format!(
            "{at}: invalid `accuracy` = {value}: must be \"fast\", \"balanced\" or \"precise\""
        ))
    })?;
    let preset: Accuracy = name
        .parse()
        .map_err(|e| Error::Input(format!("{at}: {e}")))?;
    if table.contains_key("dt_fraction") {
        let d = toml_file::locate(text, "dt_fraction").unwrap_or(line);
        return Err(Error::Input(format!(
            "{}:{d}: `dt_fraction` and `accuracy` (line {line}) both set the time step: give one",
            path.display()
        )));
    }
    Ok(Some(preset))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<ImpactSpec, String> {
        let dir = std::env::temp_dir().join(format!("experiment-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!(
            "s{}.toml",
            crate::input::suggest::edit_distance(text, "")
        ));
        std::fs::write(&path, text).unwrap();
        read_scene(Some(&path)).map_err(|e| e.to_string())
    }

    #[test]
    fn a_scene_file_starts_from_the_default() {
        let s = read("[intruder]\nspeed = 2.0\n").unwrap();
        let mut expected = default_scene();
        expected.intruder.speed = 2.0;
        assert_eq!(s, expected);
    }

    #[test]
    fn a_changed_choice_drops_the_defaults_it_makes_meaningless() {
        // The default law is viscous (γ_n set): a restitution law must not
        // inherit γ_n; a file bed must not inherit the default's count.
        let s = read("[bed]\ndimension = 3\ndepth = 20.0\n[bed.law]\nmodulus = 1e4\nalpha = 1.5\ndamping = \"restitution\"\nrestitution = 0.5\n[intruder]\nlateral = [0.5, 0.5]\n").unwrap();
        assert_eq!(s.bed.law.gamma_n, 0.0);
        assert_eq!(s.bed.law.restitution, Some(0.5));
        let mut t = scene_table(&default_scene());
        let over: toml::Table = toml::from_str("[bed]\nfile = \"x.data\"\n").unwrap();
        merge(&mut t, &over);
        let bed = t["bed"].as_table().unwrap();
        assert!(!bed.contains_key("grains") && !bed.contains_key("width"));
        // The same value is no change: nothing is dropped.
        let mut t = scene_table(&default_scene());
        let over: toml::Table = toml::from_str("[bed.law]\ndamping = \"viscous\"\n").unwrap();
        merge(&mut t, &over);
        assert!(t["bed"]["law"].as_table().unwrap().contains_key("gamma_n"));
    }

    #[test]
    fn every_error_is_reported_at_once_one_line_each() {
        let e = read("[bed]\ngrains = 0\nwidht = 3.0\n[intruder]\nspeed = -1.0\ndiamter = 2.0\n")
            .unwrap_err();
        let lines: Vec<&str> = e.lines().collect();
        assert_eq!(lines.len(), 4, "{e}");
        assert!(
            lines[0].contains("unknown field `widht`")
                || lines[0].contains("unknown field `diamter`"),
            "{e}"
        );
        assert!(
            e.contains("(did you mean `width`?)") && e.contains("(did you mean `diameter`?)"),
            "{e}"
        );
        assert!(
            e.contains(".toml:2: invalid bed parameter `grains`") || e.contains("`bed.grains`"),
            "{e}"
        );
        assert!(
            e.contains(".toml:5: invalid scene parameter `intruder.speed`"),
            "{e}"
        );
        // One error: one line.
        assert_eq!(
            read("[intruder]\nspeed = -1.0\n")
                .unwrap_err()
                .lines()
                .count(),
            1
        );
    }

    #[test]
    fn a_refused_choice_does_not_report_its_dependents_too() {
        // Mindlin in 2D is one error; its `poisson` is not a second one
        // (that would only follow from putting `tangential` back to linear).
        let e = read("[bed.law]\nalpha = 1.5\nmu = 0.5\ntangential = \"mindlin\"\npoisson = 0.3\n")
            .unwrap_err();
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains("`bed.law.tangential`"), "{e}");
    }

    #[test]
    fn the_speed_can_be_given_as_a_ratio_of_v_b() {
        let s = read("[intruder]\nspeed_ratio = 0.3\n").unwrap();
        assert!((s.intruder.speed / s.vb() - 0.3).abs() < 1e-15);
        let e = read("[intruder]\nspeed_ratio = 0.3\nspeed = 1.0\n").unwrap_err();
        assert!(e.contains("both set the impact speed"), "{e}");
        let e = read("[intruder]\nspeed_ratio = -1\n").unwrap_err();
        assert!(
            e.contains(".toml:2: invalid scene parameter `intruder.speed_ratio`"),
            "{e}"
        );
    }

    #[test]
    fn accuracy_presets_set_the_step_and_refuse_a_second_one() {
        let s = read("accuracy = \"fast\"\n[bed]\ngrains = 10\n").unwrap();
        assert_eq!(s.dt_fraction, 1.0 / 20.0);
        let e = read("accuracy = \"exact\"\n").unwrap_err();
        assert!(e.contains(".toml:1: invalid `accuracy`"), "{e}");
        let e = read("dt_fraction = 0.01\naccuracy = \"fast\"\n").unwrap_err();
        assert!(
            e.contains(".toml:1: `dt_fraction` and `accuracy` (line 2)"),
            "{e}"
        );
    }

    #[test]
    fn a_presets_active_region_follows_the_speed_given_beside_it() {
        // The preset is applied after the speed, whatever their order in
        // the file: on only inside the measured span 0.1 ≤ v0/v_b ≤ 1.
        for (ratio, on) in [(1e-3, false), (0.1, true), (1.0, true), (3.0, false)] {
            let text = format!("accuracy = \"balanced\"\n[intruder]\nspeed_ratio = {ratio}\n");
            let s = read(&text).unwrap();
            assert_eq!(s.active_region.is_some(), on, "{ratio}");
        }
    }

    #[test]
    fn an_out_of_range_field_names_its_line() {
        let e = read("[bed]\ngrains = 10\n\n[intruder]\nspeed = -1.0\n").unwrap_err();
        assert!(
            e.contains(".toml:5: invalid scene parameter `intruder.speed`"),
            "{e}"
        );
    }
}
