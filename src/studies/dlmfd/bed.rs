//! `octograin validate fluidized-bed`: the bed of Esteghamatian, Rahmani &
//! Wachs (2017) resolved (`cases/dlmfd_fluidized_bed.toml`: 2000 spheres,
//! ρ_p/ρ_f = 10, Re_in = 6, u_in/u_mf = 3; docs/validation.md §8), the
//! micro reference of the meso bed (`validate meso-bed`).
//!
//! Every `EVERY` steps the run records, as `studies::twel::bed` does for the
//! meso bed:
//!
//! - Δp = ρ_f (p_in − p_out), each side's pressure the area-weighted mean over
//!   the cells on it, taken to the face with the cell's own gradient,
//!   p_face = p_c ∓ (h/2) ∂p/∂z (the kinematic, hydrodynamic pressure: the
//!   fluid carries no hydrostatic part, the particles their buoyant weight);
//! - the buoyant weight per area W = Σ_p (m_p − ρ_f V_p) |g| / A, which the
//!   fluidized bed carries: −Δp A = M_p (ρ_p − ρ_f) g/ρ_p;
//! - the bed height H = 2 (z̄ − z_floor) (z̄ the particles' mean height) and
//!   its mean ε = 1 − Σ V_p/(A H);
//! - the granular temperatures θ_x = ½ (var u_x + var u_y) and θ_z = var u_z.
//!
//! The figures are the time means over the second half of the run (the bed
//! fluidizes from its lattice within the first): Δp A/W gated within 1 %, H,
//! ε, θ_x and θ_z reported (H against the Richardson & Zaki estimate of §8),
//! with the cells, steps, µs per cell per step and the DLM/FD share.
//! `--checkpoint DIR` keeps the run's checkpoint (`fluidized-bed.dlmfd.ckpt.h5`,
//! and the DEM's beside it) and its record; the same command resumes it.
//! `--quick`: 4 cells per d for 20 steps, reported, not gated.

use super::figures::{figure, reported};
use super::record::{Histories, Recorded, Scalars};
use super::session::{Checkpointing, Session};
use crate::studies::report::{FromRecord, Report};
use dlmfd::checkpoint::hex;
use dlmfd::Dlmfd;
use flow::Flow;
use math::Real;
use parallel::{reduce, Comm};
use std::time::Instant;
use suspension::Contacts;

const TEXT: &str = include_str!("../../../cases/dlmfd_fluidized_bed.toml");
const FILE: &str = "dlmfd_fluidized_bed.toml";
/// steps between two rows of the history
const EVERY: u64 = 10;
const GATE: Real = 0.01;
const COLUMNS: [&str; 7] = ["t", "dp", "w", "h", "eps", "theta_x", "theta_z"];

/// What the run gives: its history and its cost.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BedResult {
    pub n: u64,
    pub cells: u64,
    pub steps: u64,
    pub t: Real,
    pub wall_s: Real,
    pub dlmfd_s: Real,
    /// cell-steps summed over the run
    pub cell_steps: Real,
    /// every `EVERY` steps: t, Δp, W, H, ε, θ_x, θ_z
    pub history: Vec<[Real; 7]>,
    #[serde(skip)]
    pub from_record: Option<FromRecord>,
}

impl Recorded for BedResult {
    const STUDY: &'static str = "fluidized-bed";

    fn write(&self, s: &mut Scalars, h: &mut Histories) {
        s.count("n", self.n);
        s.count("cells", self.cells);
        s.count("steps", self.steps);
        s.real("t", self.t);
        s.real("wall_s", self.wall_s);
        s.real("dlmfd_s", self.dlmfd_s);
        s.real("cell_steps", self.cell_steps);
        h.put("history", COLUMNS, &self.history);
    }

    fn read(s: &Scalars, h: &Histories) -> Result<BedResult, String> {
        Ok(BedResult {
            n: s.get_count("n")?,
            cells: s.get_count("cells")?,
            steps: s.get_count("steps")?,
            t: s.get_real("t")?,
            wall_s: s.get_real("wall_s")?,
            dlmfd_s: s.get_real("dlmfd_s")?,
            cell_steps: s.get_real("cell_steps")?,
            history: h.get::<7>("history")?,
            from_record: None,
        })
    }
}

