//! One micro run of a calibration: a periodic random array of fixed spheres
//! (`setup::calibrate`) driven by a uniform body force f along x, the mean
//! pressure gradient, run to steady state, then seen by the meso model
//! (`calibrate::filter`). Hill, Koch & Ladd (2001) and Tenneti, Garg &
//! Subramaniam (2011) measure their drag laws on the same arrays.
//!
//! Steady: the superficial velocity U = (1/V) ∫ u_x dV (the spheres included,
//! at rest) changed by less than `calibrate.steady` (relative) over the last
//! hundredth of the box's viscous time L²/ν, or `flow.end_time` came first (the
//! record says which). At the end each sphere has its resolved force F (the
//! multiplier sum: the drag and the mean pressure gradient's ρ_f f V_p), and
//! the filtered ε_p and u_p.
//!
//! Free spheres carry their refined shells with them: the mesh adapts whenever
//! one nears the edge of its shell, as in `octograin run`.
//!
//! Checkpointed and resumed as every long study (`dlmfd::session`); a finished
//! run leaves a record with its provenance, from which `calibrate` reports
//! again, the same bits.

pub use super::result::{ArrayResult, SAMPLED};
use crate::setup::calibrate::ArrayRun;
use crate::studies::dlmfd::session::{Checkpointing, Session};
use calibrate::filter::{filter, FilterParams, Filtered, Micro, Spheres};
use dlmfd::checkpoint::hex;
use dlmfd::Dlmfd;
use flow::Flow;
use math::{Real, Vec3};
use parallel::{reduce, Comm};
use std::time::Instant;
use suspension::Contacts;

/// How a run stops and samples (`[calibrate]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampling {
    /// fixed: the steady test's relative change
    pub steady: Real,
    /// free: flow time before the first sample
    pub warmup: Real,
    /// free: samples per sphere
    pub samples: u64,
    /// free: steps between samples
    pub every: u64,
}

impl Sampling {
    pub fn of(k: &case::CalibrateSpec) -> Sampling {
        Sampling {
            steady: k.steady,
            warmup: k.warmup,
            samples: k.samples as u64,
            every: k.sample_every as u64,
        }
    }
}

/// What a checkpoint or record must be of: the array, its driving, the mesh,
/// the stop rule and the filter.
pub fn describe(run: &ArrayRun, sm: &Sampling, f: &FilterParams) -> String {
    let c = &run.case;
    let how = if run.free {
        format!(
            "free from zero volume flux, shells followed, rho_p {}, g {:e}, dt {:e}, warmup {}, {} samples every {} steps",
            c.dlmfd
                .as_ref()
                .and_then(|d| d.particles.first())
                .map_or(0.0, |p| p.density),
            run.gravity,
            c.flow.as_ref().map_or(0.0, |f| f.fixed_dt),
            sm.warmup,
            sm.samples,
            sm.every
        )
    } else {
        format!("steady {}", sm.steady)
    };
    format!(
        "calibration array {}: n {} phi {} seed {} re {} f {:e}, box {:?}x{}, levels {}..{}, nu {}, {}, filter level {} {:?} samples {}",
        run.index,
        run.n,
        run.solid_fraction,
        run.seed,
        run.re_target,
        run.body_force,
        c.domain.roots,
        c.domain.root_size,
        c.mesh.level,
        c.mesh.max_level,
        c.flow.as_ref().map_or(0.0, |f| f.nu),
        how,
        f.level,
        f.projection.kernel,
        f.samples
    )
}

/// The filtered view of every sphere now: (ε_p, u_p) per sphere.
fn seen(
    comm: &Comm,
    flow: &Flow,
    dl: &Dlmfd,
    fp: &FilterParams,
    file: &str,
) -> Result<Filtered, crate::Error> {
    let centre: Vec<Vec3> = dl.particles.iter().map(|p| p.centre).collect();
    let diameter: Vec<Real> = dl.particles.iter().map(|p| 2.0 * p.radius).collect();
    let n_own = flow.n_own();
    let micro = Micro {
        comm,
        tree: &flow.tree,
        part: &flow.part,
        u: [
            &flow.u[0][..n_own],
            &flow.u[1][..n_own],
            &flow.u[2][..n_own],
        ],
    };
    let spheres = Spheres {
        centre: &centre,
        diameter: &diameter,
    };
    filter(&micro, &spheres, fp).map_err(|e| crate::Error::Calibration(format!("{file}: {e}")))
}

