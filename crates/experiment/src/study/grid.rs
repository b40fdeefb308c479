//! The grid a study's scenes lie on: log-spaced speeds, fields set by
//! dotted path, and the label of a series (what differs from the base).

use intruder::ImpactSpec;

use crate::error::{Error, invalid};

/// `count` values log-spaced from `from` to `to`:
/// `10^(log10 from + (log10 to − log10 from) k/(count − 1))`.
pub fn log_spaced(from: f64, to: f64, count: usize) -> Vec<f64> {
    let (a, b) = (from.log10(), to.log10());
    (0..count)
        .map(|k| 10f64.powf(a + (b - a) * k as f64 / (count - 1).max(1) as f64))
        .collect()
}

/// Speeds as a range or a list: `{ from, to, count }` (log-spaced) or
/// `{ list = [...] }`.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Speeds {
    /// First value (finite, > 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
    /// Last value (finite, > 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    /// How many (1..=10000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// The values themselves (instead of a range).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub list: Option<Vec<f64>>,
}

impl Speeds {
    /// A log-spaced range.
    pub fn range(from: f64, to: f64, count: usize) -> Self {
        Self {
            from: Some(from),
            to: Some(to),
            count: Some(count),
            list: None,
        }
    }

    /// The values, checked; `field` names the table in errors.
    pub fn values(&self, field: &str) -> Result<Vec<f64>, Error> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let values = match (self.from, self.to, self.count, &self.list) {
            (None, None, None, Some(list)) => list.clone(),
            (Some(from), Some(to), Some(count), None) => {
                if !(positive(from) && positive(to)) {
                    return Err(invalid(
                        format!("{field}.from`/`to"),
                        format!("{from}, {to}: must be finite and > 0"),
                    ));
                }
                if count == 0 || count > 10_000 {
                    return Err(invalid(
                        format!("{field}.count"),
                        format!("{count}: must be in 1..=10000"),
                    ));
                }
                log_spaced(from, to, count)
            }
            _ => {
                return Err(invalid(
                    field,
                    "give `from`, `to` and `count` (log-spaced), or `list`",
                ));
            }
        };
        if values.is_empty() {
            return Err(invalid(format!("{field}.list"), "the list is empty"));
        }
        if let Some(bad) = values.iter().find(|v| !positive(**v)) {
            return Err(invalid(
                format!("{field}.list"),
                format!("{bad}: every value must be finite and > 0"),
            ));
        }
        Ok(values)
    }
}

/// Sets the field at dotted `path` of a scene's JSON value; the field must
/// exist (a typo is an error naming the nearest field).
pub fn set_path(
    scene: &mut serde_json::Value,
    path: &str,
    value: serde_json::Value,
) -> Result<(), String> {
    let mut node = scene;
    let mut walked = String::new();
    for key in path.split('.') {
        let obj = node
            .as_object_mut()
            .ok_or_else(|| format!("`{walked}` has no fields"))?;
        if !obj.contains_key(key) {
            let names: Vec<&str> = obj.keys().map(String::as_str).collect();
            let hint = crate::input::suggest::nearest(key, &names)
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            let at = if walked.is_empty() {
                "the scene".to_string()
            } else {
                format!("`{walked}`")
            };
            return Err(format!(
                "{at} has no field `{key}`{hint}; fields: {}",
                names.join(", ")
            ));
        }
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(key);
        node = obj.get_mut(key).expect("checked");
    }
    *node = value;
    Ok(())
}

/// The fields of `scene` that differ from `base`, ignoring the speed and the
/// lateral position: `path=value` joined by `;`, or `base` if none.
pub fn series_label(base: &ImpactSpec, scene: &ImpactSpec) -> String {
    fn walk(prefix: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
        match (a, b) {
            (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
                for (k, vb) in y {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    match x.get(k) {
                        Some(va) => walk(&p, va, vb, out),
                        None => out.push(format!("{p}={vb}")),
                    }
                }
            }
            _ if a != b => out.push(format!("{prefix}={b}")),
            _ => {}
        }
    }
    let strip = |s: &ImpactSpec| {
        let mut s = s.clone();
        s.intruder.speed = 1.0;
        s.intruder.lateral.iter_mut().for_each(|x| *x = 0.5);
        serde_json::to_value(s).expect("a scene always encodes")
    };
    let mut out = Vec::new();
    walk("", &strip(base), &strip(scene), &mut out);
    if out.is_empty() {
        "base".into()
    } else {
        // Commas would break a CSV; a field's JSON never needs one here
        // except in lists, which are rare in a series key.
        out.join(";").replace(',', " ")
    }
}
