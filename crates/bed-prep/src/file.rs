//! Bed files: a versioned, checksummed binary file plus a JSON sidecar.
//!
//! Binary layout (little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 0–7 | magic `GRANBED\0` |
//! | 8–11 | format version (`u32`, currently [`FORMAT_VERSION`]) |
//! | 12–19 | payload length in bytes (`u64`) |
//! | 20–23 | CRC-32 (IEEE) of the payload (`u32`) |
//! | 24– | payload: postcard encoding of the code version, the spec (as JSON text), the metrics, the particle arrays in id order and the contact history |
//!
//! The sidecar (`<name>.json`) holds the same spec and metrics, the code
//! version and the cache key, for people and scripts. The contact history
//! (tangential and rolling springs, [`dem_core::SavedHistory`], by id) is
//! stored since format 3: a frictional packing restarted without its
//! springs is not in force balance and slides until they reload (format 2
//! beds, which had none, are remade).

use std::path::{Path, PathBuf};

use dem_core::{Particles, SavedHistory, Space};
use serde::{Deserialize, Serialize};

use crate::Bed;
use crate::error::{BedError, file_error, io_error};
use crate::metrics::BedMetrics;
use crate::spec::BedSpec;

/// First eight bytes of every bed file.
pub const MAGIC: [u8; 8] = *b"GRANBED\0";
/// Version of the binary layout and payload written by this build.
pub const FORMAT_VERSION: u32 = 3;
const HEADER: usize = 24;

/// The version of this code, recorded in every file.
pub const CODE_VERSION: &str = env!("CARGO_PKG_VERSION");

#[derive(Serialize, Deserialize)]
struct Payload {
    dimension: u8,
    code_version: String,
    /// The spec as JSON (postcard cannot decode its tagged enums).
    spec: String,
    metrics: BedMetrics,
    radius: Vec<f64>,
    mass: Vec<f64>,
    position: Vec<f64>,
    velocity: Vec<f64>,
    spin: Vec<f64>,
    /// Numbers per saved contact history.
    history_len: u32,
    /// (owner id, partner id) per saved pair, flattened.
    history_pairs: Vec<u32>,
    /// (id, wall index) per saved wall contact, flattened.
    history_walls: Vec<u32>,
    history_values: Vec<f64>,
}

/// The JSON sidecar.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metadata {
    /// [`FORMAT_VERSION`] of the binary file.
    pub format_version: u32,
    /// Version of the code that made the bed.
    pub code_version: String,
    /// Cache key of the spec (see [`crate::cache_key`]).
    pub key: String,
    /// Number of grains.
    pub grains: usize,
    /// The specification.
    pub spec: BedSpec,
    /// The metrics.
    pub metrics: BedMetrics,
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), eight bytes
/// at a time ("slicing by 8": `TABLES[k]` advances a byte `k` places
/// further through the register), the bytes after the last whole eight one
/// at a time.
///
/// ```
/// assert_eq!(bed_prep::file::crc32(b"123456789"), 0xCBF4_3926);
/// ```
pub fn crc32(bytes: &[u8]) -> u32 {
    let t = &TABLES;
    let mut crc = 0xFFFF_FFFFu32;
    let mut words = bytes.chunks_exact(8);
    for w in &mut words {
        let lo = u32::from_le_bytes([w[0], w[1], w[2], w[3]]) ^ crc;
        let hi = u32::from_le_bytes([w[4], w[5], w[6], w[7]]);
        let byte = |x: u32, k: u32| ((x >> (8 * k)) & 0xFF) as usize;
        crc = t[7][byte(lo, 0)]
            ^ t[6][byte(lo, 1)]
            ^ t[5][byte(lo, 2)]
            ^ t[4][byte(lo, 3)]
            ^ t[3][byte(hi, 0)]
            ^ t[2][byte(hi, 1)]
            ^ t[1][byte(hi, 2)]
            ^ t[0][byte(hi, 3)];
    }
    for &b in words.remainder() {
        crc = t[0][((crc ^ b as u32) & 0xFF) as usize] ^ (crc >> 8);
    }
    !crc
}

