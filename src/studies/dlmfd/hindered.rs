//! `octograin validate hindered-settling`: monodisperse spheres settling in a
//! periodic box (`cases/hindered_settling.toml`: glass in a viscous liquid,
//! the isolated sphere's Re_t ≈ 1) at φ = 0.05, 0.1, 0.2, 0.3, against
//! Richardson & Zaki (1954), U/u_t = ε^n with n = 4.35 Re_t^−0.03 for
//! 0.2 < Re_t < 1 (docs/validation.md §8).
//!
//! The runs are free random arrays of `setup::calibrate` at a given gravity
//! (`calibrate.runs[].gravity`), run by `studies::calibrate::array`: the
//! mean pressure gradient carries the spheres' buoyant weight, so the mixture's
//! momentum is conserved, and the spheres collide through the DEM.
//!
//! - **The frame**: Richardson & Zaki's U is the spheres' velocity relative to
//!   a container that holds the mixture, the frame of zero volume flux. With
//!   J = (1/V) ∫ u_x dV over the box (the spheres' insides move with them),
//!   U = J − ⟨V_x⟩, ⟨V_x⟩ the mean of the spheres' velocities along gravity
//!   (−x), averaged over the samples after the warm-up.
//! - **u_t**: the isolated sphere's terminal velocity from Clift, Grace &
//!   Weber's curve (`sphere::clift`): (ρ_p − ρ_f) g π d³/6 = C_D(Re_t) ρ_f
//!   u_t² π d²/8.
//! - **The box**: a periodic box of side L hinders even one sphere: it
//!   settles in the simple cubic lattice of its images (Hasimoto 1959, in
//!   Stokes flow 1 − 1.7601 c^(1/3) + c − 1.5593 c², c = π d³/(6 L³)). The
//!   study runs that one sphere in the same box, on the same mesh, and takes
//!   the N spheres' box hindrance to be the same, u_t − U_1 (the box's
//!   period, not the spheres', sets it): the figure gated is
//!   (U + u_t − U_1)/u_t; U/u_t as run is reported beside it, and U_1/u_t
//!   beside Hasimoto's Stokes value.
//!
//! The error of a mean is that of ten batch means of the samples.
//! `--checkpoint DIR` keeps each run's checkpoint and record
//! (`hindered_settling-INDEX-seedSEED`); `--quick` runs the single sphere and
//! φ = 0.1 at 4 cells per d for a short time, reported, not gated.

use super::figures::{figure, reported};
use super::session::Checkpointing;
use super::sphere::clift;
use crate::setup::calibrate::{arrays, filter};
use crate::studies::calibrate::array::{self, ArrayResult, Sampling};
use crate::studies::report::{Figure, Report};
use math::Real;
use parallel::Comm;
use std::f64::consts::PI;

const TEXT: &str = include_str!("../../../cases/hindered_settling.toml");
const FILE: &str = "hindered_settling.toml";
/// the gate on the box-corrected U/u_t against Richardson & Zaki
const GATE: Real = 0.10;
const SOURCE: &str =
    "Richardson & Zaki 1954, U/u_t = eps^n, n = 4.35 Re_t^-0.03 (docs/validation.md §8)";
const BATCHES: usize = 10;

