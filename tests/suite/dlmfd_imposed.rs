//! Imposed (prescribed) motion of DLM/FD particles through `octograin run`.
//!
//! Galilean invariance (reference: exact — the Navier–Stokes equations are
//! invariant under a change to a frame in uniform translation, and a periodic box
//! maps onto itself): a sphere translating at U = −1 through fluid at rest
//! (`tests/cases/good/dlmfd_galilean_moving.toml`) and the same sphere fixed in
//! fluid started at u = +1 (`dlmfd_galilean_fixed.toml`) are one flow seen from two
//! frames, so the drag on the sphere is the same at every time. Compared: the
//! mean drag over 1 ≤ t ≤ 2 (D/U), within 3 % (what is left is the moving body's
//! discretisation: the constraint held at the start-of-step position, the points
//! rebuilt on a moving mesh). The moving body's surface must stay in cells of the
//! surface level all along (the run adapts as it nears the edge of its shell).
//!
//! A path into a wall or into another particle stops the run with an error naming
//! the particle and the side or the other particle.
//!
//! The added inertia of an imposed body (reference: exact — the unsteady Stokes
//! force on an oscillating sphere, Landau & Lifshitz §24 problem 5, `dlmfd::
//! oscillating`): `validate oscillating-sphere --quick` (4 cells/D, 3 periods, about
//! 15 s) fits F = −C_in U − C_out dU/dt. The reported force includes ρ_f V dU/dt
//! (`coupling`), which moves C_out by ρ_f V, half of the exact C_out = 2 ρ_f V:
//! with it, C_out must be nearer the exact value than without it (the fit of the
//! same run with the term taken out) and within a quarter of it (half the term:
//! the term missing gives +36 %, counted twice −64 %, reversed +86 %; −14 %
//! measured, the first-order time error of dt = T/200), and C_in within 10 % (the
//! in-phase drag on this coarse mesh; +2 % measured).

use std::path::{Path, PathBuf};
use std::process::Command;

fn case(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/cases/good/{name}.toml"))
}

/// The JSON summary of `octograin run` on `name`, and the (t, fx) rows of its
/// particle 0.
fn run(name: &str) -> (serde_json::Value, Vec<(f64, f64)>) {
    let out = std::env::temp_dir().join(format!("octograin_{name}_{}", std::process::id()));
    let ran = Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["run", "--json", "--no-progress", "--out"])
        .arg(&out)
        .arg(case(name))
        .output()
        .expect("the octograin binary runs");
    assert!(
        ran.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&ran.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&ran.stdout).unwrap();
    let csv = std::fs::read_to_string(doc["particles_csv"].as_str().unwrap()).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |k: &str| head.iter().position(|h| *h == k).unwrap();
    let (t, p, fx) = (col("time"), col("particle"), col("fx"));
    let rows = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| r[p] == "0")
        .map(|r| (r[t].parse().unwrap(), r[fx].parse().unwrap()))
        .collect();
    let _ = std::fs::remove_dir_all(&out);
    (doc, rows)
}

fn mean_after(rows: &[(f64, f64)], t0: f64) -> f64 {
    let late: Vec<f64> = rows.iter().filter(|r| r.0 > t0).map(|r| r.1).collect();
    assert!(
        late.len() >= 10,
        "too few steps after t = {t0}: {}",
        late.len()
    );
    late.iter().sum::<f64>() / late.len() as f64
}

#[test]
fn a_translating_sphere_feels_the_drag_of_the_fixed_one_in_the_stream() {
    let (moving, fm) = run("dlmfd_galilean_moving");
    let (fixed, ff) = run("dlmfd_galilean_fixed");
    // the moving sphere went from x = 3 to x = 3 - U t, exactly
    let t = moving["time"].as_f64().unwrap();
    let x = moving["particles"][0]["centre"][0].as_f64().unwrap();
    assert!(
        (t - 2.0).abs() < 1e-12 && (x - (3.0 - t)).abs() < 1e-12,
        "x {x} at t {t}"
    );
    assert_eq!(fixed["particles"][0]["centre"][0].as_f64(), Some(3.0));
    // and its surface stayed resolved
    assert!(moving["adapts"].as_u64().unwrap() >= 4);
    assert_eq!(moving["stencil_level_min"], moving["surface_level"]);
    let (a, b) = (mean_after(&fm, 1.0), mean_after(&ff, 1.0));
    assert!(b > 0.0, "the fixed sphere is pushed along the stream: {b}");
    let rel = (a - b).abs() / b;
    assert!(
        rel < 0.03,
        "mean drag moving {a} against fixed {b}: {rel:.4}"
    );
}

/// The stderr of `octograin run` on `name`, which must fail with an error (not a panic).
fn run_error(name: &str) -> String {
    let out = std::env::temp_dir().join(format!("octograin_{name}_{}", std::process::id()));
    let ran = Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["run", "--no-progress", "--out"])
        .arg(&out)
        .arg(case(name))
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let err = String::from_utf8_lossy(&ran.stderr).into_owned();
    assert!(!ran.status.success() && !err.contains("panicked"), "{err}");
    err
}

#[test]
fn a_path_into_a_wall_stops_the_run_with_a_clear_error() {
    let err = run_error("dlmfd_imposed_into_wall");
    assert!(
        err.contains("imposed particle 0") && err.contains("side of the domain on axis 2"),
        "{err}"
    );
}

#[test]
fn a_path_into_another_particle_stops_the_run_with_a_clear_error() {
    let err = run_error("dlmfd_imposed_into_sphere");
    assert!(
        err.contains("imposed particle 1") && err.contains("runs into particle 0"),
        "{err}"
    );
}

#[test]
fn the_added_inertia_brings_the_oscillating_sphere_to_the_stokes_force() {
    let ran = Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["validate", "oscillating-sphere", "--quick", "--json"])
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("the octograin binary runs");
    assert!(
        ran.status.success(),
        "{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&ran.stdout).unwrap();
    let get = |metric: &str| {
        let f = doc["figures"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["metric"] == metric)
            .unwrap_or_else(|| panic!("no figure {metric}"));
        let (v, r) = (
            f["value"].as_f64().unwrap(),
            f["reference"].as_f64().unwrap(),
        );
        (v, r)
    };
    let (c_out, exact) = get("C_out (added mass and Basset)");
    let (bare, _) = get("C_out without the added inertia rho_f V dU/dt");
    assert!(
        (c_out - exact).abs() < (bare - exact).abs() && (c_out - exact).abs() < 0.25 * exact,
        "C_out {c_out} with the added inertia, {bare} without, exact {exact}"
    );
    let (c_in, exact_in) = get("C_in (in-phase drag, F = -C_in U - C_out dU/dt)");
    assert!(
        ((c_in - exact_in) / exact_in).abs() < 0.1,
        "C_in {c_in}, exact {exact_in}"
    );
}
