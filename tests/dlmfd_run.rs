//! `octograin run` on a DLM/FD case file (`cases/dlmfd_demo.toml`: a fixed sphere at
//! Re 20 in the Gerris deck's box, 8 cells per diameter, to t = 6 D/U).
//!
//! Reference: Clift, Grace & Weber 1978 (VALIDATION.md §1), C_D(20) = 2.715, with
//! the gate `dlmfd::validate` states for this box and resolution (`validate
//! sphere-re20 --quick`: 10 % on 8 cells/D, a mesh too coarse to be accurate; the
//! 2 % gate is the wide-box study's). The run must also write what a flow run
//! writes (VTKHDF series, monitor) and the per-particle force series, and report
//! the Uzawa iterations per step and the DLM/FD share of the step time.

use std::path::Path;
use std::process::Command;

/// Clift, Grace & Weber's correlation for Re ≤ 20 (VALIDATION.md §1).
fn clift_low(re: f64) -> f64 {
    24.0 / re * (1.0 + 0.1315 * re.powf(0.82 - 0.05 * re.log10()))
}

#[test]
fn demo_case_runs_and_its_drag_is_near_clift() {
    let out = std::env::temp_dir().join(format!("octograin_dlmfd_demo_{}", std::process::id()));
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/dlmfd_demo.toml");
    let ran = Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["run", "--json", "--no-progress", "--out"])
        .arg(&out)
        .arg(&case)
        .output()
        .expect("the octograin binary runs");
    let stderr = String::from_utf8_lossy(&ran.stderr);
    assert!(ran.status.success(), "run failed:\n{stderr}");
    let doc: serde_json::Value = serde_json::from_slice(&ran.stdout).expect("JSON summary");
    let p = &doc["particles"][0];
    let cd = p["drag_coefficient"]
        .as_f64()
        .expect("a sphere in a stream has a C_D");
    let re = p["reynolds"].as_f64().unwrap();
    assert!((re - 20.0).abs() < 1e-9, "Re = U d / nu = {re}");
    let reference = clift_low(re);
    assert!(
        (reference - 2.715).abs() < 1e-3,
        "VALIDATION.md's [D] value"
    );
    assert!(
        cd.is_finite() && (cd - reference).abs() <= 0.10 * reference,
        "C_D {cd} against Clift {reference}"
    );
    // the figures the issue asks for
    let uzawa = doc["uzawa_iterations_per_step"].as_f64().unwrap();
    let share = doc["dlmfd_share"].as_f64().unwrap();
    assert!(uzawa > 0.0, "uzawa iterations per step {uzawa}");
    assert!(share > 0.0 && share < 1.0, "DLM/FD share {share}");
    let steps = doc["steps"].as_u64().unwrap();
    assert!((doc["time"].as_f64().unwrap() - 6.0).abs() < 1e-9);
    // one row per step and particle, as many as the steps
    let csv = std::fs::read_to_string(doc["particles_csv"].as_str().unwrap()).unwrap();
    assert_eq!(
        csv.lines().count() as u64,
        steps + 1,
        "header + one row per step"
    );
    let series = doc["series"].as_str().expect("snapshots requested");
    assert!(Path::new(series).is_file(), "{series}");
    assert!(Path::new(doc["monitor_csv"].as_str().unwrap()).is_file());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn check_prints_the_surface_refined_mesh() {
    // the starting mesh of a DLM/FD case is refined to the sphere's surface: its
    // finest cell is D / 8 (8 cells per diameter, D = 1)
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/dlmfd_demo.toml");
    let ran = Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["check", "--json"])
        .arg(&case)
        .output()
        .unwrap();
    assert!(ran.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&ran.stdout).unwrap();
    assert_eq!(doc["mesh"]["finest_cell"].as_f64(), Some(0.125));
}
