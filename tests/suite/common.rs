//! What the integration tests share: a fresh scratch folder per test, and the
//! options of a run that writes into one.

use octograin::run::RunOptions;
use std::path::{Path, PathBuf};

/// A new, empty folder for test `name` of `module` under cargo's scratch space (the
/// process id keeps concurrent runs of the suite apart).
pub fn scratch(module: &str, name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("{module}_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A fresh folder for one test (`scratch`), removed when the test passes, kept for
/// inspection when it fails.
pub struct Scratch(PathBuf);

impl Scratch {
    pub fn new(module: &str, name: &str) -> Scratch {
        Scratch(scratch(module, name))
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// The options of a quiet run of the case `case_path` into `out`, resumed from
/// `restart` when given.
pub fn run_options(case_path: &str, out: &Path, restart: Option<PathBuf>) -> RunOptions {
    RunOptions {
        out_dir: Some(out.to_path_buf()),
        restart,
        progress: false,
        case_path: case_path.into(),
    }
}

/// `octograin validate STUDY --quick --json` on one thread: the value and the
/// reference of its figure of `metric` whose name ends in `row`.
pub fn quick_figure(study: &str, metric: &str, row: &str) -> (f64, f64) {
    let ran = std::process::Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["validate", study, "--quick", "--json"])
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("the octograin binary runs");
    assert!(
        ran.status.success(),
        "{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    let f = figure_in(&ran.stdout, metric, row);
    (
        f["value"].as_f64().unwrap(),
        f["reference"].as_f64().unwrap(),
    )
}

/// The figure of `metric` whose name ends in `row` in a `validate --json`
/// report (`stdout`).
pub fn figure_in(stdout: &[u8], metric: &str, row: &str) -> serde_json::Value {
    let doc: serde_json::Value = serde_json::from_slice(stdout).unwrap();
    doc["figures"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["metric"] == metric && f["name"].as_str().unwrap().ends_with(row))
        .unwrap_or_else(|| panic!("a figure of {metric} at {row}"))
        .clone()
}