/// The bed's figures now: t, Δp, W, H, ε, θ_x, θ_z (every sum order-independent
/// or over the particles, which every rank holds alike).
pub fn figures_now(comm: &Comm, flow: &Flow, dl: &Dlmfd, rho_f: Real, g: Real) -> [Real; 7] {
    let d = flow.tree.domain();
    let (z0, lz) = (d.origin()[2], d.lengths()[2]);
    let area = d.lengths()[0] * d.lengths()[1];
    let m = &flow.mesh;
    let n = m.n_own();
    // the cells on the floor (top: on the roof) and their face pressure
    let side = |top: bool| {
        let on = |l: usize| {
            let (z, h) = (m.centre(l)[2], m.h(l));
            let gap = if top { z0 + lz - z } else { z - z0 };
            (gap - 0.5 * h).abs() < 1e-6 * h
        };
        let sign = if top { 1.0 } else { -1.0 };
        let a = reduce::sum_by(comm, n, |l| if on(l) { m.h(l) * m.h(l) } else { 0.0 });
        let pa = reduce::sum_by(comm, n, |l| {
            if on(l) {
                let h = m.h(l);
                h * h * (flow.p[l] + sign * 0.5 * h * flow.g[2][l])
            } else {
                0.0
            }
        });
        pa / a
    };
    let dp = rho_f * (side(false) - side(true));
    let ps = &dl.particles;
    let np = ps.len().max(1) as Real;
    let weight: Real = ps
        .iter()
        .map(|p| (p.mass() - rho_f * p.volume()) * g)
        .sum::<Real>()
        / area;
    let zbar = ps.iter().map(|p| p.centre[2]).sum::<Real>() / np;
    let h = 2.0 * (zbar - z0);
    let vp: Real = ps.iter().map(|p| p.volume()).sum();
    let eps = 1.0 - vp / (area * h);
    let mean = |a: usize| ps.iter().map(|p| p.velocity[a]).sum::<Real>() / np;
    let var = |a: usize| {
        let u = mean(a);
        ps.iter().map(|p| (p.velocity[a] - u).powi(2)).sum::<Real>() / np
    };
    [flow.t, dp, weight, h, eps, 0.5 * (var(0) + var(1)), var(2)]
}

/// Run (or resume, or report from its record) the bed.
pub fn run(
    comm: &Comm,
    quick: bool,
    plan: Option<&Checkpointing>,
) -> Result<BedResult, crate::Error> {
    let t0 = Instant::now();
    let text = if quick {
        TEXT.replace("max_level = 4", "max_level = 3")
            .replace("end_time = 3.0", "end_time = 0.01")
    } else {
        TEXT.to_string()
    };
    let case = crate::setup::parse(&text, FILE)?;
    let setup = crate::setup::dlmfd::build(&case, FILE)?;
    let stem = if quick {
        "fluidized-bed-quick"
    } else {
        "fluidized-bed"
    };
    let mut session = Session::new(
        plan,
        stem,
        format!("{FILE}, {}", if quick { "quick" } else { "full" }),
    );
    if let Some((mut r, from)) = session.recorded::<BedResult>(comm)? {
        r.from_record = Some(from);
        return Ok(r);
    }
    let rho_f = case.dlmfd.as_ref().map_or(Real::NAN, |d| d.fluid_density);
    let g = case.dlmfd.as_ref().map_or(0.0, |d| d.gravity[2].abs());
    let mut history: Vec<[Real; 7]> = Vec::new();
    let (mut wall_before, mut cell_steps, mut dlmfd_s) = (0.0, 0.0, 0.0);
    let (mut flow, mut dl, resumed) = match session.resume(comm, &setup)? {
        Some(r) => {
            let v = &r.driver;
            history = session.driver_words::<7>(v, "history")?;
            let [[wb, cs, ds]] = session.driver_words(v, "cost")?[..] else {
                return Err(session.corrupt("cost").into());
            };
            (wall_before, cell_steps, dlmfd_s) = (wb, cs, ds);
            (r.flow, r.dl, true)
        }
        None => {
            let (f, d) = setup.start(comm)?;
            (f, d, false)
        }
    };
    let contact = crate::setup::suspension::contacts(&case, &setup).ok_or_else(|| {
        crate::Error::Calibration(format!("{FILE}: the bed needs [dlmfd.contacts]"))
    })?;
    let mut contacts = if resumed {
        Contacts::resume_beside(&flow, &dl.particles, &contact, session.path())
    } else {
        Contacts::new(&flow, &dl.particles, &contact)
    }
    .map_err(|e| crate::setup::suspension::contacts_error(FILE, &e))?;
    if history.is_empty() {
        history.push(figures_now(comm, &flow, &dl, rho_f, g));
    }
    let (h_surface, shell) = (setup.surface_h(), setup.refine.shell);
    while flow.t < setup.end_time {
        let due = setup.adapt_every > 0 && dl.steps % setup.adapt_every == 0;
        if dl.steps > 0 && (due || dl.strayed(shell, h_surface)) {
            dl.adapt(comm, &mut flow, &setup.adapt, &setup.refine)?;
        }
        let cells = flow.tree.len() as Real;
        let s = dl.step_with(comm, &mut flow, &mut contacts)?;
        cell_steps += cells;
        dlmfd_s += s.dlmfd_s;
        if dl.steps % EVERY == 0 {
            history.push(figures_now(comm, &flow, &dl, rho_f, g));
        }
        let wall = wall_before + t0.elapsed().as_secs_f64();
        let k = &contacts;
        session.after_step_with(
            comm,
            &flow,
            &dl,
            || driver(&history, [wall, cell_steps, dlmfd_s]),
            |path| {
                k.save(comm, &suspension::checkpoint::path_beside(path))
                    .map_err(|e| crate::setup::suspension::contacts_error(FILE, &e).into())
            },
        )?;
    }
    let wall = wall_before + t0.elapsed().as_secs_f64();
    session.finish(
        comm,
        &flow,
        &dl,
        driver(&history, [wall, cell_steps, dlmfd_s]),
    )?;
    session.remove_contacts_beside(comm)?;
    let result = BedResult {
        n: dl.particles.len() as u64,
        cells: flow.tree.len() as u64,
        steps: dl.steps,
        t: flow.t,
        wall_s: wall,
        dlmfd_s,
        cell_steps,
        history,
        from_record: None,
    };
    session.save_record(comm, &result)?;
    Ok(result)
}

