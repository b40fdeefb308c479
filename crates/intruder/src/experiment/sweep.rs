//! [`Sweep`]: a base scene and lists of parameters, expanded in a fixed
//! order.
//!
//! Every combination of the lists is run, with the speeds log-spaced from
//! `speed_ratio.from` to `.to`; `vary` sets any scene field by its dotted
//! path (`"bed.law.mu"`, `"intruder.diameter"`), the last key varying
//! fastest. Runs that differ in anything but the speed and the lateral
//! position form a *series*, labelled by [`series_label`].
//!
//! ```
//! use intruder::ImpactSpec;
//! use intruder::experiment::{SpeedRange, Sweep};
//! let sweep = Sweep {
//!     speed_ratio: SpeedRange { from: 1e-2, to: 1.0, count: 3 },
//!     positions: vec![0.3, 0.7],
//!     vary: vec![("bed.law.mu".into(), vec![0.0.into(), 0.5.into()])],
//!     ..Sweep::new(ImpactSpec::paper_fig3a(10_000, 0.1))
//! };
//! let scenes = sweep.scenes()?;
//! assert_eq!(scenes.len(), 3 * 2 * 2);
//! assert_eq!(sweep.label(&scenes[11]), "bed.law.mu=0.5");
//! # Ok::<(), intruder::experiment::SweepError>(())
//! ```

use serde::{Deserialize, Serialize};

use super::store::RunStore;
use crate::scene::ImpactSpec;

/// A sweep that cannot be expanded, with the field it names.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A field outside its allowed range, or a combination that is not a
    /// valid scene.
    #[error("invalid `{field}`: {message}")]
    Invalid {
        /// The sweep field (`speed_ratio.count`, `vary."bed.law.mu"`, …).
        field: String,
        /// What is wrong, and what is allowed.
        message: String,
    },
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// `v0/v_b` log-spaced from `from` to `to`, `count` values.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedRange {
    /// First `v0/v_b` (finite, > 0).
    pub from: f64,
    /// Last (finite, > 0).
    pub to: f64,
    /// How many (1..=10000).
    pub count: usize,
}

/// A sweep (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The scene every run starts from.
    pub base: ImpactSpec,
    /// The speeds.
    pub speed_ratio: SpeedRange,
    /// Lateral positions along the first horizontal axis (empty: the
    /// base's).
    pub positions: Vec<f64>,
    /// Grain friction values (empty: the base's).
    pub mu: Vec<f64>,
    /// Force exponents (empty: the base's).
    pub alpha: Vec<f64>,
    /// Intruder densities (empty: the base's).
    pub intruder_density: Vec<f64>,
    /// Gravities (empty: the base's).
    pub gravity: Vec<f64>,
    /// Any scene field by dotted path, with its values.
    pub vary: Vec<(String, Vec<serde_json::Value>)>,
}

/// The most runs one sweep may describe.
pub const MAX_RUNS: usize = 100_000;

fn or_one(v: &[f64], default: f64) -> Vec<f64> {
    if v.is_empty() {
        vec![default]
    } else {
        v.to_vec()
    }
}

impl Sweep {
    /// A sweep of `base` at its own speed only, with no lists.
    pub fn new(base: ImpactSpec) -> Self {
        let v = base.intruder.speed / base.vb();
        Self {
            base,
            speed_ratio: SpeedRange {
                from: v,
                to: v,
                count: 1,
            },
            positions: Vec::new(),
            mu: Vec::new(),
            alpha: Vec::new(),
            intruder_density: Vec::new(),
            gravity: Vec::new(),
            vary: Vec::new(),
        }
    }

    /// The speeds `v0/v_b`.
    pub fn speeds(&self) -> Result<Vec<f64>, SweepError> {
        let r = &self.speed_ratio;
        if !(r.from > 0.0 && r.to > 0.0 && r.from.is_finite() && r.to.is_finite()) {
            return Err(invalid("speed_ratio.from`/`to", "must be finite and > 0"));
        }
        if r.count == 0 || r.count > 10_000 {
            return Err(invalid(
                "speed_ratio.count",
                format!("{}: must be in 1..=10000", r.count),
            ));
        }
        Ok((0..r.count)
            .map(|k| {
                if r.count == 1 {
                    r.from
                } else {
                    r.from * (r.to / r.from).powf(k as f64 / (r.count - 1) as f64)
                }
            })
            .collect())
    }

