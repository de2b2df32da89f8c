//! A sphere approaching a no-slip plane in Stokes flow (`octograin validate
//! wall-approach`, docs/validation.md §4): the resistance λ = F/(6π μ a U) of a
//! sphere of radius a driven at constant speed U towards the plane, against the
//! exact solution of Brenner (1961, Chem. Eng. Sci. 16:242; Happel & Brenner
//! 1965, ch. 7) in bipolar coordinates, with cosh α = h/a, h = a + δ the height
//! of the centre and δ the gap:
//!
//! ```text
//! λ = (4/3) sinh α Σ_{n≥1} n(n+1)/((2n−1)(2n+3))
//!       × [ (2 sinh((2n+1)α) + (2n+1) sinh 2α) / (4 sinh²((n+½)α) − (2n+1)² sinh² α) − 1 ],
//! ```
//!
//! and, near contact, the asymptote of Cox & Brenner (1967, Chem. Eng. Sci.
//! 22:1753) λ = a/δ + (1/5) ln(a/δ) + 0.971 (its leading a/δ the squeeze film of
//! lubrication theory, Cox 1974). The series is summed to relative 1e-16 (its
//! terms fall like e^(−2nα): about 100 terms at δ/a = 0.02); it gives Brenner's
//! table (α = 1, h/a = 1.5431: λ = 3.0361), and meets the asymptote within
//! 0.24 % at δ/a = 0.1, 0.014 % at 0.02 (tests below).
//!
//! The run (`cases/dlmfd_wall_approach.toml`): D = 2a = 1, ν = 1, ρ = 1, the
//! sphere imposed (`Motion::Imposed`) at U = 0.1 down the z axis towards the
//! no-slip side z_lo, Re = ρ U a/μ = 0.05. One run per resolution and variant
//! sweeps the gaps: the sphere starts at δ/a = 1.6 in fluid at rest and moves at
//! U down to the last gap; λ at each reported gap is read as it passes (1/λ
//! interpolated linearly in δ between the two steps around it). Why one sweep
//! and not one run per gap at a fixed position: every run from rest carries the
//! start-up transient (a few a²/ν, docs/validations.md), and a run per gap would
//! pay it at every gap; the sweep pays it once, before δ/a = 1. The sweep is quasi-steady when the flow adapts faster than the
//! gap changes: the film adapts on δ²/ν, the flow around the sphere on a²/ν,
//! during which the gap changes by Re a = 0.05 a; the part of λ that is not the
//! film's varies slowly with δ (λ − a/δ goes from 1.13 at δ/a = 1 to 1.46 at
//! 0.1), so the lag of the outer flow costs little. What is left of the
//! transient and the lag is reported at each gap: the relative change of
//! λ/λ_B over the last 0.05 a of travel.
//!
//! The box: 16 a × 16 a × 8 a, the sphere on the vertical axis; the lateral
//! sides no-slip 8 a from the axis, the top an outflow 6.4 a above the centre at
//! the start. Near the wall the sphere's disturbance is a Stokeslet with its
//! image system (Blake 1971), which decays like r⁻³ (the force is taken up by the
//! wall) instead of r⁻¹, so the other sides change λ little: measured by the
//! same sweep in a box twice as wide and tall (`wall-approach-box`).
//!
//! Variants, side by side at each gap: `resolved` (the gap refinement on,
//! `dlmfd.refine.gap_levels` down to cells of D/64, `gap_cells` = 2: the film
//! holds about two cells wherever it is narrower than two surface cells),
//! `neither` (off: the surface level across the film, no correction). The slot
//! of a third, `Variant::LubricationCorrected` (the unresolved mesh with a
//! lubrication force added below a cut-off gap), is named but not run here.
//!
//! Cost: the viscous-stage bound dt ≤ 0.5 h²/ν (`dlmfd::params`) holds at the
//! finest cell, so each gap level divides the step by 4. With `--checkpoint
//! DIR` a sweep writes its checkpoints on the plan's schedule and resumes from
//! them (`session`; its samples stored with them, the same bits as a sweep
//! run through), and a finished sweep leaves its record, which reports it
//! once the checkpoint is gone.

