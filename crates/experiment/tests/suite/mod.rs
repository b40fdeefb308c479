mod carry;
mod shards;
mod store;
mod study_files;

use std::path::PathBuf;

/// A fresh folder for one test.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("experiment-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small study: 300 disks 20 d wide, D = 4, three speeds, two
/// positions, two friction values (12 runs).
pub const SMALL_STUDY: &str = r#"
name = "small"
positions = [0.3, 0.7]
mu = [0.0, 0.5]

[base.bed]
grains = 300
width = 20.0

[base.intruder]
diameter = 4.0

[speed_ratio]
from = 0.05
to = 0.2
count = 3
"#;
