//! Range and consistency checks of a parsed case, each failure pointing at its line.
//!
//! serde has already checked the types; what is left is every numeric range, the
//! finiteness of every real number (TOML allows `nan` and `inf`), and the rules that
//! tie keys together (`max_level >= level`, periodic boundaries, `adapt_every <= steps`).
//! The allowed ranges quoted in the messages come from `keys.rs`.

use super::checker::{list, real, Checker};
use super::error::CaseError;
use super::flow::{FlowSpec, Initial};
use super::spans::SpanIndex;
use super::spec::{
    Boundary, Case, DomainSpec, MeshSpec, OutputSpec, ParallelSpec, PoissonSpec, Region, RunSpec,
};
use octree::key::MAX_ROOTS;
use octree::MAX_LEVEL;

/// Largest `run.steps`.
pub const MAX_STEPS: u32 = 1_000_000;

pub fn validate(case: &Case, index: &SpanIndex, file: &str) -> Result<(), CaseError> {
    let c = Checker { index, file };
    domain(&c, &case.domain)?;
    let meso_cells = case.twel.as_ref().is_some_and(|t| t.cell_size > 0.0);
    if (case.dem.is_none() || case.twel.is_some()) && !meso_cells && !index.contains("mesh") {
        return Err(CaseError::MissingKey {
            file: file.to_string(),
            line: Some(1),
            key: "mesh".into(),
            allowed: "required (a [mesh] table), except in a DEM case and a meso case with twel.cell_size".into(),
        });
    }
    mesh(&c, &case.mesh)?;
    if let Some(t) = &case.twel {
        super::twel_check::twel(&c, t, case)?;
        if let (Some(f), Some(d)) = (&case.flow, &case.dem) {
            flow(&c, f, case)?;
            super::dem_check::dem(&c, d, true)?;
        }
        run(&c, &case.run)?;
        output(&c, &case.output)?;
        parallel(&c, &case.parallel)?;
        return super::memory::check(&c, case, super::memory::limit_bytes());
    }
    match (&case.dem, &case.flow, &case.dlmfd) {
        (Some(_), _, Some(_)) => {
            return Err(c.error(
                c.index.line_of("dlmfd"),
                "dlmfd",
                "(set)",
                "a DEM case has no [dlmfd] table".into(),
            ))
        }
        (Some(d), _, None) => super::dem_check::dem(&c, d, false)?,
        (None, Some(f), dl) => {
            flow(&c, f, case)?;
            if let Some(d) = dl {
                super::dlmfd_check::dlmfd(&c, d, case)?;
            }
            if let Some(k) = &case.calibrate {
                super::calibrate_check::calibrate(&c, k, case)?;
            }
        }
        (None, None, Some(_)) => {
            return Err(CaseError::MissingKey {
                file: file.to_string(),
                line: c.index.line_of("dlmfd"),
                key: "flow".into(),
                allowed: "required in a DLM/FD case: a [flow] table (the fluid)".into(),
            })
        }
        (None, None, None) => poisson(&c, &case.poisson, &case.domain)?,
    }
    run(&c, &case.run)?;
    output(&c, &case.output)?;
    parallel(&c, &case.parallel)?;
    super::memory::check(&c, case, super::memory::limit_bytes())
}

fn domain(c: &Checker, d: &DomainSpec) -> Result<(), CaseError> {
    let product: u64 = d.roots.iter().map(|&r| u64::from(r)).product();
    let each_ok = d
        .roots
        .iter()
        .all(|&r| (1..=MAX_ROOTS as u64).contains(&u64::from(r)));
    c.ensure(each_ok, "domain.roots", list(&d.roots), None)?;
    c.ensure(
        product <= MAX_ROOTS as u64,
        "domain.roots",
        list(&d.roots),
        Some(format!("here the product is {product}")),
    )?;
    c.ensure(
        d.root_size.is_finite() && d.root_size > 0.0,
        "domain.root_size",
        real(d.root_size),
        None,
    )?;
    c.finite3("domain.origin", &d.origin)
}