use super::figures::output_error;
use super::record::{Histories, Recorded, Scalars};
use super::session::{Checkpointing, Session};
use super::spheroid::cpu_seconds;
use crate::setup::from_text;
use crate::studies::report::{Figure, FromRecord, Report};
use dlmfd::checkpoint::hex;
use dlmfd::{DlmfdError, Motion, Setup};
use flow::Wall;
use math::Real;
use parallel::Comm;
use serde_json::json;
use std::f64::consts::PI;
use std::path::Path;
use std::time::Instant;

/// The case file (built in).
pub const CASE_FILE: (&str, &str) = (
    "cases/dlmfd_wall_approach.toml",
    include_str!("../../../cases/dlmfd_wall_approach.toml"),
);

/// The gaps δ/a reported, widest first; the first `GATED` are gated (3 %).
pub const GAPS: [Real; 6] = [1.0, 0.5, 0.25, 0.1, 0.05, 0.02];
pub const GATED: usize = 4;

/// The gate on λ of the resolved variant at the gated gaps.
pub const GATE: Real = 0.03;

/// The finest cells of the resolved variant, per diameter, at every surface
/// resolution: D/64 (the film at δ/a = 0.0625 holds two of them).
pub const FINEST_CELLS_PER_D: u32 = 64;

/// The gap levels of the resolved variant at `cells_per_d` (3 at 8 cells/D, 2 at 16).
pub fn gap_levels(cells_per_d: u32) -> u8 {
    (FINEST_CELLS_PER_D / cells_per_d.max(1)).max(1).ilog2() as u8
}

/// Brenner's (1961) λ = F/(6π μ a U) of a sphere moving at U normal to a no-slip
/// plane at the gap `gap` = δ/a (the exact series of the header).
pub fn brenner(gap: Real) -> Real {
    let alpha = (1.0 + gap).acosh();
    let (s1, s2) = (alpha.sinh(), (2.0 * alpha).sinh());
    let mut sum = 0.0;
    for n in 1..100_000 {
        let n = n as Real;
        let k = 2.0 * n + 1.0;
        let num = 2.0 * (k * alpha).sinh() + k * s2;
        let den = 4.0 * ((n + 0.5) * alpha).sinh().powi(2) - k * k * s1 * s1;
        let t = n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0)) * (num / den - 1.0);
        sum += t;
        if t.abs() < 1e-16 * sum.abs() {
            break;
        }
    }
    4.0 / 3.0 * s1 * sum
}

/// Cox & Brenner's (1967) near-contact λ = a/δ + (1/5) ln(a/δ) + 0.971.
pub fn cox_brenner(gap: Real) -> Real {
    1.0 / gap + 0.2 * (1.0 / gap).ln() + 0.971
}

/// The variants of one gap, side by side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// the gap refinement on: the film resolved by the mesh, no correction
    Resolved,
    /// the refinement off and no correction: the surface level across the film
    Neither,
    /// the refinement off and a lubrication force added (not run here: the slot
    /// for the correction, its rows to be reported beside the other two)
    LubricationCorrected,
}

impl Variant {
    pub fn name(self) -> &'static str {
        match self {
            Variant::Resolved => "resolved",
            Variant::Neither => "neither",
            Variant::LubricationCorrected => "lubrication-corrected",
        }
    }

    /// The gap levels of the variant at `cells_per_d` cells per diameter: the
    /// resolved one goes down to cells of D/`FINEST_CELLS_PER_D` (`gap_levels`).
    fn gap_levels(self, cells_per_d: u32) -> u8 {
        match self {
            Variant::Resolved => gap_levels(cells_per_d),
            Variant::Neither | Variant::LubricationCorrected => 0,
        }
    }
}

/// The variants this study runs (the lubrication-corrected one is a slot).
pub const VARIANTS: [Variant; 2] = [Variant::Resolved, Variant::Neither];

