//! The good and bad case files of `tests/cases` (and the shipped `cases/`).
//!
//! Every good file must load. Every bad file states, on its first line
//! (`# expect: <text>`), a piece of the error it must produce — usually
//! `:<line>: key '<key>' ... allowed <range>` — and must produce it both from the
//! library (`case::load`) and from the binary (`octograin check`), which must exit
//! with 2, print the error on stderr, and not panic.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

fn toml_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

fn expectation(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let first = text.lines().next().unwrap_or("");
    first
        .strip_prefix("# expect: ")
        .unwrap_or_else(|| {
            panic!(
                "{}: the first line must be `# expect: <error text>`",
                path.display()
            )
        })
        .trim()
        .to_string()
}

/// What one run of the binary printed.
struct Ran {
    code: Option<i32>,
    stdout: Vec<u8>,
    stderr: String,
}

/// The binary as a user runs it, which must not panic.
fn octograin<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Ran {
    let out = Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(args)
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .output()
        .expect("the octograin binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let shown: Vec<_> = args.iter().map(|a| a.as_ref().to_string_lossy()).collect();
    assert!(
        !stderr.contains("panicked"),
        "octograin {shown:?} panicked:\n{stderr}"
    );
    Ran {
        code: out.status.code(),
        stdout: out.stdout,
        stderr,
    }
}

#[test]
fn good_case_files_load() {
    let files: Vec<PathBuf> = toml_files("tests/cases/good")
        .into_iter()
        .chain(toml_files("cases"))
        .collect();
    assert!(
        files.len() >= 4,
        "expected at least 3 good files and the demo, found {files:?}"
    );
    for f in files {
        if let Err(e) = octograin::setup::load(&f) {
            panic!("{} should load: {e}", f.display());
        }
    }
}

#[test]
fn bad_case_files_fail_with_their_stated_error() {
    let files = toml_files("tests/cases/bad");
    assert!(
        files.len() >= 12,
        "expected at least 12 bad files, found {}",
        files.len()
    );
    for f in files {
        let expect = expectation(&f);
        match octograin::setup::load(&f) {
            Ok(_) => panic!("{} should fail with {expect:?}, but loaded", f.display()),
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.starts_with(&f.display().to_string()),
                    "the error must name the file: {msg}"
                );
                assert!(
                    msg.contains(&expect),
                    "{}:\n  error {msg:?}\n  should contain {expect:?}",
                    f.display()
                );
            }
        }
    }
}

#[test]
fn check_command_refuses_bad_case_files_without_panicking() {
    for f in toml_files("tests/cases/bad") {
        let expect = expectation(&f);
        let name = f.display();
        let ran = octograin(&[OsStr::new("check"), f.as_os_str()]);
        let stderr = &ran.stderr;
        assert_eq!(
            ran.code,
            Some(2),
            "{name}: exit code for bad input; stderr:\n{stderr}"
        );
        assert!(
            stderr.contains(&format!("error: {name}:")),
            "{name}: stderr should start the error with the file:\n{stderr}"
        );
        assert!(
            stderr.contains(&expect),
            "{name}: stderr should contain {expect:?}:\n{stderr}"
        );
        assert!(
            ran.stdout.is_empty(),
            "{name}: nothing on stdout for a bad file"
        );
    }
}

#[test]
fn check_command_accepts_good_case_files() {
    for f in toml_files("tests/cases/good")
        .into_iter()
        .chain(toml_files("cases"))
    {
        let ran = octograin(&[OsStr::new("check"), OsStr::new("--json"), f.as_os_str()]);
        assert_eq!(
            ran.code,
            Some(0),
            "{}: check failed:\n{}",
            f.display(),
            ran.stderr
        );
        let doc: serde_json::Value =
            serde_json::from_slice(&ran.stdout).expect("check --json prints JSON");
        assert_eq!(doc["case"]["version"], 1);
    }
}

#[test]
fn other_bad_input_exits_with_2_and_names_the_problem() {
    let ran = octograin(&["check", "/nonexistent/case.toml"]);
    assert_eq!(ran.code, Some(2), "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("error: /nonexistent/case.toml: cannot read the case file"),
        "{}",
        ran.stderr
    );

    let good = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cases/good/minimal.toml");
    let ran = octograin(&["run", good, "--restart", "/nonexistent/ckpt.h5"]);
    assert_eq!(ran.code, Some(2), "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("--restart /nonexistent/ckpt.h5: no such checkpoint file"),
        "{}",
        ran.stderr
    );

    let ran = octograin(&["bench", "nosuch"]);
    assert_eq!(ran.code, Some(2), "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("unknown benchmark 'nosuch': allowed poisson"),
        "{}",
        ran.stderr
    );

    // a calibration's stale records are run again only where they are kept
    let free = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cases/good/calibrate_free.toml"
    );
    let ran = octograin(&["calibrate", free, "--rerun-stale"]);
    assert_eq!(ran.code, Some(2), "{}", ran.stderr);
    assert!(
        ran.stderr.contains("--rerun-stale needs --checkpoint DIR"),
        "{}",
        ran.stderr
    );

    let ran = octograin(&["frobnicate"]);
    assert_eq!(ran.code, Some(2), "{}", ran.stderr);
}
