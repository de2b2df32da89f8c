//! Checks of `[calibrate]`: the tables beside it (a periodic DLM/FD case with
//! no particles of its own), every range, the names, the filter width against
//! the mesh, and each run's solid fraction and Reynolds number.

use super::calibrate::{CalibrateSpec, RUN_MOTIONS, UNRESOLVED_T};
use super::checker::{list, real, Checker};
use super::error::CaseError;
use super::spec::Case;
use super::twel::{CLOSURES, KERNELS};
use super::twel_check::KERNEL_WIDTH_MIN;
use math::Real;

/// The densest array the packing makes (`shape::packing`: the spheres grown by
/// the gap below 0.6).
pub const SOLID_FRACTION_MAX: Real = 0.55;

/// The meso level `calibrate.filter_width` asks for, if it is a whole level.
pub fn filter_level(case: &Case) -> Option<u8> {
    let k = case.calibrate.as_ref()?;
    let l = (case.domain.root_size / (k.filter_width * k.diameter)).log2();
    let r = l.round();
    (k.filter_width.is_finite() && (l - r).abs() < 1e-9 && r >= 0.0).then_some(r as u8)
}

fn edges(c: &Checker, key: &str, e: &[Real], lo: Real, hi: Real) -> Result<(), CaseError> {
    let ok = e.len() >= 2
        && e.iter().all(|x| x.is_finite() && *x >= lo && *x <= hi)
        && e.windows(2).all(|w| w[1] > w[0]);
    c.ensure(ok, key, list(e), None)
}

pub fn calibrate(c: &Checker, k: &CalibrateSpec, case: &Case) -> Result<(), CaseError> {
    let d = case.dlmfd.as_ref();
    if case.flow.is_none() || d.is_none() {
        return Err(CaseError::MissingKey {
            file: c.file.to_string(),
            line: c.index.line_of("calibrate"),
            key: if case.flow.is_none() { "flow" } else { "dlmfd" }.into(),
            allowed: "required in a calibration case: [flow] and [dlmfd] (the micro runs' fluid and coupling)".into(),
        });
    }
    if d.is_some_and(|d| !d.particles.is_empty()) {
        return Err(c.error(
            c.index.line_of("dlmfd.particles"),
            "dlmfd.particles",
            "(set)",
            "none in a calibration case: each of [[calibrate.runs]] makes its own array".into(),
        ));
    }
    c.ensure(
        case.domain.periodic.iter().all(|&p| p),
        "domain.periodic",
        list(&case.domain.periodic),
        Some("a calibration case's arrays are periodic on every axis".into()),
    )?;
    c.positive("calibrate.diameter", k.diameter)?;
    if !CLOSURES.contains(&k.closure.as_str()) {
        return Err(c.out_of_range_at(
            c.index.line_of("calibrate.closure"),
            "calibrate.closure",
            format!("{:?}", k.closure),
            None,
        ));
    }
    if !KERNELS.contains(&k.kernel.as_str()) {
        return Err(c.out_of_range_at(
            c.index.line_of("calibrate.kernel"),
            "calibrate.kernel",
            format!("{:?}", k.kernel),
            None,
        ));
    }
    if k.kernel == "gaussian" {
        c.ensure(
            k.kernel_width.is_finite() && k.kernel_width > KERNEL_WIDTH_MIN,
            "calibrate.kernel_width",
            real(k.kernel_width),
            None,
        )?;
        super::twel_check::diffusion(c, "calibrate", &k.diffusion, k.diffusion_steps)?;
    }
    let level = filter_level(case);
    let fits = level.is_some_and(|l| l <= case.mesh.level);
    let bounding_cube_fits = k.kernel != "bounding_cube" || k.filter_width >= 1.0;
    c.ensure(
        fits && bounding_cube_fits,
        "calibrate.filter_width",
        real(k.filter_width),
        Some(format!(
            "domain.root_size = {}, calibrate.diameter = {}, mesh.level = {}: widths {}",
            case.domain.root_size,
            k.diameter,
            case.mesh.level,
            (0..=case.mesh.level)
                .map(|l| format!(
                    "{}",
                    case.domain.root_size / (1u64 << l) as Real / k.diameter
                ))
                .filter(|w| k.kernel != "bounding_cube" || w.parse::<Real>().unwrap_or(0.0) >= 1.0)
                .collect::<Vec<_>>()
                .join(", ")
        )),
    )?;
    c.ensure(
        k.gap.is_finite() && (0.0..=0.5).contains(&k.gap),
        "calibrate.gap",
        real(k.gap),
        None,
    )?;
    c.ensure(
        k.steady > 0.0 && k.steady < 1.0,
        "calibrate.steady",
        real(k.steady),
        None,
    )?;
    edges(c, "calibrate.re_edges", &k.re_edges, 0.0, Real::INFINITY)?;
    edges(c, "calibrate.eps_edges", &k.eps_edges, 0.0, 1.0)?;
    if !UNRESOLVED_T.contains(&k.unresolved_t.as_str()) {
        return Err(c.out_of_range_at(
            c.index.line_of("calibrate.unresolved_t"),
            "calibrate.unresolved_t",
            format!("{:?}", k.unresolved_t),
            None,
        ));
    }
    if k.runs.is_empty() {
        return Err(CaseError::MissingKey {
            file: c.file.to_string(),
            line: c.index.line_of("calibrate"),
            key: "calibrate.runs".into(),
            allowed: super::keys::allowed("calibrate.runs").into(),
        });
    }
    for (i, r) in k.runs.iter().enumerate() {
        let at = |key: &str| format!("calibrate.runs[{i}].{key}");
        let phi_ok = r.solid_fraction > 0.0 && r.solid_fraction <= SOLID_FRACTION_MAX;
        c.ensure(phi_ok, &at("solid_fraction"), real(r.solid_fraction), None)?;
        c.ensure(
            r.re.is_finite() && r.re > 0.0 && r.re <= 1000.0,
            &at("re"),
            real(r.re),
            None,
        )?;
        c.ensure(
            RUN_MOTIONS.contains(&r.motion.as_str()),
            &at("motion"),
            format!("{:?}", r.motion),
            None,
        )?;
        c.ensure(
            r.gravity.is_finite()
                && (0.0..=1000.0).contains(&r.gravity)
                && (r.gravity == 0.0 || r.motion == "free"),
            &at("gravity"),
            real(r.gravity),
            Some(format!("motion = {:?}", r.motion)),
        )?;
    }
    if k.runs.iter().any(|r| r.motion == "free") {
        free(c, k, case)?;
    }
    Ok(())
}