    /// How many runs the sweep describes (counted before building any).
    pub fn len(&self) -> u128 {
        let mut total = self.speed_ratio.count as u128;
        for n in [
            self.gravity.len(),
            self.mu.len(),
            self.alpha.len(),
            self.intruder_density.len(),
            self.positions.len(),
        ] {
            total *= n.max(1) as u128;
        }
        for (_, v) in &self.vary {
            total *= v.len().max(1) as u128;
        }
        total
    }

    /// Whether the sweep has no runs (never: at least one speed).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every scene, in a fixed order (vary variants, then gravity, μ, α,
    /// intruder density, position, speed; the last varies fastest), each
    /// checked.
    pub fn scenes(&self) -> Result<Vec<ImpactSpec>, SweepError> {
        let ratios = self.speeds()?;
        let total = self.len();
        if total > MAX_RUNS as u128 {
            return Err(invalid(
                "speed_ratio",
                format!(
                    "the sweep has {total} runs (speeds × every list): at most {MAX_RUNS}; split it into several sweeps"
                ),
            ));
        }
        let mut out = Vec::new();
        for base in &self.variants()? {
            for &g in &or_one(&self.gravity, base.bed.gravity) {
                for &mu in &or_one(&self.mu, base.bed.law.mu) {
                    for &alpha in &or_one(&self.alpha, base.bed.law.alpha) {
                        for &rho in &or_one(&self.intruder_density, base.intruder.density) {
                            for &pos in &or_one(&self.positions, base.intruder.lateral_fraction(0))
                            {
                                for &ratio in &ratios {
                                    let mut s = base.clone();
                                    s.bed.gravity = g;
                                    s.bed.law.mu = mu;
                                    s.bed.law.alpha = alpha;
                                    s.intruder.density = rho;
                                    // The position list sets the first
                                    // axis; the others stay (centred if
                                    // absent).
                                    if s.intruder.lateral.is_empty() {
                                        s.intruder.lateral =
                                            vec![0.5; s.bed.dimension as usize - 1];
                                    }
                                    s.intruder.lateral[0] = pos;
                                    s.intruder.speed = ratio * s.vb();
                                    s.validate().map_err(|e| {
                                        invalid(
                                            "sweep point",
                                            format!(
                                                "(v0/v_b = {ratio}, μ = {mu}, α = {alpha}): {e}"
                                            ),
                                        )
                                    })?;
                                    out.push(s);
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(out)
    }

    /// The base scene with every combination of the `vary` lists applied.
    fn variants(&self) -> Result<Vec<ImpactSpec>, SweepError> {
        let json = serde_json::to_value(&self.base).expect("a scene always encodes");
        let mut scenes = vec![json];
        for (path, list) in &self.vary {
            let field = format!("vary.\"{path}\"");
            if list.is_empty() {
                return Err(invalid(field, "the list is empty"));
            }
            let mut next = Vec::with_capacity(scenes.len() * list.len());
            for scene in &scenes {
                for v in list {
                    let mut s = scene.clone();
                    set_path(&mut s, path, v.clone()).map_err(|m| invalid(&field, m))?;
                    next.push(s);
                }
            }
            scenes = next;
        }
        scenes
            .into_iter()
            .map(|v| {
                let spec: ImpactSpec =
                    serde_json::from_value(v).map_err(|e| invalid("vary", e.to_string()))?;
                spec.validate()
                    .map_err(|e| invalid("vary", e.to_string()))?;
                Ok(spec)
            })
            .collect()
    }

    /// The series label of `scene` against this sweep's base.
    pub fn label(&self, scene: &ImpactSpec) -> String {
        series_label(&self.base, scene)
    }

    /// The scenes not yet finished in `store` under `code_version`.
    pub fn pending(
        &self,
        store: &RunStore,
        code_version: &str,
    ) -> Result<Vec<ImpactSpec>, SweepError> {
        Ok(self
            .scenes()?
            .into_iter()
            .filter(|s| store.load(s, code_version).is_none())
            .collect())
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
            let hint = crate::suggest::nearest(key, &names)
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
