//! Bed files, the cache, LAMMPS data files and input validation.

use std::path::Path;

use crate::common::grain_bits;

use bed_prep::lammps::DataFile;
use bed_prep::{Bed, BedCache, BedError, BedSpec, SizeDistribution, cache_key, settle};
use dem_core::{Dim2, Dim3, Parallelism};

fn small_bed() -> Bed<Dim2> {
    settle(
        &BedSpec {
            seed: 21,
            ..BedSpec::paper_2d(60)
        },
        Parallelism::Threads(2),
        |_| {},
    )
    .unwrap()
}

fn tempdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("bed-prep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn bed_files_round_trip_and_reject_damage() {
    let bed = small_bed();
    let dir = tempdir("files");
    let path = dir.join("bed.bed");
    bed.save(&path).unwrap();
    let back = Bed::<Dim2>::load(&path).unwrap();
    assert_eq!(grain_bits(&bed), grain_bits(&back));
    assert_eq!(back.spec, bed.spec);
    assert_eq!(back.metrics, bed.metrics);
    // The JSON sidecar is readable and names the key.
    let meta: bed_prep::Metadata =
        serde_json::from_slice(&std::fs::read(bed_prep::file::sidecar(&path)).unwrap()).unwrap();
    assert_eq!(meta.key, cache_key(&bed.spec));
    assert_eq!(meta.grains, 60);

    let bytes = std::fs::read(&path).unwrap();
    let reason = |b: &[u8]| match Bed::<Dim2>::from_bytes(b, Path::new("x.bed")) {
        Err(BedError::File { reason, .. }) => reason,
        Err(other) => panic!("unexpected error {other}"),
        Ok(_) => panic!("damaged file accepted"),
    };
    assert!(reason(&bytes[..10]).contains("truncated"));
    assert!(reason(&bytes[..bytes.len() - 1]).contains("truncated"));
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(reason(&longer).contains("trailing"));
    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x40;
    assert!(reason(&flipped).contains("checksum"));
    let mut version = bytes.clone();
    version[8] = 99;
    assert!(reason(&version).contains("version 99"));
    let mut magic = bytes.clone();
    magic[0] = b'X';
    assert!(reason(&magic).contains("magic"));
    // A 2D bed is not a 3D bed.
    assert!(matches!(
        Bed::<Dim3>::from_bytes(&bytes, Path::new("x")),
        Err(BedError::File { .. })
    ));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_cache_settles_a_spec_once() {
    let dir = tempdir("cache");
    let cache = BedCache::new(&dir);
    let spec = BedSpec {
        seed: 22,
        ..BedSpec::paper_2d(50)
    };
    let (a, hit_a) = cache
        .get_or_make::<Dim2>(&spec, Parallelism::Threads(2), |_| {})
        .unwrap();
    let (b, hit_b) = cache
        .get_or_make::<Dim2>(&spec, Parallelism::Threads(1), |_| {})
        .unwrap();
    assert_eq!(
        (hit_a, hit_b),
        (bed_prep::Origin::Made, bed_prep::Origin::Cache)
    );
    assert_eq!(grain_bits(&a), grain_bits(&b));
    assert!(cache.path(&spec).exists());
    // A corrupted cached file (one that would stop every run with
    // "checksum mismatch") is moved aside and the bed made again, the same.
    let path = cache.path(&spec);
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0xff;
    std::fs::write(&path, &bytes).unwrap();
    let (c, origin) = cache
        .get_or_make::<Dim2>(&spec, Parallelism::Threads(1), |_| {})
        .unwrap();
    match origin {
        bed_prep::Origin::Remade { reason, aside } => {
            assert!(reason.contains("checksum"), "{reason}");
            assert_eq!(
                std::fs::read(&aside).unwrap(),
                bytes,
                "the bad file is kept"
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(grain_bits(&a), grain_bits(&c));
    assert!(
        cache.get::<Dim2>(&spec).unwrap().is_some(),
        "the new file reads"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn every_spec_field_enters_the_cache_key() {
    let s = BedSpec::paper_2d(100);
    let k = cache_key(&s);
    let variants = [
        BedSpec {
            seed: 2,
            ..s.clone()
        },
        BedSpec {
            grains: 101,
            ..s.clone()
        },
        BedSpec {
            width: s.width + 1.0,
            ..s.clone()
        },
        BedSpec {
            gravity: 0.2,
            ..s.clone()
        },
        BedSpec {
            density: 2.0,
            ..s.clone()
        },
        BedSpec {
            sides: bed_prep::Sides::Walls,
            ..s.clone()
        },
        BedSpec {
            sizes: SizeDistribution::Spread {
                diameter: 1.0,
                spread: 0.1,
            },
            ..s.clone()
        },
        BedSpec {
            law: contact_laws::LawSpec { mu: 0.1, ..s.law },
            ..s.clone()
        },
        // The law's choices, each apart.
        BedSpec {
            law: contact_laws::LawSpec::with_restitution(s.law.modulus, 1.0, 0.5),
            ..s.clone()
        },
        BedSpec {
            law: contact_laws::LawSpec {
                mu: 0.1,
                tangential: contact_laws::TangentialForm::Mindlin,
                poisson: Some(0.3),
                ..s.law
            },
            ..s.clone()
        },
        BedSpec {
            law: contact_laws::LawSpec {
                rolling: Some(contact_laws::RollingResistance::new(1.0, 0.0, 0.1).unwrap()),
                ..s.law
            },
            ..s.clone()
        },
        BedSpec {
            protocol: bed_prep::Protocol {
                dt_fraction: 0.01,
                ..s.protocol.clone()
            },
            ..s.clone()
        },
    ];
    for v in &variants {
        assert_ne!(cache_key(v), k, "{v:?}");
    }
    assert_eq!(cache_key(&s.clone()), k);
}

#[test]
fn lammps_data_files_round_trip() {
    let bed = small_bed();
    let dir = tempdir("lammps");
    let path = dir.join("bed.data");
    let data = DataFile::from_particles(
        &bed.particles,
        [[0.0, bed.spec.width], [0.0, 40.0], [-0.5, 0.5]],
    );
    data.write(&path).unwrap();
    let read = DataFile::read(&path).unwrap();
    assert_eq!(read, data);
    let p = read.to_particles::<Dim2>().unwrap();
    let back = Bed {
        particles: p,
        ..bed.clone()
    };
    assert_eq!(
        grain_bits(&bed),
        grain_bits(&back),
        "positions, velocities, radii and masses must survive exactly"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn lammps_reader_rejects_bad_files_clearly() {
    let parse = |t: &str| {
        DataFile::parse(t, Path::new("in.data"))
            .unwrap_err()
            .to_string()
    };
    // A huge count must be refused before allocating.
    assert!(parse("title\n\n99999999999 atoms\n").contains("announced"));
    assert!(parse("title\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n\nAtoms # atomic\n\n1 1 0 0 0\n2 1 0 0 0\n").contains("sphere"));
    assert!(parse("title\n\n2 atoms\n\nAtoms # sphere\n\n1 1 1 1 0 0 0\n").contains("1 rows"));
    assert!(parse("title\n\n1 atoms\n\nAtoms # sphere\n\n1 1 -1 1 0 0 0\n").contains("> 0"));
    assert!(
        parse("title\n\n1 atoms\n\nAtoms # sphere\n\n1 1 1 1 0 zero 0\n").contains("not a number")
    );
    assert!(
        parse("title\n\n2 atoms\n\nAtoms # sphere\n\n1 1 1 1 0 0 0\n1 1 1 1 0 0 0\n")
            .contains("duplicate")
    );
    assert!(parse("title\n\nbogus line\n").contains("line 3"));
}

#[test]
fn bad_specs_name_the_field() {
    let s = BedSpec::paper_2d(100);
    let field = |spec: BedSpec| match spec.validate() {
        Err(BedError::InvalidParameter { field, .. }) => field.to_string(),
        Err(BedError::Law(e)) => e.field.to_string(),
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(BedSpec {
            dimension: 4,
            ..s.clone()
        }),
        "dimension"
    );
    assert_eq!(
        field(BedSpec {
            grains: 0,
            ..s.clone()
        }),
        "grains"
    );
    assert_eq!(
        field(BedSpec {
            width: -1.0,
            ..s.clone()
        }),
        "width"
    );
    assert_eq!(
        field(BedSpec {
            gravity: 0.0,
            ..s.clone()
        }),
        "gravity"
    );
    assert_eq!(
        field(BedSpec {
            density: f64::NAN,
            ..s.clone()
        }),
        "density"
    );
    assert_eq!(
        field(BedSpec {
            law: contact_laws::LawSpec { mu: -1.0, ..s.law },
            ..s.clone()
        }),
        "law.mu"
    );
    assert_eq!(
        field(BedSpec {
            sizes: SizeDistribution::Bidisperse {
                diameter: 1.0,
                ratio: 0.5,
                small_fraction: 0.5
            },
            ..s.clone()
        }),
        "sizes.ratio"
    );
    assert_eq!(
        field(BedSpec {
            protocol: bed_prep::Protocol {
                dt_fraction: 0.5,
                ..s.protocol.clone()
            },
            ..s.clone()
        }),
        "protocol.dt_fraction"
    );
    // Below 1 the damp phase would demand more than the static criterion.
    assert_eq!(
        field(BedSpec {
            protocol: bed_prep::Protocol {
                damp_factor: 0.5,
                ..s.protocol.clone()
            },
            ..s.clone()
        }),
        "protocol.damp_factor"
    );
    // A rattler bound below the load-bearing one would make the criterion
    // depend on which group the fastest grain is in.
    assert_eq!(
        field(BedSpec {
            protocol: bed_prep::Protocol {
                rattler_speed_threshold: 0.5 * s.protocol.speed_threshold,
                ..s.protocol.clone()
            },
            ..s.clone()
        }),
        "protocol.rattler_speed_threshold"
    );
    assert_eq!(
        field(BedSpec {
            dimension: 3,
            depth: 0.0,
            ..s.clone()
        }),
        "depth"
    );
    // A depth in 2D would only change the cache key: refused, not ignored.
    assert_eq!(
        field(BedSpec {
            dimension: 2,
            depth: 20.0,
            ..s.clone()
        }),
        "depth"
    );
    // Unknown fields in a spec file are refused.
    let json = serde_json::to_string(&s)
        .unwrap()
        .replacen("\"width\"", "\"widht\"", 1);
    assert!(
        serde_json::from_str::<BedSpec>(&json)
            .unwrap_err()
            .to_string()
            .contains("widht")
    );
}

#[test]
fn specs_round_trip_through_json_exactly() {
    // Regression: serde_json without `float_roundtrip` may parse a float one
    // ulp off, which made cached beds fail the spec comparison at random.
    let mut x = 0.123_456_789_f64;
    for _ in 0..2000 {
        x = (x * 3.987_654_321).fract() + 1e-3;
        let spec = BedSpec {
            width: 10.0 + 100.0 * x,
            gravity: x,
            law: contact_laws::LawSpec {
                gamma_n: 19.0 + x / 3.0,
                modulus: 785.0 * (1.0 + x),
                ..BedSpec::paper_2d(10).law
            },
            ..BedSpec::paper_2d(100)
        };
        let back: BedSpec = serde_json::from_str(&serde_json::to_string(&spec).unwrap()).unwrap();
        assert_eq!(back, spec);
    }
}

/// The CRC of bed files, eight bytes at a time, against the one-byte-at-a-time
/// definition (reflected, polynomial 0xEDB88320) on arbitrary bytes: every
/// length from 0 to 64 is drawn, so every remainder after the whole eights
/// is met.
mod crc {
    use proptest::prelude::*;

    fn bytewise(bytes: &[u8]) -> u32 {
        let mut crc = 0xFFFF_FFFFu32;
        for &b in bytes {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    0xEDB8_8320 ^ (crc >> 1)
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    proptest! {
        #[test]
        fn crc32_is_the_bytewise_crc(bytes in proptest::collection::vec(any::<u8>(), 0..64)) {
            prop_assert_eq!(bed_prep::file::crc32(&bytes), bytewise(&bytes));
        }
    }

    #[test]
    fn crc32_check_values() {
        assert_eq!(bed_prep::file::crc32(b""), 0);
        assert_eq!(bed_prep::file::crc32(b"123456789"), 0xCBF4_3926);
        let long: Vec<u8> = (0..10_007u32).map(|k| (k * 31 % 251) as u8).collect();
        assert_eq!(bed_prep::file::crc32(&long), bytewise(&long));
    }
}