/// `TABLES[0]`: the CRC of each byte; `TABLES[k][i]`: `TABLES[k - 1][i]`
/// pushed through one more zero byte.
const TABLES: [[u32; 256]; 8] = {
    let mut t = [[0u32; 256]; 8];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut bit = 0;
        while bit < 8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            bit += 1;
        }
        t[0][i] = c;
        i += 1;
    }
    let mut k = 1;
    while k < 8 {
        let mut i = 0;
        while i < 256 {
            let prev = t[k - 1][i];
            t[k][i] = (prev >> 8) ^ t[0][(prev & 0xFF) as usize];
            i += 1;
        }
        k += 1;
    }
    t
};

/// Writes `bytes` to `path` atomically: a temporary file in the same
/// folder, flushed and synced, then renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BedError> {
    dem_core::io::write_atomic(path, bytes).map_err(|e| io_error(path, e))
}

fn flatten<S: Space>(v: &[S::Vector]) -> Vec<f64> {
    v.iter()
        .flat_map(|x| (0..S::DIM).map(move |k| S::component(x, k)))
        .collect()
}

impl<S: Space> Bed<S> {
    /// Encodes the bed file (header + payload).
    pub fn to_bytes(&self) -> Result<Vec<u8>, BedError> {
        let p = &self.particles;
        let order: Vec<usize> = (0..p.len() as u32)
            .map(|id| p.index_of(id).expect("dense ids"))
            .collect();
        let pick = |v: &[f64]| order.iter().map(|&i| v[i]).collect::<Vec<_>>();
        let pick_vec =
            |v: &[S::Vector]| flatten::<S>(&order.iter().map(|&i| v[i]).collect::<Vec<_>>());
        let spin: Vec<f64> = order
            .iter()
            .flat_map(|&i| {
                let w = p.angular_velocities()[i];
                (0..S::ANGULAR_DIM).map(move |k| S::angular_component(&w, k))
            })
            .collect();
        let payload = Payload {
            dimension: S::DIM as u8,
            code_version: CODE_VERSION.to_string(),
            spec: serde_json::to_string(&self.spec).map_err(|e| {
                file_error(Path::new("<memory>"), format!("cannot encode spec: {e}"))
            })?,
            metrics: self.metrics.clone(),
            radius: pick(p.radii()),
            mass: pick(p.masses()),
            position: pick_vec(p.positions()),
            velocity: pick_vec(p.velocities()),
            spin,
            history_len: self.history.len as u32,
            history_pairs: self.history.pairs.iter().flatten().copied().collect(),
            history_walls: self.history.walls.iter().flatten().copied().collect(),
            history_values: self.history.values.clone(),
        };
        let body = postcard::to_stdvec(&payload)
            .map_err(|e| file_error(Path::new("<memory>"), format!("cannot encode bed: {e}")))?;
        let mut out = Vec::with_capacity(HEADER + body.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(body.len() as u64).to_le_bytes());
        out.extend_from_slice(&crc32(&body).to_le_bytes());
        out.extend_from_slice(&body);
        Ok(out)
    }

