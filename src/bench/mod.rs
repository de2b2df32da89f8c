//! Benchmarks behind `octograin bench NAME`: each prints one JSON object per case
//! (rank 0), then a summary line. Timings are never asserted in tests: these
//! machines are noisy, and speed is reported against a peer run in the same script
//! (`scripts/bench_poisson.sh` runs Gerris beside this).

pub mod dem;

pub mod navier_stokes;
pub mod poisson;

use crate::error::Error;
use multigrid::Params;
use octree::{Domain, Tree};
use parallel::Comm;

/// Run benchmark `name`; `quick` runs the small variant, `case` only the case
/// of that name.
pub fn run(
    comm: &Comm,
    name: &str,
    quick: bool,
    json: bool,
    case: Option<&str>,
) -> Result<(), Error> {
    parallel::pool::on_this_thread(0, || run_here(comm, name, quick, json, case))
}

fn run_here(
    comm: &Comm,
    name: &str,
    quick: bool,
    json: bool,
    case: Option<&str>,
) -> Result<(), Error> {
    match name {
        "poisson" if case.is_some() => Err(Error::UnknownBenchCase(
            name.into(),
            case.unwrap_or_default().into(),
            "none: its meshes are built one from the other".into(),
        )),
        "poisson" => run_poisson(comm, quick, json),
        "navier-stokes" => run_navier_stokes(comm, quick, json, case),
        other => Err(Error::UnknownBench(other.to_string())),
    }
}

fn emit(comm: &Comm, json: bool, r: &poisson::Record) {
    if !comm.is_root() {
        return;
    }
    if json {
        println!("{}", serde_json::to_string(r).expect("record serialises"));
    } else {
        println!(
            "{:<10} {:>9} cells  {:>2} V-cycles  x{:<6.1} per cycle  L2 {:.3e}  max {:.3e}  {:.3} us/cell/cycle  {:.3} us/cell/decade  {:.0} B/cell  flux sum {:.1e}  checksum {}",
            r.mesh, r.cells, r.v_cycles, r.residual_factor, r.l2_error, r.linf_error, r.us_per_cell_per_cycle, r.us_per_cell_per_decade, r.bytes_per_cell, r.flux_sum_relative, r.checksum
        );
    }
}

fn run_poisson(comm: &Comm, quick: bool, json: bool) -> Result<(), Error> {
    let params = Params {
        tolerance: 1e-10,
        ..Params::default()
    };
    let (uniform, shell_base) = if quick {
        (3..=5u8, 2u8)
    } else {
        (5..=7u8, 3u8)
    };
    let mut uni = Vec::new();
    for l in uniform {
        let t = Tree::uniform(Domain::unit_cube(), l);
        let r = poisson::measure(comm, &format!("uniform{}", 1 << l), &t, &params)?;
        emit(comm, json, &r);
        uni.push(r);
    }
    let mut shell = Vec::new();
    let mut t = poisson::shell_mesh(shell_base);
    for s in 0..3 {
        let r = poisson::measure(comm, &format!("shell{s}"), &t, &params)?;
        emit(comm, json, &r);
        shell.push(r);
        if s < 2 {
            t = poisson::refined_once(&t);
        }
    }
    let orders = |v: &[poisson::Record]| {
        let n = v.len();
        (
            poisson::order(v[n - 2].l2_error, v[n - 1].l2_error),
            poisson::order(v[n - 2].linf_error, v[n - 1].linf_error),
        )
    };
    let (ul2, uinf) = orders(&uni);
    let (sl2, sinf) = orders(&shell);
    if comm.is_root() {
        let summary = serde_json::json!({
            "order_l2": ul2.min(sl2),
            "order_linf": uinf.min(sinf),
            "uniform": {"order_l2": ul2, "order_linf": uinf},
            "adapted": {"order_l2": sl2, "order_linf": sinf},
        });
        println!("{summary}");
    }
    Ok(())
}

fn run_navier_stokes(
    comm: &Comm,
    quick: bool,
    json: bool,
    only: Option<&str>,
) -> Result<(), Error> {
    use navier_stokes::Adaptive;
    let cases: Vec<(String, u8, bool, Option<Adaptive>)> = if quick {
        vec![
            ("uniform16".into(), 4, false, None),
            ("band16+32".into(), 4, true, None),
            (
                "adaptive8-32".into(),
                4,
                false,
                Some(Adaptive {
                    every: 5,
                    tolerance: 0.01,
                    min: 3,
                    max: 5,
                }),
            ),
        ]
    } else {
        vec![
            ("uniform64".into(), 6, false, None),
            ("uniform128".into(), 7, false, None),
            ("band64+128".into(), 6, true, None),
            (
                "adaptive32-128".into(),
                6,
                false,
                Some(Adaptive {
                    every: 5,
                    tolerance: 0.002,
                    min: 5,
                    max: 7,
                }),
            ),
        ]
    };
    if let Some(o) = only {
        if !cases.iter().any(|c| c.0 == o) {
            let names: Vec<&str> = cases.iter().map(|c| c.0.as_str()).collect();
            return Err(Error::UnknownBenchCase(
                "navier-stokes".into(),
                o.into(),
                names.join(", "),
            ));
        }
    }
    for (name, level, band, adaptive) in cases {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        let r = navier_stokes::measure_adaptive(
            comm,
            &name,
            navier_stokes::mesh(level, band),
            20,
            adaptive,
        )?;
        if comm.is_root() {
            if json {
                println!("{}", serde_json::to_string(&r).expect("record serialises"));
            } else {
                println!(
                    "{:<12} {:>9} cells  {} steps  {:.3} us/cell/step  {:.3e} cells*steps/s/core  {:.0} B/cell  KE {:.6e}  max div {:.1e}  checksum {}",
                    r.mesh, r.cells, r.steps, r.us_per_cell_per_step, r.cells_steps_per_s_per_core, r.bytes_per_cell, r.kinetic_energy, r.max_divergence, r.checksum
                );
                for (s, t) in &r.stages {
                    println!("    {s:<12} {t:>8.3} s");
                }
            }
        }
    }
    Ok(())
}
