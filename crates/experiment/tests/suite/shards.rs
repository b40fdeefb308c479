//! Shards of a study run at the same time into one store, then a final
//! call, give the table of one unsharded call.

use std::path::Path;

use bed_prep::BedCache;
use experiment::study::{Scale, Study};
use experiment::{Options, RunStore, Shard, run_study, table};

#[test]
fn two_shards_at_once_then_a_final_call_give_the_unsharded_table() {
    let dir = super::tmp("shards");
    let study = Study::from_text(super::SMALL_STUDY, Path::new("small.toml"), Scale::Full).unwrap();
    let cache = BedCache::new(dir.join("beds"));
    let opts = |shard| Options {
        jobs: 1,
        threads: 1,
        shard,
        cache: cache.clone(),
        version: None,
        run_missing: true,
    };
    // One call, no shards.
    let whole = RunStore::new(dir.join("whole"));
    let one = run_study(&study, &whole, &opts(Shard::default()), |_| {}).unwrap();
    assert_eq!(one.rows.len(), study.len());
    // Two shards at once into one store.
    let shared = RunStore::new(dir.join("shared"));
    std::thread::scope(|s| {
        for k in 1..=2 {
            let (study, shared, opts) = (&study, &shared, &opts);
            s.spawn(move || {
                let part = run_study(study, shared, &opts(Shard { k, n: 2 }), |_| {}).unwrap();
                assert_eq!(
                    part.missing(),
                    study.len() / 2,
                    "shard {k} leaves the other half"
                );
            });
        }
    });
    // The final call runs nothing and gives the same table.
    let ran = std::sync::atomic::AtomicUsize::new(0);
    let last = run_study(&study, &shared, &opts(Shard::default()), |_| {
        ran.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    })
    .unwrap();
    assert_eq!(ran.into_inner(), 0, "every run was in the store");
    let strip = |rows: &[table::Row]| {
        let mut rows = rows.to_vec();
        rows.iter_mut().for_each(|r| r.wall_seconds = 0.0);
        table::to_csv(&rows)
    };
    assert_eq!(strip(&last.rows), strip(&one.rows));
    assert_eq!(
        serde_json::to_string(&last.fits).unwrap(),
        serde_json::to_string(&one.fits).unwrap()
    );
    // Read back only: the full store gives the same table, an empty one
    // runs nothing and leaves every run missing.
    let read_only = Options {
        run_missing: false,
        ..opts(Shard::default())
    };
    let kept = run_study(&study, &shared, &read_only, |_| panic!("nothing runs")).unwrap();
    assert_eq!(strip(&kept.rows), strip(&one.rows));
    let empty = RunStore::new(dir.join("empty"));
    let none = run_study(&study, &empty, &read_only, |_| panic!("nothing runs")).unwrap();
    assert_eq!(none.missing(), study.len());
    assert!(none.rows.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}
