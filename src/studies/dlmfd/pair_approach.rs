//! Two equal spheres approaching each other along their line of centres in
//! Stokes flow (`octograin validate pair-approach`, docs/validation.md §4): the
//! resistance λ = F/(6π μ a U) of each sphere of radius a, the two driven at
//! equal and opposite speeds U, at the gap g between their surfaces.
//!
//! By symmetry the plane midway between them carries no normal velocity and no
//! shear stress: each sphere moves as it would towards a plane free surface at
//! the distance h = a + g/2 of its centre, which Brenner (1961, Chem. Eng. Sci.
//! 16:242) solved exactly in bipolar coordinates, cosh α = h/a:
//!
//! ```text
//! λ = (4/3) sinh α Σ_{n≥1} n(n+1)/((2n−1)(2n+3))
//!       × [ (4 cosh²((n+½)α) + (2n+1)² sinh² α) / (2 sinh((2n+1)α) − (2n+1) sinh 2α) − 1 ].
//! ```
//!
//! Near contact it meets the lubrication limit of two equal spheres,
//! λ = a/(2g) + (9/20) ln(a/g) + O(1) (Jeffrey & Onishi 1984, J. Fluid Mech.
//! 139:261, X^A_11 − X^A_12 with ξ = g/a), and far away the method of
//! reflections, λ = 1 + (3/4)(a/h) + (9/16)(a/h)² + O((a/h)³) (tests below).
//!
//! The run (`cases/dlmfd_pair_approach.toml`): D = 2a = 1, ν = 1, ρ = 1, both
//! spheres imposed at U = 0.1 towards the box's centre, Re = U a/ν = 0.05. One
//! sweep per resolution and variant, as in `wall_approach`: the spheres start at
//! g/a = 1.6 in fluid at rest and close the gap at 2U; λ (the mean of the two
//! spheres' forces along their motion) is read as each reported gap is passed.
//! Variants: `resolved` (the gap refinement on, down to cells of D/64 in the
//! film) and `neither` (off, no correction).

use super::session::Checkpointing;
use super::wall_approach::{
    at_gap, gap_levels, sweep, Checkpointed, Variant, WallResult, GAPS, GATE, GATED,
};
use crate::setup::from_text;
use crate::studies::report::{Figure, Report};
use dlmfd::{DlmfdError, Motion, Setup};
use math::Real;
use parallel::Comm;

/// The case file (built in).
pub const CASE_FILE: (&str, &str) = (
    "cases/dlmfd_pair_approach.toml",
    include_str!("../../../cases/dlmfd_pair_approach.toml"),
);

/// Where the sweeps start (g/a).
pub const START_GAP: Real = 1.6;

/// λ of each of two equal spheres approaching at the surface gap `gap` = g/a:
/// Brenner's (1961) free-surface series at h/a = 1 + g/(2a) (the header).
pub fn pair_lambda(gap: Real) -> Real {
    let alpha = (1.0 + 0.5 * gap).acosh();
    let (s1, s2) = (alpha.sinh(), (2.0 * alpha).sinh());
    let mut sum = 0.0;
    for n in 1..100_000 {
        let n = n as Real;
        let k = 2.0 * n + 1.0;
        let num = 4.0 * ((n + 0.5) * alpha).cosh().powi(2) + k * k * s1 * s1;
        let den = 2.0 * (k * alpha).sinh() - k * s2;
        let t = n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0)) * (num / den - 1.0);
        sum += t;
        if t.abs() < 1e-16 * sum.abs() {
            break;
        }
    }
    4.0 / 3.0 * s1 * sum
}

/// One sweep: the case file at `cells_per_d`, the variant's gap levels, from
/// `start` to `end` (g/a).
pub struct PairRun {
    pub cells_per_d: u32,
    pub variant: Variant,
    pub setup: Setup,
    pub radius: Real,
    pub speed: Real,
    pub start: Real,
    pub end: Real,
    pub t_end: Real,
}