/// The resolved force of each sphere at the last step.
fn forces(dl: &Dlmfd) -> Vec<Vec3> {
    let mut force = vec![[0.0; 3]; dl.particles.len()];
    for r in dl.series.iter().rev().take_while(|r| r.step == dl.steps) {
        force[r.particle] = r.force;
    }
    force
}

/// Whether step `step` of a free run is a sample, and which (`dt` fixed).
fn sample_index(sm: &Sampling, dt: Real, step: u64) -> Option<u64> {
    let first = (sm.warmup / dt - 1e-9).ceil().max(0.0) as u64;
    (step >= first && (step - first) % sm.every == 0)
        .then(|| (step - first) / sm.every)
        .filter(|&i| i < sm.samples)
}

/// Run (or resume, or report from its record) the array `run` of the case
/// named `case` (its file stem: the checkpoint is `CASE-INDEX-seedSEED`).
pub fn run(
    comm: &Comm,
    case: &str,
    run: &ArrayRun,
    sm: &Sampling,
    fp: &FilterParams,
    plan: Option<&Checkpointing>,
) -> Result<ArrayResult, crate::Error> {
    let t0 = Instant::now();
    let file = format!("calibrate.runs[{}]", run.index);
    let setup = crate::setup::dlmfd::build(&run.case, &file)?;
    let stem = format!("{case}-{}-seed{}", run.index, run.seed);
    let mut session = Session::new(plan, &stem, describe(run, sm, fp));
    if let Some((mut r, from)) = session.recorded::<ArrayResult>(comm)? {
        r.from_record = Some(from);
        return Ok(r);
    }
    let volume = setup.domain.volume();
    let l = setup.domain.lengths()[0];
    let window = 0.01 * l * l / setup.flow.nu;
    let superficial = |flow: &Flow| {
        let m = &flow.mesh;
        reduce::sum_by(comm, m.n_own(), |i| m.volume(i) * flow.u[0][i]) / volume
    };
    let mut history: Vec<(Real, Real)> = Vec::new();
    let mut sampled: Vec<[Real; 13]> = Vec::new();
    let (mut wall_before, mut finished) = (0.0, false);
    let (mut flow, mut dl) = match session.resume(comm, &setup)? {
        Some(r) => {
            let v = &r.driver;
            history = session
                .driver_words::<2>(v, "history")?
                .into_iter()
                .map(|[t, u]| (t, u))
                .collect();
            if run.free {
                sampled = session.driver_words::<13>(v, "sampled")?;
            }
            let [[wb]] = session.driver_words(v, "wall")?[..] else {
                return Err(session.corrupt("wall").into());
            };
            wall_before = wb;
            finished = v["finished"].as_bool() == Some(true);
            if history.is_empty() {
                return Err(session.corrupt("history").into());
            }
            (r.flow, r.dl)
        }
        None => setup.start(comm)?,
    };
    let resumed = !history.is_empty();
    let mut contacts = match (
        run.free,
        crate::setup::suspension::contacts(&run.case, &setup),
    ) {
        (false, _) => None,
        (true, None) => {
            return Err(crate::Error::Calibration(format!(
                "{file}: a free run needs [dlmfd.contacts]"
            )))
        }
        (true, Some(c)) if resumed && !finished => Some(
            Contacts::resume_beside(&flow, &dl.particles, &c, session.path())
                .map_err(|e| crate::setup::suspension::contacts_error(&file, &e))?,
        ),
        (true, Some(c)) => Some(
            Contacts::new(&flow, &dl.particles, &c)
                .map_err(|e| crate::setup::suspension::contacts_error(&file, &e))?,
        ),
    };
    let driver = |history: &[(Real, Real)], sampled: &[[Real; 13]]| {
        let flat: Vec<Real> = history.iter().flat_map(|&(t, u)| [t, u]).collect();
        let rows: Vec<Real> = sampled.iter().flatten().copied().collect();
        serde_json::json!({
            "history": hex(&flat),
            "sampled": hex(&rows),
            "wall": hex(&[wall_before + t0.elapsed().as_secs_f64()]),
        })
    };
    let is_steady = |history: &[(Real, Real)]| {
        let &(t, u) = history.last()?;
        let back = history.iter().rev().find(|h| h.0 <= t - window)?;
        (((u - back.1) / u).abs() < sm.steady).then_some(())
    };
    let dt = setup.flow.fixed_dt.unwrap_or(0.0);
    let n = setup.particles.len();
    let done = |sampled: &[[Real; 13]]| sampled.len() as u64 >= sm.samples * n as u64;
    let (h_surface, shell) = (setup.surface_h(), setup.refine.shell);
    if !finished {
        loop {
            // free spheres carry their refined shells with them: every
            // adapt_every steps (flow.adapt.every), and whenever one nears the
            // edge of its shell (`Dlmfd::strayed`), as `octograin run` does
            let due = setup.adapt_every > 0 && dl.steps % setup.adapt_every == 0;
            if run.free && dl.steps > 0 && (due || dl.strayed(shell, h_surface)) {
                dl.adapt(comm, &mut flow, &setup.adapt, &setup.refine)?;
            }
            match contacts.as_mut() {
                Some(k) => dl.step_with(comm, &mut flow, k)?,
                None => dl.step(comm, &mut flow)?,
            };
            let u = superficial(&flow);
            history.push((flow.t, u));
            if run.free && sample_index(sm, dt, dl.steps).is_some() {
                let view = seen(comm, &flow, &dl, fp, &file)?;
                let f = forces(&dl);
                for (p, part) in dl.particles.iter().enumerate() {
                    let (w, v) = (view.u[p], part.velocity);
                    sampled.push([
                        dl.steps as Real,
                        flow.t,
                        p as Real,
                        f[p][0],
                        f[p][1],
                        f[p][2],
                        view.eps[p],
                        w[0],
                        w[1],
                        w[2],
                        v[0],
                        v[1],
                        v[2],
                    ]);
                }
            }
            let k = contacts.as_ref();
            session.after_step_with(
                comm,
                &flow,
                &dl,
                || driver(&history, &sampled),
                |path| match k {
                    Some(c) => c
                        .save(comm, &suspension::checkpoint::path_beside(path))
                        .map_err(|e| crate::setup::suspension::contacts_error(&file, &e).into()),
                    None => Ok(()),
                },
            )?;
            if std::env::var_os("OCTOGRAIN_PROGRESS").is_some()
                && comm.is_root()
                && dl.steps % 50 == 0
            {
                eprintln!(
                    "array {} step {} t {:.4e} U {:.6e} samples {}",
                    run.index,
                    dl.steps,
                    flow.t,
                    u,
                    sampled.len() / n.max(1)
                );
            }
            let over = if run.free {
                done(&sampled)
            } else {
                is_steady(&history).is_some()
            };
            if over || flow.t >= setup.end_time {
                break;
            }
        }
        session.finish(comm, &flow, &dl, driver(&history, &sampled))?;
        session.remove_contacts_beside(comm)?;
    }
    let view = seen(comm, &flow, &dl, fp, &file)?;
    let force = forces(&dl);
    let spheres = (0..n)
        .map(|p| {
            let (c, f, u) = (dl.particles[p].centre, force[p], view.u[p]);
            [
                c[0],
                c[1],
                c[2],
                f[0],
                f[1],
                f[2],
                view.eps[p],
                u[0],
                u[1],
                u[2],
            ]
        })
        .collect();
    let result = ArrayResult {
        n: run.n as u64,
        solid_fraction: run.solid_fraction,
        body_force: run.body_force,
        superficial_velocity: history.last().map_or(Real::NAN, |h| h.1),
        steady: if run.free {
            done(&sampled) as u64
        } else {
            is_steady(&history).is_some() as u64
        },
        cells: flow.tree.len() as u64,
        steps: dl.steps,
        t: flow.t,
        wall_s: wall_before
            + if finished {
                0.0
            } else {
                t0.elapsed().as_secs_f64()
            },
        spheres,
        sampled,
        history,
        from_record: None,
    };
    if plan.is_some() && (!finished || !session.record_path().is_file()) {
        session.save_record(comm, &result)?;
    }
    Ok(result)
}