/// One sweep: the case file at `cells_per_d`, the variant's gap levels, from
/// `start` to `end` (δ/a), the box `scale` times the file's.
#[derive(Clone)]
pub struct WallRun {
    pub cells_per_d: u32,
    /// the box, in times the file's
    pub scale: u32,
    pub variant: Variant,
    pub setup: Setup,
    pub radius: Real,
    pub speed: Real,
    pub start: Real,
    pub end: Real,
    pub t_end: Real,
}

impl WallRun {
    pub fn new(
        cells_per_d: u32,
        variant: Variant,
        start: Real,
        end: Real,
        scale: u32,
    ) -> Result<WallRun, crate::Error> {
        let (file, text) = CASE_FILE;
        let mut t_end = 0.0;
        let setup = from_text(text, file, |case| {
            if scale > 1 {
                let r = &mut case.domain.roots;
                r.iter_mut().for_each(|n| *n *= scale);
            }
            let Some(d) = case.dlmfd.as_mut() else { return };
            d.refine.cells_per_diameter = cells_per_d;
            d.refine.gap_levels = variant.gap_levels(cells_per_d) as u32;
            let l = case.domain.roots.map(|n| n as Real * case.domain.root_size);
            if let Some(p) = d.particles.first_mut() {
                let a = 0.5 * p.diameter.unwrap_or(0.0);
                p.centre = [0.5 * l[0], 0.5 * l[1], a * (1.0 + start)];
                let u = -p.velocity[2];
                t_end = (start - end) * a / u;
            }
            if let Some(f) = case.flow.as_mut() {
                f.end_time = t_end;
            }
        })?;
        let p = setup.particles.first();
        let ok = setup.particles.len() == 1
            && p.is_some_and(|p| {
                p.shape.is_sphere()
                    && p.motion == Motion::Imposed
                    && p.velocity[0] == 0.0
                    && p.velocity[1] == 0.0
                    && p.velocity[2] < 0.0
                    && p.trajectory.is_some_and(|t| !t.oscillates())
            })
            && setup.initial.velocity == [0.0; 3]
            && setup.flow.nu > 0.0
            && matches!(setup.bc.sides[4], Wall::NoSlip { velocity } if velocity == [0.0; 3])
            && t_end > 0.0;
        let (Some(p), true) = (p, ok) else {
            return Err(DlmfdError::Param {
                what: "the wall-approach case file's particle, its motion, the fluid or the approached side z_lo",
                value: setup.particles.len() as Real,
                allowed: "one imposed sphere moving down z at a constant speed, fluid at rest, nu > 0, z_lo a resting no-slip wall, start > end",
            }
            .into());
        };
        Ok(WallRun {
            cells_per_d,
            scale,
            variant,
            radius: p.radius,
            speed: -p.velocity[2],
            start,
            end,
            t_end,
            setup,
        })
    }

    /// The figures' name: the study, the resolution, the variant (and the box
    /// when it is not the file's).
    pub fn tag(&self, name: &str) -> String {
        let boxed = if self.scale > 1 {
            format!(" box x{}", self.scale)
        } else {
            String::new()
        };
        format!(
            "{name} {} cells/D {}{boxed}",
            self.cells_per_d,
            self.variant.name()
        )
    }

    /// Re = ρ U a/μ.
    pub fn reynolds(&self) -> Real {
        self.speed * self.radius / self.setup.flow.nu
    }

    /// What a checkpoint of this sweep must match (`session`).
    pub fn describe(&self) -> String {
        format!(
            "wall approach at {} cells/D, {}, delta/a {} to {}, box x{}",
            self.cells_per_d,
            self.variant.name(),
            self.start,
            self.end,
            self.scale
        )
    }

    /// The checkpoint's and the record's file stem.
    pub fn stem(&self) -> String {
        let boxed = if self.scale > 1 {
            format!("-box{}", self.scale)
        } else {
            String::new()
        };
        format!(
            "wall-approach-{}-{}{boxed}-{}-{}",
            self.cells_per_d,
            self.variant.name(),
            self.start,
            self.end
        )
    }
}