impl PairRun {
    pub fn new(
        cells_per_d: u32,
        variant: Variant,
        start: Real,
        end: Real,
    ) -> Result<PairRun, crate::Error> {
        let (file, text) = CASE_FILE;
        let mut t_end = 0.0;
        let setup = from_text(text, file, |case| {
            let l = case.domain.roots.map(|n| n as Real * case.domain.root_size);
            let Some(d) = case.dlmfd.as_mut() else { return };
            d.refine.cells_per_diameter = cells_per_d;
            d.refine.gap_levels = match variant {
                Variant::Resolved => gap_levels(cells_per_d) as u32,
                _ => 0,
            };
            for (k, p) in d.particles.iter_mut().enumerate() {
                let a = 0.5 * p.diameter.unwrap_or(0.0);
                let side = if k == 0 { -1.0 } else { 1.0 };
                p.centre = [
                    0.5 * l[0],
                    0.5 * l[1],
                    0.5 * l[2] + side * a * (1.0 + 0.5 * start),
                ];
                t_end = (start - end) * a / (2.0 * p.velocity[2].abs());
            }
            if let Some(f) = case.flow.as_mut() {
                f.end_time = t_end;
            }
        })?;
        let ps = &setup.particles;
        let mirrored = ps.len() == 2
            && ps.iter().all(|p| {
                p.shape.is_sphere()
                    && p.motion == Motion::Imposed
                    && p.velocity[0] == 0.0
                    && p.velocity[1] == 0.0
                    && p.trajectory.is_some_and(|t| !t.oscillates())
            })
            && ps[0].radius == ps[1].radius
            && ps[0].velocity[2] > 0.0
            && ps[1].velocity[2] == -ps[0].velocity[2]
            && setup.initial.velocity == [0.0; 3]
            && setup.flow.nu > 0.0
            && t_end > 0.0;
        if !mirrored {
            return Err(DlmfdError::Param {
                what: "the pair-approach case file's particles, their motion or the fluid",
                value: ps.len() as Real,
                allowed: "two equal imposed spheres, the first moving up z and the second down at the same constant speed, fluid at rest, nu > 0, start > end",
            }
            .into());
        }
        Ok(PairRun {
            cells_per_d,
            variant,
            radius: ps[0].radius,
            speed: ps[0].velocity[2],
            start,
            end,
            t_end,
            setup,
        })
    }

    /// What a checkpoint of this sweep must match (`session`).
    pub fn describe(&self) -> String {
        format!(
            "pair approach at {} cells/D, {}, g/a {} to {}",
            self.cells_per_d,
            self.variant.name(),
            self.start,
            self.end
        )
    }

    /// The checkpoint's and the record's file stem.
    pub fn stem(&self) -> String {
        format!(
            "pair-approach-{}-{}-{}-{}",
            self.cells_per_d,
            self.variant.name(),
            self.start,
            self.end
        )
    }
}

/// The sweep (`wall_approach::sweep`): the gap between the surfaces, and the
/// mean of the forces resisting each sphere's motion (−F_z on the rising one,
/// +F_z on the other; the step's records are the last, one per particle),
/// checkpointed by `plan` as `STEM.dlmfd.ckpt.h5` (`PairRun::stem`).
pub fn run(
    comm: &Comm,
    case: &PairRun,
    plan: Option<&Checkpointing>,
) -> Result<WallResult, crate::Error> {
    let a = case.radius;
    let at = Checkpointed {
        plan,
        stem: case.stem(),
        describe: case.describe(),
    };
    sweep(
        comm,
        &case.setup,
        case.t_end,
        a,
        case.speed,
        at,
        pair_lambda,
        |dl| {
            let fz = |k: usize| {
                dl.series
                    .iter()
                    .rev()
                    .find(|r| r.particle == k)
                    .map_or(Real::NAN, |r| r.force[2])
            };
            let gap = (dl.particles[1].centre[2] - dl.particles[0].centre[2]) / a - 2.0;
            (gap, 0.5 * (fz(1) - fz(0)))
        },
    )
}

