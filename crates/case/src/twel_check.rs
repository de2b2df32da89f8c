//! Checks of `[twel]`: the tables it needs beside it, every range, the names of
//! the kernel and the closure, the meso cells against the kernel and the
//! grains, and the stochastic table's values. The table's grid (no gap, sorted)
//! is checked by the setup layer with the model's own reader.

use super::checker::{real, Checker};
use super::dem::{GrainShape, RadiusDistribution};
use super::error::CaseError;
use super::spec::Case;
use super::twel::{TwelSpec, CLOSURES, KERNELS};
use math::Real;

/// The Gaussian's diffusion schemes (`twel::projection::diffuse`).
pub const DIFFUSIONS: [&str; 2] = ["implicit", "explicit"];

/// `PREFIX.diffusion` one of `DIFFUSIONS`; `PREFIX.diffusion_steps` in 1..=64
/// with the implicit scheme, and not given with the explicit one (which takes
/// the steps its stability asks).
pub fn diffusion(c: &Checker, prefix: &str, scheme: &str, steps: u32) -> Result<(), CaseError> {
    let key = format!("{prefix}.diffusion");
    let steps_key = format!("{prefix}.diffusion_steps");
    c.ensure(
        DIFFUSIONS.contains(&scheme),
        &key,
        format!("{scheme:?}"),
        None,
    )?;
    if scheme == "implicit" {
        return c.ensure((1..=64).contains(&steps), &steps_key, steps, None);
    }
    if c.index.contains(&steps_key) {
        return Err(c.error(
            c.index.line_of(&steps_key),
            &steps_key,
            "(set)",
            "only with diffusion = \"implicit\" (the explicit scheme takes the steps its stability asks)"
                .into(),
        ));
    }
    Ok(())
}

/// The Gaussian's floor: the bounding cube's own width, 1/√12 diameters.
pub const KERNEL_WIDTH_MIN: Real = 0.288_675_134_594_812_9;

/// The reference diameter: `twel.diameter`, else that of the `[[dem.insert]]`
/// spheres when they all have one constant radius.
pub fn reference_diameter(case: &Case) -> Option<Real> {
    let t = case.twel.as_ref()?;
    if t.diameter > 0.0 {
        return Some(t.diameter);
    }
    let d = case.dem.as_ref()?;
    let mut r = None;
    for i in &d.insert {
        if i.shape != GrainShape::Sphere || i.radius_distribution != RadiusDistribution::Constant {
            return None;
        }
        let ri = i.radius?;
        match r {
            None => r = Some(ri),
            Some(x) if x == ri => {}
            Some(_) => return None,
        }
    }
    r.map(|r| 2.0 * r)
}

/// The largest grain diameter the inserts can give (their bounding radius).
fn largest_diameter(case: &Case) -> Real {
    let Some(d) = case.dem.as_ref() else {
        return 0.0;
    };
    d.insert
        .iter()
        .map(|i| {
            let r = i.radius.unwrap_or(0.0);
            let s = i.radius_sigma.unwrap_or(0.0);
            let hi = match i.radius_distribution {
                RadiusDistribution::Constant => r,
                RadiusDistribution::Uniform => i.radius_max.unwrap_or(r),
                RadiusDistribution::Normal => i.radius_max.unwrap_or(r + 3.0 * s),
                RadiusDistribution::Lognormal => i.radius_max.unwrap_or(r * (3.0 * s).exp()),
            };
            2.0 * hi
        })
        .fold(0.0, Real::max)
}

/// The mesh level `twel.cell_size` asks for, if it is a whole level in 0..=16.
pub fn level_of_cell_size(case: &Case) -> Option<u8> {
    let t = case.twel.as_ref()?;
    let d = reference_diameter(case)?;
    if !(t.cell_size > 0.0 && t.cell_size.is_finite()) {
        return None;
    }
    let l = (case.domain.root_size / (t.cell_size * d)).log2();
    let r = l.round();
    ((l - r).abs() < 1e-9 && (0.0..=octree::MAX_LEVEL as Real).contains(&r)).then_some(r as u8)
}