fn driver(history: &[[Real; 7]], cost: [Real; 3]) -> serde_json::Value {
    let flat: Vec<Real> = history.iter().flatten().copied().collect();
    serde_json::json!({
        "history": hex(&flat),
        "cost": hex(&cost),
    })
}

/// The time means of the history's rows from `t_from` on: Δp/W, H, ε, θ_x, θ_z.
pub fn means(history: &[[Real; 7]], t_from: Real) -> Option<[Real; 5]> {
    let rows: Vec<&[Real; 7]> = history.iter().filter(|r| r[0] >= t_from).collect();
    if rows.is_empty() {
        return None;
    }
    let n = rows.len() as Real;
    let m = |f: &dyn Fn(&[Real; 7]) -> Real| rows.iter().map(|r| f(r)).sum::<Real>() / n;
    Some([
        m(&|r| r[1] / r[2]),
        m(&|r| r[3]),
        m(&|r| r[4]),
        m(&|r| r[5]),
        m(&|r| r[6]),
    ])
}

/// `fluidized-bed` (`rest` empty).
pub fn validate(
    comm: &Comm,
    name: &str,
    rest: &str,
    quick: bool,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    if !rest.is_empty() {
        return Err(dlmfd::DlmfdError::Param {
            what: "fluidized-bed case",
            value: Real::NAN,
            allowed: "fluidized-bed (--quick: 4 cells per d, 20 steps)",
        }
        .into());
    }
    let r = run(comm, quick, ck)?;
    let d = 1e-3;
    let t_from = if quick { 0.0 } else { 0.5 * r.t };
    let Some([dpw, h, eps, tx, tz]) = means(&r.history, t_from) else {
        return Err(crate::Error::Calibration(format!(
            "{FILE}: no history recorded"
        )));
    };
    let (cells, steps, wall) = (r.cells as usize, r.steps, r.wall_s);
    let from = r.from_record.as_ref();
    let gate = if quick { Real::INFINITY } else { GATE };
    let us = 1e6 * wall / r.cell_steps.max(1.0);
    Ok(Report::of(
        name,
        vec![
            figure(
                name.into(),
                "dp A / buoyant weight",
                dpw,
                1.0,
                gate,
                "a fluidized bed carries its buoyant weight (docs/validation.md §8)",
                cells,
                steps,
                wall,
            )
            .from(from),
            figure(
                name.into(),
                "bed height H / d",
                h / d,
                20.0,
                Real::INFINITY,
                "Richardson & Zaki estimate, docs/validation.md §8 (reported)",
                cells,
                steps,
                wall,
            )
            .from(from),
            reported(name, "bed eps", eps, cells, steps, wall).from(from),
            reported(name, "theta_x (m^2/s^2)", tx, cells, steps, wall).from(from),
            reported(name, "theta_z (m^2/s^2)", tz, cells, steps, wall).from(from),
            reported(name, "us per cell per step", us, cells, steps, wall).from(from),
            reported(
                name,
                "DLM/FD share",
                r.dlmfd_s / wall.max(1e-300),
                cells,
                steps,
                wall,
            )
            .from(from),
        ],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: exact — the means of constant rows, from the asked time on.
    #[test]
    fn time_means_start_where_asked() {
        let rows = vec![
            [0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 2.0, 2.0, 0.02, 0.5, 1e-4, 4e-4],
            [2.0, 2.0, 2.0, 0.02, 0.5, 1e-4, 4e-4],
        ];
        let m = means(&rows, 1.0).unwrap();
        assert_eq!(m, [1.0, 0.02, 0.5, 1e-4, 4e-4]);
        assert!(means(&rows, 3.0).is_none());
    }
}