/// One step of a sweep.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Sample {
    pub t: Real,
    /// δ/a at the end of the step (where the force is recorded)
    pub gap: Real,
    pub lambda: Real,
    pub cells: usize,
    pub gap_cells: usize,
    pub steps: u64,
    pub wall_s: Real,
}

/// What a sweep measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WallResult {
    pub history: Vec<Sample>,
    pub cells_max: usize,
    pub steps: u64,
    pub wall_s: Real,
    pub cpu_s: Real,
    pub uzawa_per_step: Real,
    pub finest_level: u8,
    /// the record it was reported from (None: run, or reported from its checkpoint)
    #[serde(skip)]
    pub from_record: Option<FromRecord>,
}

impl Sample {
    /// The sample as the words a checkpoint and a record keep.
    fn words(&self) -> [Real; 7] {
        [
            self.t,
            self.gap,
            self.lambda,
            self.cells as Real,
            self.gap_cells as Real,
            self.steps as Real,
            self.wall_s,
        ]
    }
    fn of(w: [Real; 7]) -> Sample {
        Sample {
            t: w[0],
            gap: w[1],
            lambda: w[2],
            cells: w[3] as usize,
            gap_cells: w[4] as usize,
            steps: w[5] as u64,
            wall_s: w[6],
        }
    }
}

impl Recorded for WallResult {
    const STUDY: &'static str = "approach";

    fn write(&self, s: &mut Scalars, h: &mut Histories) {
        s.count("cells_max", self.cells_max as u64);
        s.count("steps", self.steps);
        s.real("wall_s", self.wall_s);
        s.real("cpu_s", self.cpu_s);
        s.real("uzawa_per_step", self.uzawa_per_step);
        s.count("finest_level", self.finest_level as u64);
        let rows: Vec<[Real; 7]> = self.history.iter().map(Sample::words).collect();
        h.put(
            "history",
            [
                "t",
                "gap",
                "lambda",
                "cells",
                "gap_cells",
                "steps",
                "wall_s",
            ],
            &rows,
        );
    }

    fn read(s: &Scalars, h: &Histories) -> Result<WallResult, String> {
        Ok(WallResult {
            history: h.get::<7>("history")?.into_iter().map(Sample::of).collect(),
            cells_max: s.get_count("cells_max")? as usize,
            steps: s.get_count("steps")?,
            wall_s: s.get_real("wall_s")?,
            cpu_s: s.get_real("cpu_s")?,
            uzawa_per_step: s.get_real("uzawa_per_step")?,
            finest_level: s.get_count("finest_level")? as u8,
            from_record: None,
        })
    }
}

/// The sweep: steps until the end time, adapting as `octograin run` does,
/// checkpointed by `plan` as `STEM.dlmfd.ckpt.h5` (`WallRun::stem`).
pub fn run(
    comm: &Comm,
    case: &WallRun,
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
        brenner,
        |dl| {
            let fz = dl.series.last().expect("one record per step").force[2];
            (dl.particles[0].centre[2] / a - 1.0, fz)
        },
    )
}

/// Where a sweep keeps its checkpoints: the plan (None: none), the file's
/// stem and the run's description, which a checkpoint must match.
pub struct Checkpointed<'a> {
    pub plan: Option<&'a Checkpointing>,
    pub stem: String,
    pub describe: String,
}