fn mesh(c: &Checker, m: &MeshSpec) -> Result<(), CaseError> {
    c.ensure(m.level <= MAX_LEVEL, "mesh.level", m.level, None)?;
    c.ensure(
        m.max_level <= MAX_LEVEL && m.max_level >= m.level,
        "mesh.max_level",
        m.max_level,
        Some(format!("mesh.level = {}", m.level)),
    )?;
    for (i, r) in m.refine.iter().enumerate() {
        let at = |key: &str| format!("mesh.refine[{i}].{key}");
        c.ensure(
            (m.level..=m.max_level).contains(&r.level),
            &at("level"),
            r.level,
            Some(format!("here {}..={}", m.level, m.max_level)),
        )?;
        match r.region {
            Region::Sphere { centre, radius } => {
                c.finite3(&at("centre"), &centre)?;
                c.positive(&at("radius"), radius)?;
            }
            Region::SphereShell {
                centre,
                radius,
                width,
            } => {
                c.finite3(&at("centre"), &centre)?;
                c.positive(&at("radius"), radius)?;
                c.positive(&at("width"), width)?;
            }
            Region::Box { lo, hi } => {
                c.finite3(&at("lo"), &lo)?;
                c.finite3(&at("hi"), &hi)?;
                let ordered = (0..3).all(|a| lo[a] < hi[a]);
                c.ensure(
                    ordered,
                    &at("hi"),
                    list(&hi),
                    Some(format!("lo = {}", list(&lo))),
                )?;
            }
            Region::Walls { width } => c.positive(&at("width"), width)?,
        }
        c.finite3(&at("velocity"), &r.velocity)?;
    }
    Ok(())
}

fn poisson(c: &Checker, p: &PoissonSpec, d: &DomainSpec) -> Result<(), CaseError> {
    let all_periodic = d.periodic.iter().all(|&x| x);
    let consistent = (p.boundary == Boundary::Periodic) == all_periodic;
    if !consistent {
        let allowed = if all_periodic {
            format!("\"periodic\" (domain.periodic = {})", list(&d.periodic))
        } else {
            format!(
                "\"neumann\" or \"dirichlet\" (\"periodic\" needs domain.periodic = [true, true, true], not {})",
                list(&d.periodic)
            )
        };
        let line = c.line_for(&["poisson.boundary", "domain.periodic"]);
        return Err(c.error(
            line,
            "poisson.boundary",
            format!("\"{}\"", p.boundary.name()),
            allowed,
        ));
    }
    c.ensure(
        p.lambda.is_finite() && p.lambda <= 0.0,
        "poisson.lambda",
        real(p.lambda),
        None,
    )?;
    c.ensure(
        p.tolerance > 0.0 && p.tolerance < 1.0,
        "poisson.tolerance",
        real(p.tolerance),
        None,
    )?;
    c.ensure(
        (1..=1000).contains(&p.max_cycles),
        "poisson.max_cycles",
        p.max_cycles,
        None,
    )?;
    c.ensure(p.pre_smooth <= 10, "poisson.pre_smooth", p.pre_smooth, None)?;
    c.ensure(
        p.post_smooth <= 10,
        "poisson.post_smooth",
        p.post_smooth,
        None,
    )?;
    if p.pre_smooth + p.post_smooth == 0 {
        let line = c.line_for(&["poisson.pre_smooth", "poisson.post_smooth"]);
        let why = Some("pre_smooth + post_smooth = 0: a V-cycle must smooth".to_string());
        return Err(c.out_of_range_at(line, "poisson.pre_smooth", p.pre_smooth, why));
    }
    Ok(())
}

