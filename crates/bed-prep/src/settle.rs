//! Settling a loose column into a static bed (see [`crate::Protocol`]).

use contact_laws::LawSpec;
use dem_core::{Parallelism, Space};

use crate::Bed;
use crate::error::BedError;
use crate::finish::{Start, finish_with};
use crate::generate::{container, initial_grains};
use crate::progress::Progress;
use crate::resume::{Checkpoints, Resuming, Session};
use crate::spec::BedSpec;

/// Makes the bed of `spec`: initial placement, then the settling protocol
/// until the static criterion holds. `progress` is called every 2000 steps.
/// The result does not depend on `parallelism`.
pub fn settle<S: Space>(
    spec: &BedSpec,
    parallelism: Parallelism,
    mut progress: impl FnMut(&Progress),
) -> Result<Bed<S>, BedError> {
    settle_with::<S>(spec, parallelism, &mut progress, None)
}

/// [`settle`], writing checkpoints as `checkpoints` says and resuming from
/// the ones a stopped preparation of the same spec and tag left
/// ([`crate::resume`]): the bed is bit for bit [`settle`]'s. The
/// checkpoints are removed once the bed is made.
///
/// ```
/// use bed_prep::{BedSpec, Checkpoints, settle, settle_resumable};
/// use dem_core::{Dim2, Parallelism};
/// let spec = BedSpec { width: 8.0, ..BedSpec::paper_2d(40) };
/// let dir = std::env::temp_dir().join(format!("bed-resume-doc-{}", std::process::id()));
/// let every = Checkpoints::new(&dir, "doc").every_steps(1000);
/// let one = Parallelism::Threads(1);
/// let resumable = settle_resumable::<Dim2>(&spec, one, |_| {}, &every)?;
/// let plain = settle::<Dim2>(&spec, one, |_| {})?;
/// assert_eq!(resumable.particles.positions(), plain.particles.positions());
/// assert!(!every.path(&spec).exists()); // removed once the bed is made
/// # let _ = std::fs::remove_dir_all(&dir);
/// # Ok::<(), bed_prep::BedError>(())
/// ```
pub fn settle_resumable<S: Space>(
    spec: &BedSpec,
    parallelism: Parallelism,
    mut progress: impl FnMut(&Progress),
    checkpoints: &Checkpoints,
) -> Result<Bed<S>, BedError> {
    let session = Session::default();
    let bed = settle_with::<S>(
        spec,
        parallelism,
        &mut progress,
        Some((checkpoints, &session)),
    )?;
    session.remove_all();
    Ok(bed)
}

/// [`settle`] with the progress callback behind a reference, so that the
/// engine is instantiated once per space, not once per caller's closure.
pub(crate) fn settle_with<S: Space>(
    spec: &BedSpec,
    parallelism: Parallelism,
    progress: &mut dyn FnMut(&Progress),
    resuming: Resuming<'_>,
) -> Result<Bed<S>, BedError> {
    spec.validate()?;
    if spec.file.is_some() {
        return Err(crate::error::invalid(
            "file",
            spec.file.as_deref().unwrap_or(""),
            "absent for a generated bed (read file beds with `bed_prep::from_file`)",
        ));
    }
    if let Some(parent) = crate::tile::parent_spec(spec) {
        let made = settle_with::<S>(&parent, parallelism, progress, resuming)?;
        return crate::tile::tile_bed_with::<S>(&made, spec, parallelism, progress, resuming);
    }
    if spec.protocol.prepare == crate::spec::Preparation::Frictionless && spec.law.needs_spin() {
        // Settle without friction, then verify under the bed's own law.
        let smooth = BedSpec {
            law: LawSpec {
                mu: 0.0,
                rolling: None,
                ..spec.law
            },
            protocol: crate::spec::Protocol {
                prepare: crate::spec::Preparation::Direct,
                ..spec.protocol.clone()
            },
            ..spec.clone()
        };
        let made = settle_with::<S>(&smooth, parallelism, progress, resuming)?;
        let before = made.metrics.steps;
        let mut bed = finish_with::<S>(
            spec,
            Start::Given {
                particles: made.particles,
                domain: made.domain,
                max_overlap: 1.0,
                relax: true,
                as_is: false,
            },
            parallelism,
            progress,
            resuming,
        )?;
        bed.metrics.steps += before;
        return Ok(bed);
    }
    let particles = initial_grains::<S>(spec)?;
    let domain = container::<S>(spec)?;
    finish_with::<S>(
        spec,
        Start::Generated { particles, domain },
        parallelism,
        progress,
        resuming,
    )
}