/// Steps `setup` to `t_end`, adapting as `octograin run` does, and samples each
/// step: `measure` gives the gap δ/a and the force resisting the motion, λ is
/// that force over 6π μ a U (`reference`: the exact λ, for the progress lines).
/// Checkpointed as `at` says; a finished sweep's record reports it.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    comm: &Comm,
    s: &Setup,
    t_end: Real,
    a: Real,
    u: Real,
    at: Checkpointed,
    reference: fn(Real) -> Real,
    measure: impl Fn(&dlmfd::Dlmfd) -> (Real, Real),
) -> Result<WallResult, crate::Error> {
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let mut session = Session::new(at.plan, &at.stem, at.describe);
    if let Some((mut r, from)) = session.recorded::<WallResult>(comm)? {
        r.from_record = Some(from);
        return Ok(r);
    }
    let (h, shell) = (s.surface_h(), s.refine.shell);
    let mu = s.params.rho_f * s.flow.nu;
    let mut history = Vec::new();
    let (mut wall_before, mut cpu_before, mut finished) = (0.0, 0.0, false);
    let (mut cells_max, mut finest) = (0, 0);
    let (mut flow, mut dl) = match session.resume(comm, s)? {
        Some(r) => {
            let v = &r.driver;
            history = session
                .driver_words::<7>(v, "history")?
                .into_iter()
                .map(Sample::of)
                .collect();
            let [[cm, fl, wb, cb]] = session.driver_words(v, "figures")?[..] else {
                return Err(session.corrupt("figures").into());
            };
            (cells_max, finest) = (cm as usize, fl as u8);
            (wall_before, cpu_before) = (wb, cb);
            finished = v["finished"].as_bool() == Some(true);
            (r.flow, r.dl)
        }
        None => s.start(comm)?,
    };
    cells_max = cells_max.max(flow.tree.len());
    let wall = |t0: &Instant| wall_before + t0.elapsed().as_secs_f64();
    let driver = |history: &[Sample], cells_max: usize, finest: u8| {
        let flat: Vec<Real> = history.iter().flat_map(Sample::words).collect();
        json!({
            "history": hex(&flat),
            "figures": hex(&[cells_max as Real, finest as Real, wall(&t0),
                cpu_before + cpu_seconds() - c0]),
        })
    };
    while !finished && flow.t < t_end * (1.0 - 1e-12) {
        let due = s.adapt_every > 0 && dl.steps % s.adapt_every == 0;
        if dl.steps > 0 && (due || dl.strayed(shell, h)) {
            dl.adapt(comm, &mut flow, &s.adapt, &s.refine)?;
        }
        let st = dl.step(comm, &mut flow)?;
        cells_max = cells_max.max(flow.tree.len());
        finest = finest.max(
            (0..flow.tree.len())
                .map(|i| flow.tree.level(i))
                .max()
                .unwrap_or(0),
        );
        let (gap, f) = measure(&dl);
        let sample = Sample {
            t: flow.t,
            gap,
            lambda: f / (6.0 * PI * mu * a * u),
            cells: flow.tree.len(),
            gap_cells: st.gap_cells,
            steps: dl.steps,
            wall_s: wall(&t0),
        };
        history.push(sample);
        if std::env::var_os("OCTOGRAIN_PROGRESS").is_some() && comm.is_root() && dl.steps % 50 == 0
        {
            eprintln!(
                "step {} t {:.4} gap/a {:.4} lambda {:.4} exact {:.4} cells {} gap cells {} dt {:.3e} uzawa {}",
                dl.steps,
                flow.t,
                gap,
                sample.lambda,
                reference(gap),
                sample.cells,
                sample.gap_cells,
                st.flow.dt,
                st.uzawa.iterations
            );
        }
        if flow.t < t_end * (1.0 - 1e-12) {
            session.after_step(comm, &flow, &dl, || driver(&history, cells_max, finest))?;
        }
    }
    if !finished {
        session.finish(comm, &flow, &dl, driver(&history, cells_max, finest))?;
    }
    let result = WallResult {
        history,
        cells_max,
        steps: dl.steps,
        // a finished checkpoint's times are the run's, not this reading of it
        wall_s: if finished { wall_before } else { wall(&t0) },
        cpu_s: cpu_before + if finished { 0.0 } else { cpu_seconds() - c0 },
        uzawa_per_step: dl.uzawa_iterations as Real / dl.steps.max(1) as Real,
        finest_level: finest,
        from_record: None,
    };
    if at.plan.is_some() && (!finished || !session.record_path().is_file()) {
        session.save_record(comm, &result)?;
    }
    Ok(result)
}

