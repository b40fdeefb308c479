//! Reading TOML scene and study files with errors a person can act on: one
//! line, `file:line: what is wrong`, with a "did you mean" hint for a
//! mistyped field and the line of a field whose value is out of range.

use std::path::Path;

use serde::de::DeserializeOwned;

/// 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    text.as_bytes()[..at.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Names between backticks in `s`, in order.
fn quoted(s: &str) -> Vec<&str> {
    s.split('`').skip(1).step_by(2).collect()
}

/// A hint for serde's "unknown field `x`, expected one of `a`, `b`" (and
/// "unknown variant"): the nearest expected name, if it is close.
pub fn hint(message: &str) -> String {
    if !(message.starts_with("unknown field") || message.starts_with("unknown variant")) {
        return String::new();
    }
    let names = quoted(message);
    let Some((wrong, expected)) = names.split_first() else {
        return String::new();
    };
    super::suggest::nearest(wrong, expected)
        .map(|n| format!(" (did you mean `{n}`?)"))
        .unwrap_or_default()
}

/// Parses `text` (the contents of `path`) as TOML into `T`.
pub fn parse<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, String> {
    toml::from_str(text).map_err(|e| {
        let message = e.message().trim().replace('\n', " ");
        let at = e
            .span()
            .map(|s| format!(":{}", line_of(text, s.start)))
            .unwrap_or_default();
        format!("{}{at}: {message}{}", path.display(), hint(&message))
    })
}

/// The line where the dotted `field` (e.g. `bed.law.modulus`) is set in a
/// TOML `text`, whether as `[bed.law]` + `modulus = …`, as a dotted key, or
/// inline; `None` if the file leaves it at its default.
pub fn locate(text: &str, field: &str) -> Option<usize> {
    let mut table = String::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if let Some(h) = line.strip_prefix('[') {
            table = h
                .trim_start_matches('[')
                .trim_end_matches(']')
                .trim()
                .replace(['"', ' '], "");
            continue;
        }
        let Some((key, _)) = line.split_once('=') else {
            continue;
        };
        let key = key.trim().replace(['"', ' '], "");
        let full = if table.is_empty() {
            key
        } else {
            format!("{table}.{key}")
        };
        // The field itself, or a table value that holds it
        // (`law = { modulus = … }`).
        if full == field || field.starts_with(&format!("{full}.")) {
            return Some(k + 1);
        }
    }
    None
}

/// `path:line: message` for an error about `field`, or `path: message`
/// when the field is not in the file.
pub fn at_field(text: &str, path: &Path, field: &str, message: &str) -> String {
    match locate(text, field) {
        Some(line) => format!("{}:{line}: {message}", path.display()),
        // A required field left out: the message already says so.
        None if message.contains("= (missing)") => format!("{}: {message}", path.display()),
        None => format!(
            "{}: {message} (not set in the file: the default)",
            path.display()
        ),
    }
}

/// `path:line: message` for a scene's validation error `e`; `prefix` is
/// the table the scene sits under in the file (`""` for a scene file,
/// `"base"` in a study file).
pub fn scene_error(text: &str, path: &Path, prefix: &str, e: &intruder::ImpactError) -> String {
    match e {
        intruder::ImpactError::InvalidParameter { field, .. } => {
            let full = if prefix.is_empty() {
                field.clone()
            } else {
                format!("{prefix}.{field}")
            };
            at_field(text, path, &full, &e.to_string())
        }
        other => format!("{}: {other}", path.display()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "dt_fraction = 0.02\n\n[bed]\ngrains = 10\n\n[bed.law]\nmodulus = 785.0 # K\n\n[intruder]\nlaw = { modulus = 1.0 }\nspeed = 2.0\n";

    #[test]
    fn finds_fields_in_tables_and_inline() {
        assert_eq!(locate(SCENE, "dt_fraction"), Some(1));
        assert_eq!(locate(SCENE, "bed.grains"), Some(4));
        assert_eq!(locate(SCENE, "bed.law.modulus"), Some(7));
        assert_eq!(locate(SCENE, "intruder.law.modulus"), Some(10));
        assert_eq!(locate(SCENE, "intruder.speed"), Some(11));
        assert_eq!(locate(SCENE, "bed.gravity"), None);
    }

    #[test]
    fn unknown_fields_get_a_hint_and_a_line() {
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct T {
            diameter: f64,
            density: f64,
        }
        let e = parse::<T>("density = 1.0\ndiamter = 2.0\n", Path::new("x.toml")).unwrap_err();
        assert!(e.starts_with("x.toml:2: unknown field `diamter`"), "{e}");
        assert!(e.ends_with("(did you mean `diameter`?)"), "{e}");
        assert!(!e.contains('\n'));
    }
}
