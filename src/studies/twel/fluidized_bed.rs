//! `octograin validate meso-bed`: the fluidized bed of Esteghamatian, Rahmani
//! & Wachs 2017 in the meso model, with three kernels/drags.
//!
//! The case (`cases/twel_fluidized_bed.toml`, docs/validation.md §8): 2000
//! monodisperse spheres (d = 1 mm, ρ_p/ρ_f = 10) in a 10 × 10 × 35 d box,
//! periodic laterally, the fluid blown in uniformly through the floor (an
//! inlet, whose velocity is the superficial one) at Re_in = ρ_f u_in d/μ = 6,
//! u_in/u_mf = 3 with u_mf Wen & Yu's (1966) (ν chosen so that Re_mf = 2).
//! Three variants, the same grains:
//!
//! - `BC`: the bounding cube on cells of 1.25 d, Δt = 0.5 ms (the file's 1 ms
//!   blows up with it);
//! - `GK`: the Gaussian kernel, σ = 1.5 d, on the same cells;
//! - `GK + stochastic`: the Gaussian kernel with the Ornstein–Uhlenbeck drag
//!   fluctuation of the case's `[twel.stochastic]` table (Esteghamatian et al.
//!   2017, §3): a placeholder table until it is calibrated from micro (DLM/FD)
//!   runs, stated as such in the case.
//!
//! Measured over the window t ≥ `SETTLED` (the bed fluidized and expanded,
//! `bed`): the time means of Δp against the buoyant weight per area W (a
//! fluidized bed carries it, −Δp A = M_p (ρ_p − ρ_f) g/ρ_p; gate 1 %), the
//! bed height H = 2 (z̄ − z_floor) and mean ε (reported against the
//! Richardson & Zaki estimate of §8, ε ≈ 0.47, H ≈ 20 d), the granular
//! temperatures θ_x, θ_z, the ε profile, the wall time, particle-steps/s (DEM)
//! and cell-steps/s (fluid). `--out DIR`: PNGs of θ_x(t), θ_z(t) of the three
//! variants on one plot, ε(z) and Δp(t)/W. `--quick`: `GK + stochastic` to
//! t = 0.5 s, the Δp gate over t ≥ 0.4 s.

pub use super::bed::Variant;
use super::bed::{self, Balance, Grains, Layers};
use crate::studies::report::{Figure, Report};
use math::Real;
use parallel::Comm;
use std::path::Path;
use std::time::Instant;

const FILE: &str = "cases/twel_fluidized_bed.toml";
const TEXT: &str = include_str!("../../../cases/twel_fluidized_bed.toml");
/// the floor the grains stand on (the domain's z− side, m) and d
const Z_FLOOR: Real = 0.0;
const D: Real = 1e-3;
/// the full run's end and the start of its averaging window (s)
const T_END: Real = 2.0;
const SETTLED: Real = 0.5;
const SOURCE_W: &str = "buoyant weight per area, docs/validation.md §8 (Kunii & Levenspiel 1991)";
const SOURCE_RZ: &str = "Richardson & Zaki estimate, docs/validation.md §8 (reported)";

/// `text` with `from` replaced by `to` (which must be there once).
fn edited(text: &str, from: &str, to: &str) -> Result<String, crate::Error> {
    if text.matches(from).count() != 1 {
        return Err(crate::Error::UnknownCase(format!(
            "{FILE}: expected one '{from}' to change"
        )));
    }
    Ok(text.replacen(from, to, 1))
}

/// The case text of a variant: the file as it is (GK + stochastic), without
/// its stochastic table (GK), or that with the bounding cube (BC).
fn case_text(label: &str) -> Result<String, crate::Error> {
    let start = TEXT.find("\n[twel.stochastic]\n").ok_or_else(|| {
        crate::Error::UnknownCase(format!("{FILE}: expected a [twel.stochastic] table"))
    })? + 1;
    let end = TEXT[start..]
        .find("\n\n")
        .map_or(TEXT.len(), |e| start + e + 2);
    let plain = format!("{}{}", &TEXT[..start], &TEXT[end..]);
    match label {
        "GK + stochastic" => Ok(TEXT.to_string()),
        "GK" => Ok(plain),
        // the cube's ε falls lower and jumps as grains cross the faces: at the
        // file's 1 ms the explicit drag let the fluid blow up (t = 0.25 s)
        _ => edited(
            &edited(
                &plain,
                "kernel = \"gaussian\"\nkernel_width = 1.5\n",
                "kernel = \"bounding_cube\"\n",
            )?,
            "fixed_dt = 1e-3",
            "fixed_dt = 5e-4",
        ),
    }
}

/// One variant of the case file run to `t_end`, averaged over t ≥ `t_avg`.
pub fn run(
    comm: &Comm,
    label: &'static str,
    t_end: Real,
    t_avg: Real,
) -> Result<Variant, crate::Error> {
    run_text(comm, &case_text(label)?, label, t_end, t_avg)
}

