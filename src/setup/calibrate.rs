//! `[calibrate]` → the micro runs of a calibration: each `[[calibrate.runs]]`
//! entry becomes the DLM/FD case it stands for, this file's `[domain]`,
//! `[mesh]`, `[flow]` and `[dlmfd]` with
//!
//! - n = round(φ V / (π d³/6)) fixed spheres at a random packing of the
//!   periodic box (`shape::packing`, the run's seed), no two surfaces closer
//!   than `gap` d;
//! - the body force f along x (the mean pressure gradient −∇p = ρ_f f) that
//!   balances, per sphere, the closure's drag at the asked Re and ε = 1 − φ:
//!   the fluid of the box pushes ρ_f f V / n on each sphere, of which
//!   ρ_f f V_p is the mean pressure gradient's and the rest the drag,
//!
//!     ρ_f f (V/n − V_p) = F_d = 3π μ d F̂(Re, ε) s,   s = Re μ / (ρ_f d),
//!
//!   s the superficial slip (`twel::closure`'s normalisation). The run
//!   measures the Re it reaches; the bins use the measured, filtered one.
//!
//! A free run (`motion = "free"`) lets the spheres (density ρ_p) settle along
//! −x instead: the gravity g and the body force f together carry the spheres'
//! buoyant weight and nothing else, so that the mixture does not accelerate,
//!
//!   ρ_f f V = n (ρ_p − ρ_f) V_p g,   i.e. ρ_f f = φ (ρ_p − ρ_f) g,
//!
//! and a settling sphere's drag balances the rest of its weight,
//! F_d = (ρ_p − ρ_f) V_p g − ρ_f f V_p = ε (ρ_p − ρ_f) V_p g, which sets g from
//! the closure's F_d at the asked Re (the homogeneous sedimentation of
//! Yin & Koch 2007 and Uhlmann & Doychev 2014), unless the run gives its own
//! g (`gravity`: the spheres then settle at the Re that g gives). The mixture's momentum is then
//! conserved; it starts as that of zero volume flux at the asked slip
//! w = s/ε, (1 − φ)U_f + φV = 0, U_f − V = w: the fluid at U_f = φw and every
//! sphere at V = −(1 − φ)w, so that the run starts near its settled state
//! (from rest, heavy spheres overshoot: at ρ_p/ρ_f = 10 and φ = 0.5 the start
//! from rest met CFL 1.5 in 11 steps).
//!
//! and the filter (`calibrate::filter`) and closure the samples are made with;
//! `check_meso`: the meso case a calibration names, of the same grains, fluid,
//! cells, kernel and closure.

use super::dlmfd::bad;
use calibrate::filter::FilterParams;
use case::{Case, CaseError, MotionSpec, ParticleShape, ParticleSpec};
use math::Real;
use shape::packing::{random_spheres, PackingParams};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use twel::projection::{Kernel, ProjectionParams};
use twel::DragLaw;

/// Monte Carlo sweeps after a packing's inflation (`shape::packing`).
pub const SETTLE_SWEEPS: usize = 200;
/// Sweeps a packing's inflation may take.
pub const MAX_SWEEPS: usize = 50_000;

/// One micro run of a calibration.
#[derive(Clone, Debug)]
pub struct ArrayRun {
    /// its place in `[[calibrate.runs]]`
    pub index: usize,
    pub n: usize,
    /// the packing's own n π d³ / (6 V)
    pub solid_fraction: Real,
    pub re_target: Real,
    pub seed: u64,
    /// f along x (m/s²)
    pub body_force: Real,
    /// free: the spheres settle (gravity along −x, m/s²; 0 when fixed)
    pub gravity: Real,
    pub free: bool,
    /// the DLM/FD case of the run
    pub case: Case,
}

/// The closure of `[calibrate]` (the case reader checked its name).
pub fn closure(k: &case::CalibrateSpec) -> DragLaw {
    DragLaw::ALL
        .into_iter()
        .find(|l| l.name() == k.closure)
        .unwrap_or(DragLaw::Esteghamatian2017)
}