    /// Decodes a bed file; `path` only labels errors.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, BedError> {
        Self::from_payload(Self::payload(bytes, path)?, path)
    }

    /// The checked payload of a bed file's bytes.
    fn payload(bytes: &[u8], path: &Path) -> Result<Payload, BedError> {
        if bytes.len() < HEADER {
            return Err(file_error(
                path,
                format!(
                    "truncated: {} bytes, a bed file header has {HEADER}",
                    bytes.len()
                ),
            ));
        }
        if bytes[..8] != MAGIC {
            return Err(file_error(path, "not a bed file (bad magic)"));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return Err(file_error(
                path,
                format!("bed format version {version}; this build reads version {FORMAT_VERSION}"),
            ));
        }
        let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let have = (bytes.len() - HEADER) as u64;
        if len != have {
            return Err(file_error(
                path,
                if len > have {
                    format!("truncated: payload of {len} bytes announced, {have} present")
                } else {
                    format!("{} trailing bytes after the payload", have - len)
                },
            ));
        }
        let body = &bytes[HEADER..];
        let crc = u32::from_le_bytes(bytes[20..24].try_into().expect("4 bytes"));
        if crc32(body) != crc {
            return Err(file_error(path, "checksum mismatch: the file is corrupted"));
        }
        postcard::from_bytes(body).map_err(|e| file_error(path, format!("malformed payload: {e}")))
    }

    /// The bed a payload describes, checked.
    fn from_payload(payload: Payload, path: &Path) -> Result<Self, BedError> {
        if payload.dimension as usize != S::DIM {
            return Err(file_error(
                path,
                format!("a {}D bed, {}D asked for", payload.dimension, S::DIM),
            ));
        }
        let n = payload.radius.len();
        let ang = S::ANGULAR_DIM;
        if payload.mass.len() != n
            || payload.position.len() != n * S::DIM
            || payload.velocity.len() != n * S::DIM
            || payload.spin.len() != n * ang
        {
            return Err(file_error(path, "inconsistent array lengths"));
        }
        // Exact capacity: a bed's arrays are its largest part in memory.
        let mut particles = Particles::<S>::with_capacity(n);
        for i in 0..n {
            let x = S::from_fn(|k| payload.position[i * S::DIM + k]);
            let v = S::from_fn(|k| payload.velocity[i * S::DIM + k]);
            particles
                .push(x, v, payload.radius[i], payload.mass[i])
                .map_err(|e| file_error(path, format!("grain {i}: {e}")))?;
        }
        for i in 0..n {
            let w = &payload.spin[i * ang..(i + 1) * ang];
            particles.angular_velocities_mut()[i] = S::angular_from_fn(|k| w[k]);
        }
        let spec: BedSpec = serde_json::from_str(&payload.spec)
            .map_err(|e| file_error(path, format!("stored spec: {e}")))?;
        spec.validate()
            .map_err(|e| file_error(path, format!("stored spec: {e}")))?;
        let domain = crate::generate::container::<S>(&spec)?;
        let pairs2 = |v: &[u32]| -> Vec<[u32; 2]> { v.chunks(2).map(|c| [c[0], c[1]]).collect() };
        let history = SavedHistory {
            len: payload.history_len as usize,
            pairs: pairs2(&payload.history_pairs),
            walls: pairs2(&payload.history_walls),
            values: payload.history_values,
        };
        let ids_ok = |v: &[[u32; 2]], second_is_id: bool| {
            v.iter()
                .all(|r| (r[0] as usize) < n && (!second_is_id || (r[1] as usize) < n))
        };
        if !payload.history_pairs.len().is_multiple_of(2)
            || !payload.history_walls.len().is_multiple_of(2)
            || history.values.len() != (history.pairs.len() + history.walls.len()) * history.len
            || !ids_ok(&history.pairs, true)
            || !ids_ok(&history.walls, false)
        {
            return Err(file_error(path, "inconsistent contact history"));
        }
        Ok(Bed {
            spec,
            particles,
            domain,
            metrics: payload.metrics,
            history,
        })
    }

    /// Writes `<path>` (binary, atomically) and `<path>.json` (metadata).
    pub fn save(&self, path: &Path) -> Result<(), BedError> {
        write_atomic(path, &self.to_bytes()?)?;
        let meta = Metadata {
            format_version: FORMAT_VERSION,
            code_version: CODE_VERSION.to_string(),
            key: crate::cache_key(&self.spec),
            grains: self.particles.len(),
            spec: self.spec.clone(),
            metrics: self.metrics.clone(),
        };
        let json = serde_json::to_vec_pretty(&meta)
            .map_err(|e| file_error(path, format!("cannot encode metadata: {e}")))?;
        write_atomic(&sidecar(path), &json)
    }

    /// Reads a bed file written by [`Bed::save`].
    pub fn load(path: &Path) -> Result<Self, BedError> {
        let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
        let payload = Self::payload(&bytes, path)?;
        // The file's bytes go before the grains are built from the payload
        // (one copy of the bed less at the load's peak).
        drop(bytes);
        Self::from_payload(payload, path)
    }
}

/// `<path>.json`.
pub fn sidecar(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".json");
    PathBuf::from(s)
}
