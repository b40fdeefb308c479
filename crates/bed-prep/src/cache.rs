//! A cache of beds keyed by a hash of their specification.

use std::path::{Path, PathBuf};
use std::time::Duration;

use dem_core::{Parallelism, Space};

use crate::Bed;
use crate::error::BedError;
use crate::file::FORMAT_VERSION;
use crate::progress::Progress;
use crate::resume::{Checkpoints, Session};
use crate::settle::settle_with;
use crate::spec::BedSpec;

/// The cache key of a spec: 16 hex digits of FNV-1a-64 over the bed-format
/// version and the spec's JSON encoding (fields in declaration order, numbers
/// in shortest round-trip form, so equal specs give equal bytes). Every field of the spec
/// (and nothing else: not the thread count, which cannot change the bed)
/// enters the key.
pub fn cache_key(spec: &BedSpec) -> String {
    let json = serde_json::to_string(spec).expect("a spec always encodes");
    let bytes = [&FORMAT_VERSION.to_le_bytes()[..], json.as_bytes()].concat();
    format!("{:016x}", fnv1a64(&bytes))
}

pub use dem_core::io::fnv1a64;

/// Beds stored as `<dir>/<key>.bed` (+ `.bed.json`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BedCache {
    dir: PathBuf,
    checkpoints: Option<Checkpoints>,
}