pub fn twel(c: &Checker, t: &TwelSpec, case: &Case) -> Result<(), CaseError> {
    for (key, present, why) in [
        (
            "flow",
            case.flow.is_some(),
            "required in a meso case: a [flow] table (the fluid on the meso cells)",
        ),
        (
            "dem",
            case.dem.is_some(),
            "required in a meso case: a [dem] table (the grains)",
        ),
    ] {
        if !present {
            return Err(CaseError::MissingKey {
                file: c.file.to_string(),
                line: c.index.line_of("twel"),
                key: key.into(),
                allowed: why.into(),
            });
        }
    }
    if case.dlmfd.is_some() {
        return Err(c.error(
            c.index.line_of("dlmfd"),
            "dlmfd",
            "(set)",
            "a meso case has no [dlmfd] table (resolved particles are another model)".into(),
        ));
    }
    if let Some(f) = case.flow.as_ref() {
        if !(f.end_time > 0.0) && !c.index.contains("run.steps") {
            return Err(CaseError::MissingKey {
                file: c.file.to_string(),
                line: c.index.line_of("flow"),
                key: "flow.end_time".into(),
                allowed:
                    "required in a meso case (> 0: the run's end), unless run.steps is written"
                        .into(),
            });
        }
    }
    let gaussian = match t.kernel.as_str() {
        "gaussian" => true,
        "bounding_cube" => false,
        other => {
            return Err(c.out_of_range_at(
                c.index.line_of("twel.kernel"),
                "twel.kernel",
                format!("{other:?}"),
                Some(format!("one of {}", KERNELS.join(", "))),
            ))
        }
    };
    if !CLOSURES.contains(&t.closure.as_str()) {
        return Err(c.out_of_range_at(
            c.index.line_of("twel.closure"),
            "twel.closure",
            format!("{:?}", t.closure),
            None,
        ));
    }
    c.positive("twel.fluid_density", t.fluid_density)?;
    c.ensure(
        t.eps_min > 0.0 && t.eps_min < 1.0,
        "twel.eps_min",
        real(t.eps_min),
        None,
    )?;
    c.ensure(
        t.tolerance > 0.0 && t.tolerance < 1.0,
        "twel.tolerance",
        real(t.tolerance),
        None,
    )?;
    c.ensure(
        t.diameter.is_finite() && t.diameter >= 0.0,
        "twel.diameter",
        real(t.diameter),
        None,
    )?;
    c.ensure(
        t.cell_size.is_finite() && t.cell_size >= 0.0,
        "twel.cell_size",
        real(t.cell_size),
        None,
    )?;
    if let Some(dem) = case.dem.as_ref() {
        for (k, i) in dem.insert.iter().enumerate() {
            if i.shape != GrainShape::Sphere {
                let key = format!("dem.insert[{k}].shape");
                return Err(c.error(
                    c.index.line_of(&key),
                    &key,
                    format!("{:?}", i.shape.name()),
                    "\"sphere\" in a meso case (the drag closures are for spheres)".into(),
                ));
            }
        }
    }
    let Some(d) = reference_diameter(case) else {
        return Err(c.out_of_range_at(
            c.line_for(&["twel.diameter", "twel"]),
            "twel.diameter",
            real(t.diameter),
            Some("the [[dem.insert]] spheres do not share one constant radius".into()),
        ));
    };
    let lengths = case.domain.roots.map(|r| r as Real * case.domain.root_size);
    let shortest = lengths.into_iter().fold(Real::INFINITY, Real::min);
    if gaussian {
        let w = t.kernel_width;
        c.ensure(
            w.is_finite() && w > KERNEL_WIDTH_MIN && w * d <= shortest / 4.0,
            "twel.kernel_width",
            real(w),
            Some(format!(
                "here d = {d:e} m and the shortest side {shortest:e} m: at most {:.4}",
                shortest / (4.0 * d)
            )),
        )?;
        diffusion(c, "twel", &t.diffusion, t.diffusion_steps)?;
    } else {
        for key in [
            "twel.kernel_width",
            "twel.diffusion",
            "twel.diffusion_steps",
        ] {
            if c.index.contains(key) {
                return Err(c.error(
                    c.index.line_of(key),
                    key,
                    "(set)",
                    "only with kernel = \"gaussian\" (the bounding cube has the grain's own width)"
                        .into(),
                ));
            }
        }
    }
    // the meso cells: from twel.cell_size (the level it implies) or mesh.level
    let from_cell_size = t.cell_size > 0.0;
    if from_cell_size {
        match level_of_cell_size(case) {
            None => {
                return Err(c.out_of_range_at(
                    c.index.line_of("twel.cell_size"),
                    "twel.cell_size",
                    real(t.cell_size),
                    Some(format!(
                        "root_size / (cell_size d) = {:.6} here",
                        case.domain.root_size / (t.cell_size * d)
                    )),
                ))
            }
            Some(l) if c.index.contains("mesh.level") && l != case.mesh.level => {
                return Err(c.out_of_range_at(
                    c.index.line_of("twel.cell_size"),
                    "twel.cell_size",
                    real(t.cell_size),
                    Some(format!(
                        "it asks for level {l}, but mesh.level = {}: give one of the two",
                        case.mesh.level
                    )),
                ))
            }
            Some(_) => {}
        }
    }
    let h = case.domain.root_size / (1u64 << case.mesh.level) as Real;
    let key = if from_cell_size {
        "twel.cell_size"
    } else {
        "mesh.level"
    };
    let (floor, why) = if gaussian {
        (
            0.25,
            "the Gaussian kernel needs cells >= d/4 (finer is a resolved model)",
        )
    } else {
        (
            1.0,
            "the bounding cube needs cells >= d (its cube of side d must not outgrow a cell)",
        )
    };
    if h < floor * d * (1.0 - 1e-12) {
        return Err(c.error(
            c.index.line_of(key),
            key,
            if from_cell_size {
                real(t.cell_size)
            } else {
                case.mesh.level.to_string()
            },
            format!(
                "meso cells h = {h:e} m = {:.4} d here; {why}: h >= {floor} d = {:e} m",
                h / d,
                floor * d
            ),
        ));
    }
    if case.mesh.max_level != case.mesh.level || !case.mesh.refine.is_empty() {
        return Err(c.error(
            c.line_for(&["mesh.max_level", "mesh.refine"]),
            "mesh.max_level",
            case.mesh.max_level,
            "= mesh.level in a meso case (uniform meso cells, no [[mesh.refine]])".into(),
        ));
    }
    let dmax = largest_diameter(case);
    if !gaussian && dmax > h * (1.0 + 1e-12) {
        return Err(c.error(
            c.line_for(&["dem.insert", "twel"]),
            "dem.insert",
            format!("a grain of diameter {dmax:e} m"),
            format!(
                "every grain within one bounding-cube cell, d <= h = {h:e} m (a wider grain would fill a cell past ε = 0: ε < 0)"
            ),
        ));
    }
    if let Some(s) = &t.stochastic {
        if s.table.is_empty() {
            return Err(c.out_of_range_at(
                c.line_for(&["twel.stochastic.table", "twel.stochastic"]),
                "twel.stochastic.table",
                "[]",
                None,
            ));
        }
        for (k, r) in s.table.iter().enumerate() {
            let ok = r.iter().all(|x| x.is_finite())
                && r[0] >= 0.0
                && r[1] > 0.0
                && r[1] <= 1.0
                && r[2] >= 0.0
                && r[3] >= 0.0;
            c.ensure(
                ok,
                "twel.stochastic.table",
                super::checker::list(r),
                Some(format!("row {k}: [re, eps, sigma, T]")),
            )?;
        }
    }
    Ok(())
}
