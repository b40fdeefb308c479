//! Every error of a scene file at once (up to [`MAX_ERRORS`]), one line
//! each, so that a user fixes a file in one round.
//!
//! Errors are found one after another: an unknown field is taken out of the
//! file and the file read again; a field out of its range is put back to the
//! default scene's value and the scene checked again. A field the default
//! does not have (or whose default is refused too) ends the search, as the
//! errors after it may only follow from it.

use std::path::Path;

use intruder::{ImpactError, ImpactSpec};

use super::{default_scene, toml_file};

/// The most errors one file reports.
pub const MAX_ERRORS: usize = 10;

/// The name between the first pair of backticks of a serde message.
fn quoted_name(message: &str) -> Option<&str> {
    message.split('`').nth(1)
}

/// Takes the first key called `name` out of `table` (at any depth); whether
/// one was there.
pub fn remove_key(table: &mut toml::Table, name: &str) -> bool {
    if table.remove(name).is_some() {
        return true;
    }
    table.iter_mut().any(|(_, v)| match v {
        toml::Value::Table(t) => remove_key(t, name),
        toml::Value::Array(a) => a.iter_mut().any(|x| match x {
            toml::Value::Table(t) => remove_key(t, name),
            _ => false,
        }),
        _ => false,
    })
}

/// The unknown field a deserialisation error names, if that is the error.
pub fn unknown_field(message: &str) -> Option<&str> {
    message
        .contains("unknown field")
        .then(|| quoted_name(message))
        .flatten()
}

/// The value at dotted `path` of a JSON scene.
fn at<'a>(v: &'a serde_json::Value, path: &str) -> Option<&'a serde_json::Value> {
    path.split('.').try_fold(v, |v, k| v.get(k))
}

/// Every range error of `spec`, up to [`MAX_ERRORS`] (see the module docs).
pub fn range_errors(spec: &ImpactSpec) -> Vec<ImpactError> {
    let default = serde_json::to_value(default_scene()).expect("a scene always encodes");
    let mut json = serde_json::to_value(spec).expect("a scene always encodes");
    let mut out = Vec::new();
    while out.len() < MAX_ERRORS {
        let Ok(s) = serde_json::from_value::<ImpactSpec>(json.clone()) else {
            break;
        };
        let e = match s.validate() {
            Ok(()) => break,
            Err(e) => e,
        };
        let field = match &e {
            ImpactError::InvalidParameter { field, .. } => Some(field.clone()),
            _ => None,
        };
        out.push(e);
        let Some(field) = field else { break };
        let (Some(fallback), Some(now)) = (at(&default, &field), at(&json, &field)) else {
            break;
        };
        if fallback == now {
            break;
        }
        let fallback = fallback.clone();
        if crate::study::set_path(&mut json, &field, fallback).is_err() {
            break;
        }
        fall_back_dependents(&mut json, &default, &field);
    }
    out
}

/// With `field` a choice put back to its default (see [`super::CHOICES`]),
/// its dependent fields go back to the default's too, so that no later
/// error follows from the fallback rather than from the file.
fn fall_back_dependents(json: &mut serde_json::Value, default: &serde_json::Value, field: &str) {
    let (parent, key) = field.rsplit_once('.').unwrap_or(("", field));
    let table = parent.rsplit('.').next().unwrap_or(parent);
    let Some(dependents) = super::CHOICES
        .iter()
        .find(|(name, choice, _)| *name == table && *choice == key)
        .map(|(_, _, d)| *d)
    else {
        return;
    };
    let walk = |v: &serde_json::Value| {
        if parent.is_empty() {
            Some(v.clone())
        } else {
            at(v, parent).cloned()
        }
    };
    let Some(defaults) = walk(default) else {
        return;
    };
    let node = if parent.is_empty() {
        Some(json)
    } else {
        parent.split('.').try_fold(json, |v, k| v.get_mut(k))
    };
    let Some(serde_json::Value::Object(obj)) = node else {
        return;
    };
    for d in dependents {
        match defaults.get(*d) {
            Some(v) => {
                obj.insert((*d).to_string(), v.clone());
            }
            None => {
                obj.remove(*d);
            }
        }
    }
}

/// The lines of the range errors of `spec`, read from the file `text` at
/// `path` (under table `prefix`).
pub fn range_error_lines(spec: &ImpactSpec, text: &str, path: &Path, prefix: &str) -> Vec<String> {
    range_errors(spec)
        .iter()
        .map(|e| toml_file::scene_error(text, path, prefix, e))
        .collect()
}
