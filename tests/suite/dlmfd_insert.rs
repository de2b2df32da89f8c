//! Particles placed by `[[dlmfd.insert]]` and a floor that lets the fluid
//! through (`tests/cases/good/dlmfd_bed_short.toml`: 18 spheres on a lattice,
//! 4 cubes at random, thrown down at 0.2 m/s onto an inlet).
//!
//! Reference: exact — the insertion's rules (the counts, shapes and sizes
//! asked, every particle free, inside its region, clear of the others: the
//! lattice's pitch 1.3 d between neighbours), and a plane the DEM holds the
//! particles above: a sphere of the first layer, arriving at no more than its
//! thrown speed v₀ = 0.22 m/s (0.2 and the jitter), overlaps the floor by at
//! most v₀ t_c/π (the undamped linear spring's amplitude, t_c = 1 ms: 70 µm),
//! where without the inlet as a contact plane the lowest layer would have
//! fallen 2 mm through it in the run's 10 ms.

use octograin::dlmfd::Motion;
use std::path::Path;
use std::process::Command;

const CASE: &str = "tests/cases/good/dlmfd_bed_short.toml";

#[test]
fn inserted_particles_are_free_clear_and_where_asked() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(CASE);
    let case = octograin::setup::load(&path).unwrap();
    let s = octograin::setup::dlmfd::build(&case, CASE).unwrap();
    let ps = &s.particles;
    assert_eq!(ps.len(), 22);
    assert!(ps.iter().all(|p| p.motion == Motion::Free));
    let (spheres, cubes) = ps.split_at(18);
    assert!(spheres
        .iter()
        .all(|p| p.shape.is_sphere() && p.radius == 5e-4));
    assert!(cubes.iter().all(|p| !p.shape.is_sphere()));
    for p in spheres {
        let z = p.centre[2];
        assert!((1e-4 + 5e-4..=2.5e-3 - 5e-4).contains(&z), "{:?}", p.centre);
        assert!(p.velocity[2] < -0.17, "thrown down: {:?}", p.velocity);
    }
    for p in cubes {
        assert!(p.centre[2] >= 3e-3 && p.centre[2] <= 6e-3, "{:?}", p.centre);
    }
    for (i, a) in ps.iter().enumerate() {
        for b in &ps[i + 1..] {
            let d: f64 = (0..3)
                .map(|k| (a.centre[k] - b.centre[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(
                d >= a.bounding_radius() + b.bounding_radius() - 1e-12,
                "{:?} and {:?} overlap",
                a.centre,
                b.centre
            );
        }
    }
}

#[test]
fn an_inlet_holds_the_particles_as_a_distributor_plate() {
    let out = std::env::temp_dir().join(format!("octograin_dlmfd_insert_{}", std::process::id()));
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join(CASE);
    let ran = Command::new(env!("CARGO_BIN_EXE_octograin"))
        .args(["run", "--json", "--no-progress", "--out"])
        .arg(&out)
        .arg(&case)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("the octograin binary runs");
    let stderr = String::from_utf8_lossy(&ran.stderr);
    assert!(ran.status.success(), "run failed:\n{stderr}");
    let doc: serde_json::Value = serde_json::from_slice(&ran.stdout).expect("JSON summary");
    let csv = std::fs::read_to_string(doc["particles_csv"].as_str().unwrap()).unwrap();
    let mut lowest = f64::INFINITY;
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[2].parse::<usize>().unwrap() < 9 {
            lowest = lowest.min(f[5].parse::<f64>().unwrap());
        }
    }
    let overlap = 0.22 * 1e-3 / std::f64::consts::PI;
    assert!(
        lowest >= 5e-4 - overlap,
        "a sphere of the first layer at z = {lowest}, below r - v0 t_c / pi = {}",
        5e-4 - overlap
    );
    let _ = std::fs::remove_dir_all(&out);
}