/// What a free run needs beside its own keys: evenly spaced samples (a fixed
/// step), the DEM of the contacts, spheres heavier than the fluid, a warm-up.
fn free(c: &Checker, k: &CalibrateSpec, case: &Case) -> Result<(), CaseError> {
    let why = "with a free run in [[calibrate.runs]]";
    let dt = case.flow.as_ref().map_or(0.0, |f| f.fixed_dt);
    if !(dt > 0.0) {
        return Err(CaseError::MissingKey {
            file: c.file.to_string(),
            line: c.index.line_of("flow"),
            key: "flow.fixed_dt".into(),
            allowed: format!("required {why}: the samples of a sphere evenly spaced in time"),
        });
    }
    if case.dlmfd.as_ref().is_some_and(|d| d.contacts.is_none()) {
        return Err(CaseError::MissingKey {
            file: c.file.to_string(),
            line: c.index.line_of("dlmfd"),
            key: "dlmfd.contacts".into(),
            allowed: format!("required {why}: the spheres collide through the DEM"),
        });
    }
    let rho_f = case.dlmfd.as_ref().map_or(0.0, |d| d.fluid_density);
    c.ensure(
        k.density.is_finite() && k.density > rho_f,
        "calibrate.density",
        real(k.density),
        Some(format!("dlmfd.fluid_density = {rho_f}")),
    )?;
    c.ensure(
        k.warmup.is_finite() && k.warmup > 0.0,
        "calibrate.warmup",
        real(k.warmup),
        Some(why.into()),
    )?;
    c.ensure(
        (2..=100_000).contains(&k.samples),
        "calibrate.samples",
        k.samples,
        None,
    )?;
    c.ensure(
        (1..=10_000).contains(&k.sample_every),
        "calibrate.sample_every",
        k.sample_every,
        None,
    )?;
    Ok(())
}