/// The filter of `[calibrate]` on `case`'s domain.
pub fn filter(case: &Case, file: &str) -> Result<FilterParams, CaseError> {
    let k = case
        .calibrate
        .as_ref()
        .ok_or_else(|| CaseError::MissingKey {
            file: file.to_string(),
            line: None,
            key: "calibrate".into(),
            allowed: case::keys::allowed("calibrate").into(),
        })?;
    let level = case::calibrate_check::filter_level(case).ok_or_else(|| {
        bad(
            file,
            "calibrate.filter_width".into(),
            k.filter_width,
            case::keys::allowed("calibrate.filter_width").into(),
        )
    })?;
    let kernel = match k.kernel.as_str() {
        "gaussian" if k.diffusion == "explicit" => Kernel::GaussianExplicit {
            sigma: k.kernel_width,
        },
        "gaussian" => Kernel::Gaussian {
            sigma: k.kernel_width,
            steps: k.diffusion_steps as usize,
        },
        _ => Kernel::BoundingCube,
    };
    Ok(FilterParams {
        level,
        projection: ProjectionParams {
            kernel,
            diameter: k.diameter,
            tolerance: 1e-10,
        },
        samples: 4,
    })
}

/// The micro runs of the calibration case `case` (read by `setup::load`).
pub fn arrays(case: &Case, file: &str) -> Result<Vec<ArrayRun>, CaseError> {
    let Some(k) = case.calibrate.as_ref() else {
        return Err(CaseError::MissingKey {
            file: file.to_string(),
            line: None,
            key: "calibrate".into(),
            allowed: case::keys::allowed("calibrate").into(),
        });
    };
    let (Some(f), Some(dl)) = (&case.flow, &case.dlmfd) else {
        return Err(CaseError::MissingKey {
            file: file.to_string(),
            line: None,
            key: "dlmfd".into(),
            allowed: case::keys::allowed("calibrate").into(),
        });
    };
    let dom = &case.domain;
    let lengths: [Real; 3] = std::array::from_fn(|a| dom.roots[a] as Real * dom.root_size);
    let volume: Real = lengths.iter().product();
    let d = k.diameter;
    let vp = PI * d * d * d / 6.0;
    let (rho, mu) = (dl.fluid_density, dl.fluid_density * f.nu);
    let law = closure(k);
    let mut runs = Vec::with_capacity(k.runs.len());
    for (i, r) in k.runs.iter().enumerate() {
        let at = |key: &str| format!("calibrate.runs[{i}].{key}");
        let n = (r.solid_fraction * volume / vp).round() as usize;
        if n == 0 {
            return Err(bad(
                file,
                at("solid_fraction"),
                r.solid_fraction,
                format!(
                    "at least one sphere of d = {d} in the box of volume {volume}: phi >= {}",
                    0.5 * vp / volume
                ),
            ));
        }
        let seed = if r.seed == 0 { i as u64 + 1 } else { r.seed };
        let packing = PackingParams {
            n,
            diameter: d,
            box_size: lengths,
            gap: k.gap * d,
            seed,
            settle: SETTLE_SWEEPS,
            max_sweeps: MAX_SWEEPS,
        };
        let centres = random_spheres(&packing)
            .map_err(|e| bad(file, at("solid_fraction"), r.solid_fraction, e.to_string()))?;
        let phi = packing.solid_fraction();
        let eps = 1.0 - phi;
        let s = r.re * mu / (rho * d);
        let drag = 3.0 * PI * mu * d * law.f_hat(r.re, eps) * s;
        let free = r.motion == "free";
        let (body_force, gravity) = if free {
            // the run's own gravity, or the closure's at the asked Re
            let g = if r.gravity > 0.0 {
                r.gravity
            } else {
                drag / (eps * (k.density - rho) * vp)
            };
            (phi * (k.density - rho) * g / rho, g)
        } else {
            (drag / (rho * (volume / n as Real - vp)), 0.0)
        };
        let mut run_case = case.clone();
        run_case.calibrate = None;
        // free: the zero-volume-flux start at the asked slip
        let w = if free { s / eps } else { 0.0 };
        if let Some(rf) = run_case.flow.as_mut() {
            rf.body_force = [body_force, 0.0, 0.0];
            if free {
                rf.initial = case::Initial::Uniform;
                rf.velocity = [phi * w, 0.0, 0.0];
            }
        }
        if let Some(rd) = run_case.dlmfd.as_mut() {
            let (density, motion) = if free {
                (k.density, MotionSpec::Free)
            } else {
                (rho, MotionSpec::Fixed)
            };
            rd.gravity = [-gravity, 0.0, 0.0];
            rd.particles = centres
                .iter()
                .map(|c| {
                    sphere(
                        d,
                        density,
                        motion,
                        std::array::from_fn(|a| dom.origin[a] + c[a]),
                    )
                })
                .collect();
        }
        runs.push(ArrayRun {
            index: i,
            n,
            solid_fraction: phi,
            re_target: r.re,
            seed,
            body_force,
            gravity,
            free,
            case: run_case,
        });
    }
    Ok(runs)
}