/// λ as the sweep passed the gap `g` (δ/a): 1/λ interpolated linearly in δ
/// between the two samples around it, with the later sample's cost; None when
/// the sweep did not pass it.
pub fn at_gap(history: &[Sample], g: Real) -> Option<(Real, Sample)> {
    let k = history.iter().position(|s| s.gap <= g)?;
    let b = history[k];
    if k == 0 {
        return (b.gap == g).then_some((b.lambda, b));
    }
    let a = history[k - 1];
    let w = (a.gap - g) / (a.gap - b.gap);
    let inv = (1.0 - w) / a.lambda + w / b.lambda;
    Some((1.0 / inv, b))
}

/// The relative change of λ/λ_B over the last `travel` (δ/a) before the gap `g`:
/// what is left of the start-up transient (and of the outer flow's lag).
fn drift(history: &[Sample], g: Real, travel: Real) -> Option<Real> {
    let (l1, _) = at_gap(history, g)?;
    let (l0, _) = at_gap(history, g + travel)?;
    Some((l1 / brenner(g)) / (l0 / brenner(g + travel)) - 1.0)
}

/// The figures of one sweep at the gaps it passed.
fn sweep_figures(
    name: &str,
    case: &WallRun,
    r: &WallResult,
    gaps: &[Real],
    gated: usize,
) -> Vec<Figure> {
    let source = "Brenner 1961 (exact series; docs/validation.md §4)";
    let mut out = Vec::new();
    for (i, &g) in gaps.iter().enumerate() {
        let Some((lambda, s)) = at_gap(&r.history, g) else {
            continue;
        };
        let tag = format!("{} delta/a {g}", case.tag(name));
        let gate = if i < gated && case.variant == Variant::Resolved {
            GATE
        } else {
            Real::INFINITY
        };
        let src = if gate.is_finite() {
            source
        } else {
            "reported; the reference: Brenner 1961"
        };
        out.push(Figure::against(
            tag.clone(),
            "lambda = F / (6 pi mu a U)",
            lambda,
            brenner(g),
            gate,
            src,
            s.cells,
            s.steps,
            s.wall_s,
        ));
        let info = |metric: &str, v: Real| {
            Figure::against(
                tag.clone(),
                metric,
                v,
                0.0,
                Real::INFINITY,
                "reported",
                s.cells,
                s.steps,
                s.wall_s,
            )
        };
        out.push(info("cells in gaps", s.gap_cells as Real));
        out.push(Figure::against(
            tag.clone(),
            "lambda against Cox & Brenner 1967 a/delta + ln(a/delta)/5 + 0.971",
            lambda,
            cox_brenner(g),
            Real::INFINITY,
            "reported; Cox & Brenner 1967 (near contact)",
            s.cells,
            s.steps,
            s.wall_s,
        ));
        if let Some(d) = drift(&r.history, g, 0.05) {
            out.push(info(
                "change of lambda/lambda_Brenner over the last 0.05 a",
                d,
            ));
        }
    }
    let tag = format!("{} sweep", case.tag(name));
    let (cells, steps, wall) = (r.cells_max, r.steps, r.wall_s);
    let info = |metric: &str, v: Real| {
        Figure::against(
            tag.clone(),
            metric,
            v,
            0.0,
            Real::INFINITY,
            "reported",
            cells,
            steps,
            wall,
        )
    };
    out.push(info("Reynolds number U a / nu", case.reynolds()));
    out.push(info("max cells", r.cells_max as Real));
    out.push(info("finest level", r.finest_level as Real));
    out.push(info("uzawa iterations per step", r.uzawa_per_step));
    out.push(info("CPU time (s)", r.cpu_s));
    out
}

/// Where the sweeps start (δ/a; see the header).
pub const START_GAP: Real = 1.6;

/// One sweep of a study: the resolution, the variants, the gaps (δ/a) it runs
/// between, how many of `GAPS` are gated, the box.
struct Plan {
    n: u32,
    variants: &'static [Variant],
    start: Real,
    end: Real,
    gated: usize,
    scale: u32,
}