/// `pair-approach`: 8 cells/D down to g/a = 0.018 (every row, reported) and
/// 16 cells/D to 0.098 (g/a = 1, 0.5, 0.25, 0.1 gated at 3 % on the resolved
/// variant), both variants; `pair-approach-N`: N cells/D only; `--quick`: 8
/// cells/D, resolved, from g/a = 1.2 to 0.98 (the row g/a = 1), reported.
pub fn validate(
    comm: &Comm,
    name: &str,
    rest: &str,
    quick: bool,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    let both = [Variant::Resolved, Variant::Neither];
    let plans: Vec<(u32, Vec<Variant>, Real, Real, usize)> = match (rest, quick) {
        (_, true) => vec![(8, vec![Variant::Resolved], 1.2, 0.98, 0)],
        ("", false) => vec![
            (8, both.to_vec(), START_GAP, 0.018, 0),
            (16, both.to_vec(), START_GAP, 0.098, GATED),
        ],
        (r, false) => {
            let n = r
                .strip_prefix('-')
                .and_then(|n| n.parse::<u32>().ok())
                .filter(|n| [8, 16].contains(n))
                .ok_or(DlmfdError::Param {
                    what: "pair-approach resolution",
                    value: Real::NAN,
                    allowed: "pair-approach or pair-approach-N with N = 8 or 16 cells per diameter",
                })?;
            let (end, gated) = if n >= 16 { (0.098, GATED) } else { (0.018, 0) };
            vec![(n, both.to_vec(), START_GAP, end, gated)]
        }
    };
    let source =
        "Brenner 1961 free-surface series (two equal spheres approaching; docs/validation.md §4)";
    let mut figures = Vec::new();
    for (n, variants, start, end, gated) in plans {
        for v in variants {
            let case = PairRun::new(n, v, start, end)?;
            let r = run(comm, &case, ck)?;
            let (history, cells_max, cpu) = (&r.history, r.cells_max, r.cpu_s);
            let tag = format!("{name} {n} cells/D {}", v.name());
            let first = figures.len();
            for (i, &g) in GAPS.iter().enumerate() {
                let Some((lambda, s)) = at_gap(history, g) else {
                    continue;
                };
                let gate = if i < gated && v == Variant::Resolved {
                    GATE
                } else {
                    Real::INFINITY
                };
                let src = if gate.is_finite() {
                    source
                } else {
                    "reported; the reference: Brenner 1961 (free surface)"
                };
                let row = format!("{tag} gap/a {g}");
                figures.push(Figure::against(
                    row.clone(),
                    "lambda = F / (6 pi mu a U)",
                    lambda,
                    pair_lambda(g),
                    gate,
                    src,
                    s.cells,
                    s.steps,
                    s.wall_s,
                ));
                figures.push(Figure::against(
                    row,
                    "cells in gaps",
                    s.gap_cells as Real,
                    0.0,
                    Real::INFINITY,
                    "reported",
                    s.cells,
                    s.steps,
                    s.wall_s,
                ));
            }
            let (steps, wall) = (r.steps, r.wall_s);
            for (metric, value) in [("max cells", cells_max as Real), ("CPU time (s)", cpu)] {
                figures.push(Figure::against(
                    format!("{tag} sweep"),
                    metric,
                    value,
                    0.0,
                    Real::INFINITY,
                    "reported",
                    cells_max,
                    steps,
                    wall,
                ));
            }
            let from = r.from_record.as_ref();
            for f in &mut figures[first..] {
                *f = f.clone().from(from);
            }
        }
    }
    Ok(Report::of(name, figures))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_meets_the_lubrication_limit_of_two_spheres() {
        // reference: Jeffrey & Onishi 1984 (X^A_11 − X^A_12 of equal spheres):
        // λ = a/(2g) + (9/20) ln(a/g) + C + O(g ln g); C constant, so the
        // remainder changes by less than the O(g ln g) term over g/a 0.02 → 0.001
        let rest = |g: Real| pair_lambda(g) - (0.5 / g + 0.45 * (1.0 / g).ln());
        let (r1, r2) = (rest(0.02), rest(0.001));
        assert!((r1 - r2).abs() < 0.02 * 4.0, "{r1} {r2}");
        assert!(
            (rest(0.002) - r2).abs() < 0.002 * 7.0,
            "{} {r2}",
            rest(0.002)
        );
    }

    #[test]
    fn the_series_meets_the_reflections_far_away() {
        // reference: the method of reflections for a sphere and a free plane at the
        // centre distance h (the image of a Stokeslet in a free plane is a Stokeslet
        // of the same sign, Blake 1971; the series expanded in a/h):
        // λ = 1 + (3/4)(a/h) + (9/16)(a/h)² + O((a/h)³)
        for h in [30.0, 100.0] {
            let x: Real = 1.0 / h;
            let l = pair_lambda(2.0 * (h - 1.0));
            let reflections = 1.0 + 0.75 * x + 9.0 / 16.0 * x * x;
            assert!(
                (l - reflections).abs() < 2.0 * x * x * x,
                "h {h}: {l} against {reflections}"
            );
        }
    }
}