fn sphere(d: Real, density: Real, motion: MotionSpec, centre: math::Vec3) -> ParticleSpec {
    ParticleSpec {
        shape: ParticleShape::Sphere,
        diameter: Some(d),
        aspect_ratio: None,
        edge: None,
        vertices: None,
        parts: None,
        density,
        centre,
        orientation: [1.0, 0.0, 0.0, 0.0],
        velocity: [0.0; 3],
        omega: [0.0; 3],
        motion,
        amplitude: [0.0; 3],
        angular_amplitude: [0.0; 3],
        frequency: 0.0,
    }
}

/// The file `calibrate.meso_case` names, relative to the calibration case at
/// `case_path` (None: it names none).
pub fn meso_path(case: &Case, case_path: &Path) -> Option<PathBuf> {
    let m = Path::new(case.calibrate.as_ref()?.meso_case.as_deref()?);
    Some(if m.is_absolute() {
        m.to_path_buf()
    } else {
        case_path.parent().unwrap_or(Path::new(".")).join(m)
    })
}

/// The meso case `meso` (read from `path`, `meso_path`) against the micro
/// runs' spheres, fluid, cells, kernel and closure.
pub fn check_meso(case: &Case, file: &str, meso: &Case, path: &Path) -> Result<(), CaseError> {
    let Some(k) = case.calibrate.as_ref() else {
        return Ok(());
    };
    let m = k.meso_case.as_deref().unwrap_or("");

    let mismatch = |what: String| CaseError::OutOfRange {
        file: file.to_string(),
        line: None,
        key: "calibrate.meso_case".into(),
        value: format!("{m:?}"),
        allowed: format!("a meso case of the micro runs' grains and fluid: {what}"),
    };
    if meso.twel.is_none() {
        return Err(mismatch(format!("{} has no [twel] table", path.display())));
    }
    let same = |a: Real, b: Real| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    let d = case::twel_check::reference_diameter(meso).unwrap_or(Real::NAN);
    if !same(d, k.diameter) {
        return Err(mismatch(format!(
            "its grains' diameter {d} ({}: twel.diameter or the [[dem.insert]] spheres) differs from calibrate.diameter = {}",
            path.display(),
            k.diameter
        )));
    }
    let nu = |c: &Case| c.flow.as_ref().map_or(Real::NAN, |f| f.nu);
    if !same(nu(meso), nu(case)) {
        return Err(mismatch(format!(
            "its flow.nu = {} differs from this file's {}",
            nu(meso),
            nu(case)
        )));
    }
    let t = meso.twel.as_ref().expect("checked above");
    // the meso model's cells, kernel and closure: what the filter and C̄ stand for
    let cell = if t.cell_size > 0.0 {
        t.cell_size * d
    } else {
        meso.domain.root_size / (1u64 << meso.mesh.level) as Real
    };
    if !same(cell, k.filter_width * k.diameter) {
        return Err(mismatch(format!(
            "its meso cells of {} d ({cell} m) differ from calibrate.filter_width = {} d",
            cell / d,
            k.filter_width
        )));
    }
    if t.kernel != k.kernel || (t.kernel == "gaussian" && !same(t.kernel_width, k.kernel_width)) {
        return Err(mismatch(format!(
            "its kernel {:?} (width {} d) differs from calibrate.kernel {:?} (width {} d)",
            t.kernel, t.kernel_width, k.kernel, k.kernel_width
        )));
    }
    if t.closure != k.closure {
        return Err(mismatch(format!(
            "its closure {:?} differs from calibrate.closure {:?}",
            t.closure, k.closure
        )));
    }
    let rho_meso = t.fluid_density;
    let rho = case.dlmfd.as_ref().map_or(Real::NAN, |d| d.fluid_density);
    if !same(rho_meso, rho) {
        return Err(mismatch(format!(
            "its twel.fluid_density = {rho_meso} differs from this file's dlmfd.fluid_density = {rho}"
        )));
    }
    Ok(())
}