/// `wall-approach`: 8 cells/D down to δ/a = 0.018 (every row), 16 cells/D down
/// to 0.098 (the gated rows: 1, 0.5, 0.25, 0.1, gated on the resolved variant),
/// both variants each, and the box check (8 cells/D, the box twice as wide and
/// tall, to δ/a = 1; also `wall-approach-box` alone); `wall-approach-N`: N
/// cells/D, both variants, every row at 8, the gated rows (to δ/a = 0.098),
/// gated, from 16 (`-N-resolved`, `-N-neither`: one variant); `--quick`: 8 cells/D, the resolved variant from
/// δ/a = 1.2 to 0.98 (the row δ/a = 1), no gate. `--out DIR`: the PNG of λ
/// against δ/a with Brenner's series and Cox & Brenner's asymptote, and each
/// sweep's CSV.
pub fn validate(
    comm: &Comm,
    name: &str,
    rest: &str,
    quick: bool,
    out: Option<&Path>,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    let both: &'static [Variant] = &VARIANTS;
    let plan = |n, variants, start, end, gated, scale| Plan {
        n,
        variants,
        start,
        end,
        gated,
        scale,
    };
    let plans: Vec<Plan> = match (rest, quick) {
        (_, true) => vec![plan(8, &[Variant::Resolved], 1.2, 0.98, 0, 1)],
        ("", false) => vec![
            plan(8, both, START_GAP, 0.018, 0, 1),
            plan(16, both, START_GAP, 0.098, GATED, 1),
            plan(8, &[Variant::Neither], START_GAP, 0.98, 0, 2),
        ],
        ("-box", false) => vec![plan(8, &[Variant::Neither], START_GAP, 0.98, 0, 2)],
        (r, false) => {
            // `-N`, or `-N-resolved` / `-N-neither` for one variant
            let (r, variants) = match VARIANTS
                .iter()
                .find(|v| r.ends_with(&format!("-{}", v.name())))
            {
                Some(v) => (&r[..r.len() - v.name().len() - 1], std::slice::from_ref(v)),
                None => (r, both),
            };
            let n = r
                .strip_prefix('-')
                .and_then(|n| n.parse::<u32>().ok())
                .filter(|n| [8, 16, 32].contains(n))
                .ok_or(DlmfdError::Param {
                    what: "wall-approach resolution",
                    value: Real::NAN,
                    allowed: "wall-approach, wall-approach-box, or wall-approach-N[-resolved|-neither] with N = 8, 16, 32 cells per diameter",
                })?;
            // from 16 cells/D the gated rows only: below δ/a = 0.1 the resolved
            // film's time step (0.5 h²/ν at D/64) makes the sweep hours long
            let (gated, end) = if n >= 16 { (GATED, 0.098) } else { (0, 0.018) };
            vec![plan(n, variants, START_GAP, end, gated, 1)]
        }
    };
    let mut figures = Vec::new();
    let mut curves: Vec<(String, Vec<(Real, Real)>)> = Vec::new();
    for p in &plans {
        for &v in p.variants {
            let case = WallRun::new(p.n, v, p.start, p.end, p.scale)?;
            let r = run(comm, &case, ck)?;
            figures.extend(
                sweep_figures(name, &case, &r, &GAPS, p.gated)
                    .into_iter()
                    .map(|f| f.from(r.from_record.as_ref())),
            );
            if p.scale > 1 {
                continue;
            }
            curves.push((
                format!("{} cells/D, {}", p.n, v.name()),
                GAPS.iter()
                    .filter_map(|&g| at_gap(&r.history, g).map(|(l, _)| (g, l)))
                    .collect(),
            ));
            if let (Some(dir), true) = (out, comm.is_root()) {
                let path = dir.join(format!("{name}-{}-{}.csv", p.n, v.name()));
                let head = "t,gap_over_a,lambda,brenner,cells,gap_cells\n".to_string();
                let text: String = std::iter::once(head)
                    .chain(r.history.iter().map(|s| {
                        format!(
                            "{},{},{},{},{},{}\n",
                            s.t,
                            s.gap,
                            s.lambda,
                            brenner(s.gap),
                            s.cells,
                            s.gap_cells
                        )
                    }))
                    .collect();
                std::fs::write(&path, text).map_err(|e| output_error(&path, e))?;
            }
        }
    }
    if let (Some(dir), true) = (out, comm.is_root()) {
        plot(dir, name, &curves)?;
    }
    Ok(Report::of(name, figures))
}

