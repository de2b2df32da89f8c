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