/// The bed of the case `text` (a meso case of grains on the domain's floor,
/// blown through from a z− inlet) run to `t_end`, averaged over t ≥ `t_avg`.
pub fn run_text(
    comm: &Comm,
    text: &str,
    label: &'static str,
    t_end: Real,
    t_avg: Real,
) -> Result<Variant, crate::Error> {
    let start = Instant::now();
    let mut case = crate::setup::parse(text, FILE)?;
    if let Some(f) = case.flow.as_mut() {
        f.end_time = t_end;
    }
    let rho_f = case.twel.as_ref().map_or(1000.0, |t| t.fluid_density);
    let (mut flow, mut dem, mut meso) = crate::run::twel::build(comm, &case)?;
    let layers = Layers::of(&flow);
    let area = bed::area(&flow);
    let u_in = bed::inlet_velocity(&flow);
    let weight = Grains::of(comm, &dem, rho_f, area).weight_per_area;
    let mut series = Vec::new();
    let mut sums = [0.0; 6];
    let mut profile = vec![0.0; layers.n];
    let mut max_volume_defect: Real = 0.0;
    let mut balance = Balance::default();
    while flow.t < t_end * (1.0 - 1e-12) {
        let st = meso.step(comm, &mut flow, &mut dem)?;
        max_volume_defect = max_volume_defect.max(st.volume_defect());
        let dp = bed::pressure_drop(comm, &flow, &layers, rho_f);
        let g = Grains::of(comm, &dem, rho_f, area);
        let (h, e) = g.bed(Z_FLOOR, area);
        series.push([flow.t, dp / weight, g.theta_x, g.theta_z, h / D]);
        if flow.t >= t_avg * (1.0 - 1e-12) {
            let s = st.load_on_grains[2] - g.buoyancy;
            balance.add(flow.t, st.dt, g.momentum_z, s);
            let eps = layers.means(comm, &bed::eps(&flow));
            for (s, v) in sums.iter_mut().zip([1.0, dp, h, e, g.theta_x, g.theta_z]) {
                *s += v;
            }
            for (p, e) in profile.iter_mut().zip(&eps) {
                *p += e;
            }
        }
    }
    let n = sums[0].max(1.0);
    let (support, floor) = balance.means(weight * area);
    let profile = profile
        .iter()
        .enumerate()
        .map(|(k, p)| ((layers.z(k) - Z_FLOOR) / D, p / n))
        .collect();
    Ok(Variant {
        label,
        series,
        dp: sums[1] / n,
        weight,
        support: support / area,
        floor: floor / area,
        height: sums[2] / n,
        eps_bed: sums[3] / n,
        theta_x: sums[4] / n,
        theta_z: sums[5] / n,
        u_in,
        nu: case.flow.as_ref().map_or(Real::NAN, |f| f.nu),
        profile,
        cells: flow.tree.len(),
        grains: dem.global_count(comm),
        steps: flow.step,
        sub_steps: meso.sub_steps,
        coupled_over_dem: meso.stages.total() / meso.stages.seconds_of("dem"),
        max_volume_defect,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// The figures of one variant.
fn figures(name: &str, v: &Variant, gate: Real) -> Vec<Figure> {
    let tag = format!("{name} {}", v.label);
    let (c, s, w) = (v.cells, v.steps, v.wall_s);
    let reported = |metric: &str, value: Real, reference: Real, source: &str| {
        Figure::against(
            tag.clone(),
            metric,
            value,
            reference,
            Real::INFINITY,
            source,
            c,
            s,
            w,
        )
    };
    let mut f = vec![
        Figure::against(
            tag.clone(),
            "dp (Pa) vs buoyant weight per area",
            v.dp,
            v.weight,
            gate,
            SOURCE_W,
            c,
            s,
            w,
        ),
        reported(
            "fluid support S/A (Pa) vs buoyant weight per area",
            v.support,
            v.weight,
            SOURCE_W,
        ),
        reported(
            "floor contact force per area (Pa) vs buoyant weight per area",
            v.floor,
            v.weight,
            SOURCE_W,
        ),
        reported(
            "dp (Pa) vs fluid support S/A",
            v.dp,
            v.support,
            "model A: -integral of eps grad p = sum F_d (reported)",
        ),
        reported("bed height H (d)", v.height / D, 20.0, SOURCE_RZ),
        reported("bed mean eps", v.eps_bed, 0.47, SOURCE_RZ),
        reported("theta_x (m2/s2)", v.theta_x, 0.0, "reported"),
        reported("theta_z (m2/s2)", v.theta_z, 0.0, "reported"),
        reported(
            "Re_in",
            v.u_in * D / v.nu,
            6.0,
            "Esteghamatian et al. 2017 (docs/validation.md §8)",
        ),
        reported(
            "max |sum eps V + sum V_p - V|/V",
            v.max_volume_defect,
            0.0,
            "the kernel's identity (reported)",
        ),
        reported(
            "particle-steps/s",
            v.grains as Real * v.sub_steps as Real / w,
            0.0,
            "reported",
        ),
        reported("cell-steps/s", c as Real * s as Real / w, 0.0, "reported"),
        reported(
            "coupled step / its DEM sub-steps (time)",
            v.coupled_over_dem,
            2.0,
            "goal: at most 2, the DEM's own work the unit (reported)",
        ),
    ];
    for z in [2.5, 5.0, 10.0, 15.0, 20.0, 25.0] {
        if let Some(p) = v
            .profile
            .iter()
            .min_by(|a, b| (a.0 - z).abs().total_cmp(&(b.0 - z).abs()))
        {
            f.push(reported(
                &format!("eps at z = {:.3} d above the floor", p.0),
                p.1,
                0.0,
                "the eps profile (reported)",
            ));
        }
    }
    f
}

pub fn validate(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&Path>,
) -> Result<Report, crate::Error> {
    let (labels, t_end, t_avg): (&[&'static str], Real, Real) = if quick {
        (&["GK + stochastic"], 0.5, 0.4)
    } else {
        (&["BC", "GK", "GK + stochastic"], T_END, SETTLED)
    };
    let mut done = Vec::new();
    for &l in labels {
        done.push(run(comm, l, t_end, t_avg)?);
    }
    let figures = done.iter().flat_map(|v| figures(name, v, 0.01)).collect();
    if let (Some(dir), true) = (out, comm.is_root()) {
        super::bed_plots::write(dir, name, &done, t_avg)?;
    }
    Ok(Report::of(name, figures))
}