/// The PNG of λ against δ/a, log-log: the runs' points, Brenner's series and
/// Cox & Brenner's asymptote.
fn plot(
    dir: &Path,
    name: &str,
    curves: &[(String, Vec<(Real, Real)>)],
) -> Result<(), crate::Error> {
    use io::plot::{write_png, Curve, Plot};
    let dense: Vec<Real> = (0..=60)
        .map(|k| 0.01 * (200.0f64).powf(k as Real / 60.0))
        .collect();
    let series: Vec<(Real, Real)> = dense.iter().map(|&g| (g, brenner(g))).collect();
    let near: Vec<(Real, Real)> = dense
        .iter()
        .filter(|&&g| g <= 0.5)
        .map(|&g| (g, cox_brenner(g)))
        .collect();
    let mut cs: Vec<Curve> = curves
        .iter()
        .map(|(l, p)| Curve {
            label: l,
            points: p,
            reference: false,
        })
        .collect();
    cs.push(Curve {
        label: "Brenner 1961 (exact series)",
        points: &series,
        reference: true,
    });
    cs.push(Curve {
        label: "Cox & Brenner 1967: a/delta + ln(a/delta)/5 + 0.971",
        points: &near,
        reference: true,
    });
    let path = dir.join(format!("{name}.png"));
    write_png(
        &path,
        &Plot {
            title: "sphere approaching a no-slip wall, Stokes flow",
            x_label: "gap delta/a",
            y_label: "lambda = F / (6 pi mu a U)",
            curves: &cs,
            log_x: true,
            log_y: true,
        },
    )
    .map_err(|e| output_error(&path, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_gives_brenners_table() {
        // reference: Brenner 1961, Table 1 (λ at α = 0.5, 1, 1.5, 2, 3; h/a = cosh α),
        // as reprinted in Happel & Brenner 1965, Table 7-4.1
        for (alpha, lambda) in [
            (0.5, 9.2518),
            (1.0, 3.0361),
            (1.5, 1.8375),
            (2.0, 1.4129),
            (3.0, 1.1252),
        ] {
            let gap = (alpha as Real).cosh() - 1.0;
            let l = brenner(gap);
            assert!(
                (l - lambda).abs() < 6e-5,
                "alpha {alpha}: {l} against {lambda}"
            );
        }
    }

    #[test]
    fn the_series_meets_the_near_and_far_limits() {
        // reference: Cox & Brenner 1967 eq. 4.2 near contact (its error O(δ/a ln δ/a));
        // far away the method of reflections, λ = 1 + (9/8)(a/h) + (81/64)(a/h)² + O((a/h)³)
        // (Lorentz 1907; Happel & Brenner 1965 eq. 7-4.28)
        for (gap, tol) in [(0.02, 2e-4), (0.05, 1e-3), (0.1, 3e-3)] {
            let (l, c) = (brenner(gap), cox_brenner(gap));
            assert!(((l - c) / l).abs() < tol, "gap {gap}: {l} against {c}");
        }
        let h = 30.0;
        let x = 1.0 / h;
        let reflections = 1.0 + 9.0 / 8.0 * x + 81.0 / 64.0 * x * x;
        assert!((brenner(h - 1.0) - reflections).abs() < 2.0 * x * x * x);
    }

    #[test]
    fn the_interpolation_is_exact_for_lambda_inverse_linear_in_the_gap() {
        // reference: exact (1/λ linear in δ is interpolated exactly)
        let s = |gap: Real| Sample {
            t: 0.0,
            gap,
            lambda: 1.0 / (0.2 + 0.7 * gap),
            cells: 1,
            gap_cells: 0,
            steps: 1,
            wall_s: 0.0,
        };
        let h = [s(1.2), s(1.05), s(0.97), s(0.8)];
        let (l, _) = at_gap(&h, 1.0).unwrap();
        assert!((l - 1.0 / 0.9).abs() < 1e-14);
        assert!(at_gap(&h, 0.5).is_none());
    }
}
