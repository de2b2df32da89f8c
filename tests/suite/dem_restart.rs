//! DEM checkpoint restart (reference: exact — a run restarted from a checkpoint must
//! continue bit for bit like the uninterrupted run, in a closed box and in one
//! periodic along x and y, where grains are wrapped into the box at the rebuilds;
//! `tests/mpi/dem_ranks.sh` also restarts a 1-rank checkpoint on 2 ranks).

use octograin::parallel::Comm;
use octograin::run::dem::run_dem;
use octograin::run::RunOptions;
use std::path::{Path, PathBuf};

const CASE: &str = r#"
version = 1
[domain]
roots = [1, 1, 1]
root_size = 0.01
[dem]
end_time = 0.02
seed = 5
[dem.contact]
model = "hooke/history"
contact_time = 4e-4
restitution = 0.5
friction = 0.5
[[dem.walls]]
type = "domain"
[[dem.insert]]
shape = "sphere"
count = 60
radius = 5e-4
lo = [0.0, 0.0, 0.0]
hi = [0.01, 0.01, 0.006]
method = "random"
velocity_jitter = 0.1
[[dem.insert]]
shape = "cube"
edge = 0.001
count = 8
lo = [0.0, 0.0, 0.006]
hi = [0.01, 0.01, 0.01]
spacing = 0.0025
[output]
every = 0
checkpoint_every = 800
"#;

fn opts(out: &Path, restart: Option<PathBuf>) -> RunOptions {
    crate::common::run_options("dem_restart.toml", out, restart)
}

#[test]
fn restart_continues_bit_for_bit() {
    restart_matches(CASE, "closed");
}

#[test]
fn periodic_restart_continues_bit_for_bit() {
    // thrown fast sideways, grains cross the periodic sides between rebuilds
    let case = CASE
        .replace(
            "root_size = 0.01\n",
            "root_size = 0.01\nperiodic = [true, true, false]\n",
        )
        .replace("velocity_jitter = 0.1", "velocity_jitter = 0.5");
    assert!(case.contains("periodic") && case.contains("0.5\n"));
    restart_matches(&case, "periodic");
}

fn restart_matches(case: &str, name: &str) {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dem_restart_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let c = octograin::setup::parse(case, "dem_restart.toml").unwrap();
    let comm = Comm::Serial;
    let whole = run_dem(&comm, &c, &opts(&out, None)).unwrap();
    assert!(
        whole.steps > 1600,
        "two checkpoints before the end: {}",
        whole.steps
    );
    let ck = out.join("dem_restart_000800.dem.ckpt");
    assert!(ck.is_file());
    let again = run_dem(&comm, &c, &opts(&out, Some(ck))).unwrap();
    assert_eq!(again.steps, whole.steps);
    assert_eq!(again.time.to_bits(), whole.time.to_bits());
    assert_eq!(again.checksum, whole.checksum);
    // A corrupt checkpoint is refused with its name.
    let bad = out.join("bad.dem.ckpt");
    std::fs::write(&bad, [0u8; 40]).unwrap();
    let e = run_dem(&comm, &c, &opts(&out, Some(bad)))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.dem.ckpt") && e.contains("not a DEM checkpoint"),
        "{e}"
    );
}