/// The isolated sphere's terminal velocity and Reynolds number on Clift's
/// curve: the buoyant weight balances ½ C_D ρ_f u² π d²/4.
pub fn terminal_velocity(d: Real, rho_p: Real, rho_f: Real, nu: Real, g: Real) -> (Real, Real) {
    let weight = (rho_p - rho_f) * g * PI * d * d * d / 6.0;
    let drag = |re: Real| {
        let u = re * nu / d;
        clift(re) * rho_f * u * u * PI * d * d / 8.0
    };
    // the drag grows with Re: bisect on log Re
    let (mut lo, mut hi): (Real, Real) = (1e-6, 1e4);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if drag(mid) > weight {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let re = (lo * hi).sqrt();
    (re * nu / d, re)
}

/// Richardson & Zaki's exponent n at the isolated sphere's Re_t.
pub fn rz_exponent(re_t: Real) -> Real {
    if re_t < 0.2 {
        4.65
    } else if re_t < 1.0 {
        4.35 * re_t.powf(-0.03)
    } else if re_t < 500.0 {
        4.45 * re_t.powf(-0.1)
    } else {
        2.39
    }
}

/// Hasimoto's (1959) hindrance of one sphere in a periodic cubic lattice of
/// solid fraction c, Stokes flow: U/u_t = 1/K.
pub fn hasimoto(c: Real) -> Real {
    1.0 - 1.7601 * c.cbrt() + c - 1.5593 * c * c
}

/// A free array's settling velocity in the zero-volume-flux frame, U = J −
/// ⟨V_x⟩ per sample step, and its mean with the error of `BATCHES` batch means.
pub fn settling(res: &ArrayResult) -> Result<(Real, Real), String> {
    let n = res.n as usize;
    if n == 0 || res.sampled.is_empty() || res.sampled.len() % n != 0 {
        return Err(format!(
            "{} samples for {} spheres: not whole sample steps",
            res.sampled.len(),
            n
        ));
    }
    let mut u = Vec::with_capacity(res.sampled.len() / n);
    for rows in res.sampled.chunks(n) {
        let (step, t) = (rows[0][0], rows[0][1]);
        if rows.iter().any(|r| r[0] != step) {
            return Err(format!("the samples of step {step} are not of one step"));
        }
        let k = step as usize;
        let Some(&(th, j)) = k.checked_sub(1).and_then(|i| res.history.get(i)) else {
            return Err(format!("no superficial velocity at step {step}"));
        };
        if th != t {
            return Err(format!(
                "the history's time {th} at step {step} is not the samples' {t}"
            ));
        }
        let v = rows.iter().map(|r| r[10]).sum::<Real>() / n as Real;
        u.push(j - v);
    }
    let mean = u.iter().sum::<Real>() / u.len() as Real;
    let size = u.len() / BATCHES;
    if size == 0 {
        return Ok((mean, Real::NAN));
    }
    let batches: Vec<Real> = u
        .chunks_exact(size)
        .take(BATCHES)
        .map(|b| b.iter().sum::<Real>() / size as Real)
        .collect();
    let m = batches.iter().sum::<Real>() / batches.len() as Real;
    let var =
        batches.iter().map(|b| (b - m) * (b - m)).sum::<Real>() / (batches.len() as Real - 1.0);
    Ok((mean, (var / batches.len() as Real).sqrt()))
}

/// `hindered-settling` (`rest` empty): the figures of the module doc.
pub fn validate(
    comm: &Comm,
    name: &str,
    rest: &str,
    quick: bool,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    if !rest.is_empty() {
        return Err(dlmfd::DlmfdError::Param {
            what: "hindered-settling case",
            value: Real::NAN,
            allowed: "hindered-settling (--quick: one sphere and phi = 0.1 at 4 cells per d)",
        }
        .into());
    }
    let text = if quick {
        TEXT.replace("max_level = 4", "max_level = 3")
            .replace("warmup = 0.2", "warmup = 0.05")
            .replace("samples = 100", "samples = 20")
            .replace("sample_every = 15", "sample_every = 5")
    } else {
        TEXT.to_string()
    };
    let case = crate::setup::parse(&text, FILE)?;
    let Some(k) = case.calibrate.clone() else {
        return Err(crate::Error::Calibration(format!(
            "{FILE}: no [calibrate] table"
        )));
    };
    let fp = filter(&case, FILE)?;
    let sm = Sampling::of(&k);
    let rho_f = case.dlmfd.as_ref().map_or(Real::NAN, |d| d.fluid_density);
    let nu = case.flow.as_ref().map_or(Real::NAN, |f| f.nu);
    let mut runs = arrays(&case, FILE)?;
    if quick {
        runs.retain(|r| r.index == 0 || r.index == 2);
    }
    let stem = if quick {
        "hindered_settling_quick"
    } else {
        "hindered_settling"
    };
    let gate = if quick { Real::INFINITY } else { GATE };
    let mut figures: Vec<Figure> = Vec::new();
    let mut alone: Option<Real> = None;
    for r in &runs {
        let res = array::run(comm, stem, r, &sm, &fp, ck)?;
        let (u, err) = settling(&res)
            .map_err(|e| crate::Error::Calibration(format!("{FILE}: run {}: {e}", r.index)))?;
        let (ut, re_t) = terminal_velocity(k.diameter, k.density, rho_f, nu, r.gravity);
        let (cells, steps, wall) = (res.cells as usize, res.steps, res.wall_s);
        let from = res.from_record.as_ref();
        let tag = format!("{name} phi={:.4} n={}", r.solid_fraction, r.n);
        figures.push(reported(&tag, "Re_t (isolated, Clift)", re_t, cells, steps, wall).from(from));
        figures.push(reported(&tag, "U batch error / U", err / u, cells, steps, wall).from(from));
        if r.n == 1 {
            figures.push(
                figure(
                    tag.clone(),
                    "U_1/u_t (one sphere in the box)",
                    u / ut,
                    hasimoto(r.solid_fraction),
                    Real::INFINITY,
                    "Hasimoto 1959, Stokes flow (reported)",
                    cells,
                    steps,
                    wall,
                )
                .from(from),
            );
            alone = Some(u);
            continue;
        }
        let eps = 1.0 - r.solid_fraction;
        let rz = eps.powf(rz_exponent(re_t));
        figures.push(
            figure(
                tag.clone(),
                "U/u_t (as run)",
                u / ut,
                rz,
                Real::INFINITY,
                SOURCE,
                cells,
                steps,
                wall,
            )
            .from(from),
        );
        let Some(u1) = alone else {
            return Err(crate::Error::Calibration(format!(
                "{FILE}: the single sphere's run (the box correction) must come first"
            )));
        };
        figures.push(
            figure(
                tag,
                "U/u_t (box-corrected)",
                (u + ut - u1) / ut,
                rz,
                gate,
                SOURCE,
                cells,
                steps,
                wall,
            )
            .from(from),
        );
    }
    Ok(Report::of(name, figures))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: Clift, Grace & Weber's curve — at the returned Re_t the
    /// drag of u_t balances the buoyant weight (to the bisection's width).
    #[test]
    fn the_terminal_velocity_balances_the_weight() {
        let (d, rp, rf, nu, g) = (1e-3, 2500.0, 1000.0, 2.7e-5, 9.81);
        let (u, re) = terminal_velocity(d, rp, rf, nu, g);
        assert!((re - u * d / nu).abs() < 1e-12 * re);
        let drag = clift(re) * rf * u * u * PI * d * d / 8.0;
        let weight = (rp - rf) * g * PI * d * d * d / 6.0;
        assert!((drag / weight - 1.0).abs() < 1e-10, "{drag} vs {weight}");
        // the case's liquid puts the isolated sphere near Re_t = 1
        assert!((0.9..1.0).contains(&re), "Re_t {re}");
    }

    /// Reference: Richardson & Zaki's exponents (docs/validation.md §8).
    #[test]
    fn richardson_zaki_exponents() {
        assert_eq!(rz_exponent(0.1), 4.65);
        assert!((rz_exponent(0.5) - 4.35 * 0.5f64.powf(-0.03)).abs() < 1e-15);
        assert!((rz_exponent(10.0) - 4.45 * 10f64.powf(-0.1)).abs() < 1e-15);
        assert_eq!(rz_exponent(600.0), 2.39);
    }

    /// Reference: exact — spheres at V_x = −0.375 in a box whose mean velocity
    /// is J = 0.125 settle at U = 0.5 in the zero-volume-flux frame; batch
    /// means of a constant have no spread (binary fractions: no rounding).
    #[test]
    fn the_settling_velocity_is_taken_in_the_zero_flux_frame() {
        let n = 3;
        let mut sampled = Vec::new();
        let mut history = Vec::new();
        for step in 1..=40u64 {
            let t = step as Real * 0.5;
            history.push((t, 0.125));
            if step > 10 {
                for p in 0..n {
                    let mut row = [0.0; 13];
                    row[0] = step as Real;
                    row[1] = t;
                    row[2] = p as Real;
                    row[10] = -0.375;
                    sampled.push(row);
                }
            }
        }
        let res = ArrayResult {
            n: n as u64,
            solid_fraction: 0.1,
            body_force: 0.0,
            superficial_velocity: 0.125,
            steady: 1,
            cells: 0,
            steps: 40,
            t: 20.0,
            wall_s: 0.0,
            spheres: Vec::new(),
            sampled: sampled.clone(),
            history: history.clone(),
            from_record: None,
        };
        let (u, err) = settling(&res).unwrap();
        assert_eq!(u, 0.5);
        assert_eq!(err, 0.0);
        // a history that does not match the samples' times is refused
        let mut off = res.clone();
        off.history[20].0 += 1.0;
        assert!(settling(&off).unwrap_err().contains("step 21"));
    }

    /// Reference: Hasimoto (1959) — the dilute series, and no hindrance at c = 0.
    #[test]
    fn hasimoto_series() {
        assert_eq!(hasimoto(0.0), 1.0);
        let c: Real = 0.001;
        assert!((hasimoto(c) - (1.0 - 1.7601 * 0.1 + c - 1.5593e-6)).abs() < 1e-12);
    }
}