/// `[flow]`: ranges, the sides against the domain, and the keys of the other
/// kinds of case that a flow case does not read.
fn flow(c: &Checker, f: &FlowSpec, case: &Case) -> Result<(), CaseError> {
    for (key, instead) in [
        (
            "poisson",
            "a flow case has no [poisson] table: remove it, or the [flow] table",
        ),
        (
            "run.dt",
            "not in a flow case: the time step is adaptive, or flow.fixed_dt",
        ),
        (
            "run.adapt_every",
            "not in a flow case: use flow.adapt.every",
        ),
    ] {
        if c.index.contains(key) {
            return Err(c.error(c.index.line_of(key), key, "(set)", instead.to_string()));
        }
    }
    c.ensure(f.nu.is_finite() && f.nu >= 0.0, "flow.nu", real(f.nu), None)?;
    c.ensure(f.cfl > 0.0 && f.cfl <= 1.0, "flow.cfl", real(f.cfl), None)?;
    c.ensure(
        f.cfl_limit >= f.cfl && f.cfl_limit <= 10.0,
        "flow.cfl_limit",
        real(f.cfl_limit),
        Some(format!("flow.cfl = {}", f.cfl)),
    )?;
    for (key, x) in [
        ("flow.viscous_limit", f.viscous_limit),
        ("flow.dt_max", f.dt_max),
        ("flow.fixed_dt", f.fixed_dt),
        ("flow.end_time", f.end_time),
    ] {
        c.ensure(x.is_finite() && x >= 0.0, key, real(x), None)?;
    }
    c.ensure(
        (1.0..=10.0).contains(&f.dt_growth),
        "flow.dt_growth",
        real(f.dt_growth),
        None,
    )?;
    c.finite3("flow.body_force", &f.body_force)?;
    c.ensure(
        f.tolerance > 0.0 && f.tolerance <= 1e-3,
        "flow.tolerance",
        real(f.tolerance),
        None,
    )?;
    c.finite3("flow.velocity", &f.velocity)?;
    let d = &case.domain;
    if matches!(f.initial, Initial::TaylorGreen | Initial::Abc) {
        let cube = d.roots[0] == d.roots[1] && d.roots[1] == d.roots[2];
        c.ensure(
            cube && d.periodic.iter().all(|&p| p),
            "flow.initial",
            format!("\"{}\"", f.initial.name()),
            Some(format!(
                "here domain.roots = {} and domain.periodic = {}",
                list(&d.roots),
                list(&d.periodic)
            )),
        )?;
    }
    c.ensure(
        f.adapt.every <= case.run.steps,
        "flow.adapt.every",
        f.adapt.every,
        Some(format!("run.steps = {}", case.run.steps)),
    )?;
    c.positive("flow.adapt.tolerance", f.adapt.tolerance)
}

fn run(c: &Checker, r: &RunSpec) -> Result<(), CaseError> {
    c.ensure(
        (1..=MAX_STEPS).contains(&r.steps),
        "run.steps",
        r.steps,
        None,
    )?;
    c.positive("run.dt", r.dt)?;
    c.ensure(
        (1..=r.steps).contains(&r.adapt_every),
        "run.adapt_every",
        r.adapt_every,
        Some(format!("run.steps = {}", r.steps)),
    )
}

fn output(c: &Checker, o: &OutputSpec) -> Result<(), CaseError> {
    c.ensure(
        !o.dir.trim().is_empty(),
        "output.dir",
        format!("{:?}", o.dir),
        None,
    )?;
    let name_ok = !o.name.trim().is_empty() && !o.name.contains(['/', '\\']);
    c.ensure(name_ok, "output.name", format!("{:?}", o.name), None)
}

fn parallel(c: &Checker, p: &ParallelSpec) -> Result<(), CaseError> {
    c.ensure(
        (1..=4).contains(&p.ghost_depth),
        "parallel.ghost_depth",
        p.ghost_depth,
        None,
    )?;
    c.ensure(p.threads <= 1024, "parallel.threads", p.threads, None)
}