impl BedCache {
    /// A cache in `dir` (created when first written).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: dir.into(),
            checkpoints: None,
        }
    }

    /// The same cache, whose preparations write checkpoints `<key>.resume`
    /// into its folder every `every` of wall time, tagged `tag` (give the
    /// engine version), and resume from the ones a stopped preparation left
    /// ([`crate::resume`]). The beds are the same bits either way.
    ///
    /// ```
    /// use std::time::Duration;
    /// let cache = bed_prep::BedCache::new("/tmp/beds")
    ///     .with_checkpoints("engine 1", Duration::from_secs(600));
    /// assert!(cache.checkpoints().is_some());
    /// ```
    pub fn with_checkpoints(mut self, tag: impl Into<String>, every: Duration) -> Self {
        self.checkpoints = Some(Checkpoints::new(self.dir.clone(), tag).every(every));
        self
    }

    /// Where and how often its preparations write checkpoints, if they do.
    pub fn checkpoints(&self) -> Option<&Checkpoints> {
        self.checkpoints.as_ref()
    }

    /// The default cache: `$GRANIMPACT_CACHE`, else `$XDG_CACHE_HOME/granimpact/beds`,
    /// else `$HOME/.cache/granimpact/beds`, else `./.granimpact-cache/beds`.
    pub fn default_location() -> Self {
        let base = std::env::var_os("GRANIMPACT_CACHE")
            .map(PathBuf::from)
            .unwrap_or_else(|| {
                std::env::var_os("XDG_CACHE_HOME")
                    .map(|x| PathBuf::from(x).join("granimpact"))
                    .or_else(|| {
                        std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/granimpact"))
                    })
                    .unwrap_or_else(|| PathBuf::from(".granimpact-cache"))
                    .join("beds")
            });
        Self::new(base)
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the bed of `spec` is (or would be) stored.
    pub fn path(&self, spec: &BedSpec) -> PathBuf {
        self.dir.join(format!("{}.bed", cache_key(spec)))
    }

    /// The cached bed of `spec`, if present and readable with the same spec.
    pub fn get<S: Space>(&self, spec: &BedSpec) -> Result<Option<Bed<S>>, BedError> {
        let path = self.path(spec);
        if !path.exists() {
            return Ok(None);
        }
        let bed = Bed::<S>::load(&path)?;
        if &bed.spec != spec {
            // A hash collision, or a file put there by hand: never use it.
            return Err(crate::error::file_error(
                &path,
                "cached bed has a different spec than its key says",
            ));
        }
        Ok(Some(bed))
    }

    /// The bed of `spec`: from the cache if there, else made, stored and
    /// returned, with where it came from.
    ///
    /// A cached file that cannot be used (corrupted, truncated, of another
    /// format version, or holding another spec) is not an error: it is moved
    /// aside to `<key>.bed.bad` (and its sidecar to `<key>.bed.json.bad`,
    /// replacing earlier ones), the bed is made again, and
    /// [`Origin::Remade`] says what was wrong and where the old file is.
    pub fn get_or_make<S: Space>(
        &self,
        spec: &BedSpec,
        parallelism: Parallelism,
        progress: impl FnMut(&Progress),
    ) -> Result<(Bed<S>, Origin), BedError> {
        if spec.file.is_some() {
            return Err(crate::error::invalid(
                "file",
                spec.file.as_deref().unwrap_or(""),
                "absent here (a file bed is read by BedCache::get_or_load)",
            ));
        }
        let origin = match self.get::<S>(spec) {
            Ok(Some(bed)) => return Ok((bed, Origin::Cache)),
            Ok(None) => Origin::Made,
            Err(BedError::File { reason, .. }) => {
                let path = self.path(spec);
                let aside = self.set_aside(&path)?;
                Origin::Remade { reason, aside }
            }
            Err(e) => return Err(e),
        };
        let session = Session::default();
        let resuming = self.checkpoints.as_ref().map(|c| (c, &session));
        let mut progress = progress;
        let bed = match crate::tile::parent_spec(spec) {
            // A tiled bed's parent is a bed of its own, cached too.
            Some(parent) => {
                // (A parent file that cannot be used is made again and
                // overwritten.)
                let made = match self.get::<S>(&parent) {
                    Ok(Some(b)) => b,
                    _ => {
                        let b = settle_with::<S>(&parent, parallelism, &mut progress, resuming)?;
                        b.save(&self.path(&parent))?;
                        self.reread::<S>(&parent, b)?
                    }
                };
                crate::tile::tile_bed_with::<S>(&made, spec, parallelism, &mut progress, resuming)?
            }
            None => settle_with::<S>(spec, parallelism, &mut progress, resuming)?,
        };
        bed.save(&self.path(spec))?;
        session.remove_all();
        Ok((self.reread::<S>(spec, bed)?, origin))
    }

    /// The bed of `spec` as its file holds it, just after `made` was saved
    /// there: every run then starts from the same state, whether the bed
    /// was made in this process or read back later (the file's encoding of
    /// a state and the state itself can differ in the last bit).
    fn reread<S: Space>(&self, spec: &BedSpec, made: Bed<S>) -> Result<Bed<S>, BedError> {
        let steps = made.metrics.steps;
        drop(made);
        let mut bed = self.get::<S>(spec)?.ok_or_else(|| {
            crate::error::file_error(&self.path(spec), "not found right after it was written")
        })?;
        bed.metrics.steps = steps;
        Ok(bed)
    }

    /// The bed of `spec`, generated ([`BedCache::get_or_make`]) or read from
    /// its LAMMPS `file` ([`crate::read_lammps_bed`], overlaps limited to
    /// `max_overlap`). A file bed that is static as read is not cached
    /// (reading it is cheap); one the spec asks to relax is cached under the
    /// spec with the file's count, box and FNV, so a changed file is relaxed
    /// again.
    pub fn get_or_load<S: Space>(
        &self,
        spec: &BedSpec,
        max_overlap: f64,
        parallelism: Parallelism,
        mut progress: impl FnMut(&Progress),
    ) -> Result<(Bed<S>, Origin), BedError> {
        let Some(file) = &spec.file else {
            return self.get_or_make::<S>(spec, parallelism, progress);
        };
        let path = Path::new(file);
        if !spec.relax {
            let bed = crate::read_lammps_bed::<S>(spec, path, max_overlap, parallelism, progress)?;
            return Ok((bed, Origin::Made));
        }
        let filled = crate::from_file::file_bed_spec::<S>(spec, path)?;
        if let Ok(Some(bed)) = self.get::<S>(&filled) {
            return Ok((bed, Origin::Cache));
        }
        let bed = crate::read_lammps_bed::<S>(spec, path, max_overlap, parallelism, &mut progress)?;
        bed.save(&self.path(&bed.spec))?;
        Ok((bed, Origin::Made))
    }

    /// Moves an unusable bed file (and its sidecar, if any) to `*.bad`.
    fn set_aside(&self, path: &Path) -> Result<PathBuf, BedError> {
        let io = |p: &Path, e| BedError::Io {
            path: p.display().to_string(),
            source: e,
        };
        let aside = PathBuf::from(format!("{}.bad", path.display()));
        std::fs::rename(path, &aside).map_err(|e| io(path, e))?;
        let sidecar = PathBuf::from(format!("{}.json", path.display()));
        if sidecar.exists() {
            let to = PathBuf::from(format!("{}.bad", sidecar.display()));
            std::fs::rename(&sidecar, &to).map_err(|e| io(&sidecar, e))?;
        }
        Ok(aside)
    }
}

/// Where [`BedCache::get_or_make`]'s bed came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// Read from the cache.
    Cache,
    /// Made now (nothing was cached).
    Made,
    /// Made now because the cached file could not be used.
    Remade {
        /// What was wrong with the cached file.
        reason: String,
        /// Where the unusable file was moved.
        aside: PathBuf,
    },
}

impl Origin {
    /// Whether the bed was read from the cache.
    pub fn cached(&self) -> bool {
        *self == Origin::Cache
    }
}
