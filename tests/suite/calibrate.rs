//! `octograin calibrate`'s micro side: a random array of fixed spheres run to
//! steady state; a calibration refused when its meso case is of another fluid,
//! grid, kernel or closure; a meso run refused on an empty bin.
//!
//! Reference (exact): in a periodic box at steady state the spheres hold the
//! whole driving force, Σ_p F_p = ρ_f f V (the fluid's momentum balance: no
//! walls, no net flux through the periodic sides), up to the unsteadiness the
//! stop rule leaves, ρ_f ε V dU/dt. The array is the first of
//! tests/cases/good/calibrate_every_key.toml (16 spheres at φ = 0.2, 4 cells
//! per diameter, steady to 1e-3 over L²/(100 ν)).

use octograin::parallel::Comm;
use octograin::setup::calibrate::{arrays, filter};
use octograin::studies::calibrate::array;
use std::path::Path;

const EVERY_KEY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/cases/good/calibrate_every_key.toml"
);

#[test]
fn the_spheres_hold_the_driving_force_at_steady_state() {
    let case = octograin::setup::load(Path::new(EVERY_KEY)).unwrap();
    let runs = arrays(&case, EVERY_KEY).unwrap();
    let fp = filter(&case, EVERY_KEY).unwrap();
    let k = case.calibrate.as_ref().unwrap();
    let r = &runs[0];
    let sm = array::Sampling::of(k);
    let res = array::run(&Comm::Serial, "calibrate_every_key", r, &sm, &fp, None).unwrap();
    assert_eq!(res.steady, 1, "steady before flow.end_time");
    let held: f64 = res.spheres.iter().map(|s| s[3]).sum();
    let rho = case.dlmfd.as_ref().unwrap().fluid_density;
    let driving = rho * r.body_force * 0.004f64.powi(3);
    let rel = (held - driving) / driving;
    // the stop rule leaves |ΔU/U| < 1e-3 over the window: a residual of that order
    assert!(
        rel.abs() < 2e-3,
        "Σ F = {held:e} against ρ f V = {driving:e} ({rel:+.2e})"
    );
    // every sphere sees fluid and a slip along the driving
    for s in &res.spheres {
        assert!(s[6] > 0.0 && s[6] < 1.0 && s[7] > 0.0, "{s:?}");
    }
}

/// A calibration whose meso case is of other grains stops before any run,
/// naming the key and the fluid's viscosity.
#[test]
fn a_meso_case_of_another_fluid_or_grid_is_refused() {
    let text = std::fs::read_to_string(EVERY_KEY).unwrap();
    let meso = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cases/good/twel_calibrated.toml"
    );
    let text = text.replace("nu = 1e-6", "nu = 1.2e-6").replace(
        "meso_case = \"twel_calibrated.toml\"",
        &format!("meso_case = {meso:?}"),
    );
    let dir = std::env::temp_dir().join(format!("octograin-calibrate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("other_grains.toml");
    std::fs::write(&path, text).unwrap();
    let e = octograin::studies::calibrate::run(&Comm::Serial, &path, &dir.join("out"), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("calibrate.meso_case") && e.contains("flow.nu"),
        "{e}"
    );
    assert!(!dir.join("out").exists(), "nothing written");
    // meso cells of another width, another kernel
    let text = std::fs::read_to_string(EVERY_KEY).unwrap().replace(
        "meso_case = \"twel_calibrated.toml\"",
        &format!("meso_case = {meso:?}"),
    );
    for (from, to, says) in [
        (
            "filter_width = 2.0",
            "filter_width = 1.0",
            "meso cells of 2 d",
        ),
        ("kernel_width = 0.5", "kernel_width = 0.6", "kernel"),
        (
            "closure = \"tenneti_2011\"",
            "closure = \"beetstra_2007\"",
            "closure",
        ),
    ] {
        std::fs::write(&path, text.replace(from, to)).unwrap();
        let e = octograin::studies::calibrate::run(&Comm::Serial, &path, &dir.join("out"), None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("calibrate.meso_case") && e.contains(says),
            "{from}: {e}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A meso run whose grains meet a bin of the calibration with no samples stops,
/// naming the grain and the row (tests/cases/good/twel_calibrated.toml: two of
/// its four rows have none).
#[test]
fn a_meso_run_on_an_empty_bin_stops() {
    let case = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cases/good/twel_calibrated.toml"
    );
    let out = std::env::temp_dir().join(format!("octograin-empty-bin-{}", std::process::id()));
    let ran = std::process::Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["run", case, "--no-progress", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&ran.stderr);
    assert!(!ran.status.success(), "the run went on: {stderr}");
    assert!(
        stderr.contains("has no samples") && stderr.contains("grain"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&out).ok();
}

/// A record in the checkpoint folder made of another run under the same name
/// (here: another steady test) is refused, naming the file and both runs.
#[test]
fn a_record_of_another_run_is_refused() {
    use octograin::studies::dlmfd::session::Checkpointing;
    let case = octograin::setup::load(Path::new(EVERY_KEY)).unwrap();
    let runs = arrays(&case, EVERY_KEY).unwrap();
    let fp = filter(&case, EVERY_KEY).unwrap();
    let k = case.calibrate.as_ref().unwrap();
    let dir = std::env::temp_dir().join(format!("octograin-records-{}", std::process::id()));
    let plan = Checkpointing {
        dir: dir.clone(),
        minutes: 0.0,
        steps: 0,
        stop_after: 0,
        from: None,
        rerun_stale: false,
    };
    let sm = array::Sampling::of(k);
    let r = &runs[0];
    array::run(&Comm::Serial, "every_key", r, &sm, &fp, Some(&plan)).unwrap();
    // the finished run keeps its record, not its checkpoint
    for f in std::fs::read_dir(&dir).unwrap() {
        let p = f.unwrap().path();
        if p.to_string_lossy().ends_with(".ckpt.h5") {
            std::fs::remove_file(p).unwrap();
        }
    }
    let other = array::Sampling {
        steady: 2.0 * sm.steady,
        ..sm
    };
    let e = array::run(&Comm::Serial, "every_key", r, &other, &fp, Some(&plan))
        .expect_err("the record of another run")
        .to_string();
    assert!(
        e.contains("every_key-0-seed7") && e.contains("record of another run"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
