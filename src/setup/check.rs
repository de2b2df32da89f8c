//! The checks of a case that need the solvers built, after the case reader's own
//! range checks (`case::parse`): the flow's sides against the domain, the
//! viscous-stage bound of a DLM/FD case, the particles built as the run builds
//! them and handed to the coupling's start-up checks (density, size, orientation,
//! partly outside a bounded side, overlapping) with their imposed paths and the
//! surface level, and the DEM grains handed to the engine's (`Dem::new` on one
//! serial rank: laws, overlaps, time step) after a check that every grain starts
//! inside every wall; the DEM of colliding DLM/FD particles (`[dlmfd.contacts]`)
//! is built likewise. Each failure names the line and the key, as the reader's do.

use case::{list, real, Case, CaseError, Checker, DemSpec, SIDE_KEYS};
use dem::DemError;
use dlmfd::coupling::VISCOUS_STAGE_LIMIT;
use math::Real;
use parallel::Comm;

/// The checks of `case` that need the solvers; `c` names the lines.
pub fn check(c: &Checker, case: &Case) -> Result<(), CaseError> {
    if let Some(f) = case.flow.as_ref() {
        sides(c, f, case)?;
    }
    if let Some(d) = case.dem.as_ref() {
        grains(c, d, case)?;
    }
    if case.calibrate.is_some() {
        // each micro run's array, built and checked as its run will be
        for run in super::calibrate::arrays(case, c.file)? {
            if let Some(d) = run.case.dlmfd.as_ref() {
                particles(c, d, &run.case)?;
            }
        }
    } else if let Some(d) = case.dlmfd.as_ref() {
        particles(c, d, case)?;
    }
    if case.twel.is_some() {
        super::twel::params(c, case)?;
    }
    Ok(())
}

/// The flow's sides, as the solver will check them on the domain.
fn sides(c: &Checker, f: &case::FlowSpec, case: &Case) -> Result<(), CaseError> {
    // the domain itself was checked by the case reader
    if let Ok(dom) = super::mesh::domain(case) {
        if let Err(e) = super::flow::boundaries(&dom, &f.sides).check(&dom) {
            let (key, value) = match e.side() {
                Some(s) => {
                    let kind = f.sides.list()[s].map_or("no_slip", |w| w.name());
                    (
                        format!("flow.sides.{}", SIDE_KEYS[s]),
                        format!("{{ type = \"{kind}\" }}"),
                    )
                }
                None => ("flow.sides".to_string(), "(these sides)".to_string()),
            };
            let allowed = format!("a condition that can work here: {e}");
            return Err(c.error(c.index.line_of(&key), &key, value, allowed));
        }
    }
    Ok(())
}

/// The particles of `[dlmfd]`, built.
fn particles(c: &Checker, d: &case::DlmfdSpec, case: &Case) -> Result<(), CaseError> {
    let f = case.flow.as_ref();
    let end_time = f.map_or(0.0, |f| f.end_time);
    let n = d.refine.cells_per_diameter;
    if let Some(f) = case.flow.as_ref() {
        let vl = f.viscous_limit;
        if d.viscous_stage && f.nu > 0.0 && !(vl > 0.0 && vl <= VISCOUS_STAGE_LIMIT) {
            return Err(c.error(
                c.line_for(&["flow.viscous_limit", "dlmfd.viscous_stage"]),
                "flow.viscous_limit",
                real(vl),
                format!(
                    "(0, {VISCOUS_STAGE_LIMIT}] with dlmfd.viscous_stage = true: the viscous-stage forcing grows unstable near nu dt/h^2 = 1; or set dlmfd.viscous_stage = false"
                ),
            ));
        }
    }
    let setup = super::dlmfd::build(case, c.file).map_err(|e| with_line(c, e))?;
    let moves = |p: &dlmfd::Particle| {
        p.motion == dlmfd::Motion::Imposed && p.velocity.iter().chain(&p.omega).any(|v| *v != 0.0)
    };
    if f.is_some_and(|f| f.adapt.every == 0) && setup.particles.iter().any(moves) {
        return Err(c.error(
            c.line_for(&["flow.adapt.every", "flow"]),
            "flow.adapt.every",
            0,
            "1..: an imposed particle moves, and the mesh must follow it (the run also adapts whenever a particle nears the edge of its refined shell)".into(),
        ));
    }
    if end_time > 0.0 {
        path_stays_inside(c, &setup, end_time)?;
    }
    if let Some(k) = super::suspension::contacts(case, &setup) {
        roughness_below_the_finest_gap_cell(c, &setup, k.roughness)?;
        // the DEM's own start-up checks (laws, sub-step, overlaps with the walls)
        let walls = dlmfd::motion::walls_of(&setup.domain, &setup.bc);
        let periodic = suspension::grains::periodic_of(&setup.domain);
        suspension::grains::setup_on(&walls, periodic, &setup.particles, &k)
            .and_then(|s| Ok(dem::Dem::new(&Comm::Serial, s)?))
            .map_err(|e| with_line(c, super::suspension::contacts_error(c.file, &e)))?;
    }
    let level = setup.refine.max_level;
    if n > 0 && c.index.contains("mesh.max_level") && case.mesh.max_level != level {
        return Err(c.error(
            c.index.line_of("mesh.max_level"),
            "mesh.max_level",
            case.mesh.max_level,
            match d.refine.boundary_layer_cells {
                0 => format!(
                    "{level} (the surface level of dlmfd.refine.cells_per_diameter = {n}), or leave it out"
                ),
                b => format!(
                    "{level} (the surface level of dlmfd.refine.boundary_layer_cells = {b} over cells_per_diameter = {n}), or leave it out"
                ),
            },
        ));
    }
    c.ensure(
        level >= case.mesh.level && level <= octree::MAX_LEVEL,
        if n > 0 {
            "dlmfd.refine.cells_per_diameter"
        } else {
            "mesh.max_level"
        },
        if n > 0 { n } else { u32::from(level) },
        Some(format!(
            "the surface level {level} must lie in mesh.level = {}..={}",
            case.mesh.level,
            octree::MAX_LEVEL
        )),
    )
}

/// The imposed particles' paths over [0, `end_time`], sampled 64 times per
/// period of their oscillation (and at least 256 times), must keep them inside
/// the bounded sides: the run would stop there.
fn path_stays_inside(c: &Checker, setup: &dlmfd::Setup, end_time: Real) -> Result<(), CaseError> {
    let d = &setup.domain;
    let (lo, len) = (d.origin(), d.lengths());
    for (k, p0) in setup.particles.iter().enumerate() {
        let Some(tr) = p0
            .trajectory
            .filter(|_| p0.motion == dlmfd::Motion::Imposed)
        else {
            continue;
        };
        let n = ((64.0 * tr.frequency * end_time).ceil() as usize).clamp(256, 1 << 20);
        let mut p = p0.clone();
        let mut t0 = 0.0;
        for i in 1..=n {
            let t1 = end_time * i as Real / n as Real;
            p.follow(&tr, t0, t1);
            t0 = t1;
            for a in (0..3).filter(|a| !d.periodic()[*a]) {
                let mut dir = [0.0; 3];
                dir[a] = 1.0;
                let top = p.support_point(dir)[a];
                dir[a] = -1.0;
                let bottom = p.support_point(dir)[a];
                if !(bottom > lo[a] && top < lo[a] + len[a]) {
                    let key = format!("dlmfd.particles[{k}].velocity");
                    return Err(c.error(
                        c.line_for(&[&key, &format!("dlmfd.particles[{k}].motion")]),
                        &key,
                        list(&p0.velocity),
                        format!(
                            "a path that stays inside the domain until flow.end_time = {end_time}: this one crosses the side on axis {a} at t = {t1:.6} (centre {:?}); shorten the run or change velocity, omega or amplitude",
                            p.centre
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The setup's error, with the line of its key.
fn with_line(c: &Checker, e: CaseError) -> CaseError {
    match e {
        CaseError::OutOfRange {
            file,
            line: None,
            key,
            value,
            allowed,
        } => CaseError::OutOfRange {
            file,
            line: c.index.line_of(&key),
            key,
            value,
            allowed,
        },
        CaseError::MissingKey {
            file,
            line: None,
            key,
            allowed,
        } => CaseError::MissingKey {
            file,
            line: c.index.line_of(&key),
            key,
            allowed,
        },
        other => other,
    }
}

/// Build the grains and run the engine's start-up checks on them.
fn grains(c: &Checker, d: &DemSpec, case: &Case) -> Result<(), CaseError> {
    let built = super::dem::build(case)
        .map_err(|b| c.error(c.index.line_of(&b.key), &b.key, b.value, b.allowed))?;
    let ins_key = |gid: u64| -> String {
        let k = built.insert_of.get(gid as usize).copied().unwrap_or(0);
        format!("dem.insert[{k}]")
    };
    let wall_name = |w: usize| -> String {
        let k = built.wall_of.get(w).copied().unwrap_or(0);
        format!("dem.walls[{k}] (type = \"{}\")", d.walls[k].kind.name())
    };
    // Every centre inside every wall.
    for (i, p) in built.setup.particles.iter().enumerate() {
        for (w, plane) in built.setup.walls.iter().enumerate() {
            let inside = if plane.cylinder.is_some() {
                !plane.in_span(p.x, 0.0) || plane.height(p.x) >= 0.0
            } else {
                plane.height(p.x) >= 0.0
            };
            if !inside {
                let key = ins_key(i as u64);
                return Err(c.error(
                    c.index.line_of(&key),
                    &key,
                    format!("(grain {i} at {})", list(&p.x)),
                    format!(
                        "grains inside the walls: this one is outside {}: move lo..hi inside",
                        wall_name(w)
                    ),
                ));
            }
        }
    }
    let setup = built.setup;
    let stiff_key = |table: &str| -> String {
        ["kn", "contact_time", "young"]
            .iter()
            .map(|k| format!("{table}.{k}"))
            .find(|k| c.index.contains(k))
            .unwrap_or_else(|| format!("{table}.kn"))
    };
    let err = match dem::Dem::new(&Comm::Serial, setup) {
        Ok(_) => return Ok(()),
        Err(e) => e,
    };
    let text = err.to_string();
    let (key, value): (String, String) = match &err {
        DemError::Overlap { a, b, .. } => (ins_key(*a), format!("(grains {a} and {b})")),
        DemError::WallOverlap { id, wall, .. } => (
            ins_key(*id),
            format!("(grain {id} in {})", wall_name(*wall)),
        ),
        DemError::UnstableDt { dt, which, .. } => {
            if c.index.contains("dem.dt") {
                ("dem.dt".into(), real(*dt))
            } else if *which == "particle-wall" && d.wall_contact.is_some() {
                (stiff_key("dem.wall_contact"), "(this stiffness)".into())
            } else {
                (stiff_key("dem.contact"), "(this stiffness)".into())
            }
        }
        DemError::BadParameter {
            law, key, value, ..
        } => {
            let table = if law.starts_with("wall") && d.wall_contact.is_some() {
                "dem.wall_contact"
            } else {
                "dem.contact"
            };
            let k = match *key {
                "young_eff" => "young",
                "e" => "restitution",
                "mu" => "friction",
                "skin" => {
                    return Err(c.error(
                        c.index.line_of("dem.skin"),
                        "dem.skin",
                        real(*value),
                        text,
                    ))
                }
                other => other,
            };
            (format!("{table}.{k}"), real(*value))
        }
        DemError::Unsupported(m) if m.starts_with("periodic axis") => {
            ("domain.periodic".into(), list(&case.domain.periodic))
        }
        _ => ("dem".into(), "(this case)".into()),
    };
    Err(c.error(
        c.index.line_of(&key),
        &key,
        value,
        format!("a start the engine accepts: {text}"),
    ))
}

/// Below the roughness height the DEM contact takes over from the film the mesh
/// resolves: a roughness not smaller than a cell of the finest gap level
/// (`dlmfd.refine.gap_levels` past the surface level) would hand the film to the
/// contact before the mesh has resolved it.
fn roughness_below_the_finest_gap_cell(
    c: &Checker,
    setup: &dlmfd::Setup,
    roughness: Real,
) -> Result<(), CaseError> {
    let levels = setup.refine.gap.levels;
    let finest = setup.surface_h() / (1u64 << levels) as Real;
    if roughness < finest {
        return Ok(());
    }
    Err(c.error(
        c.line_for(&["dlmfd.contacts.roughness", "dlmfd.contacts"]),
        "dlmfd.contacts.roughness",
        roughness,
        format!(
            "0 <= roughness < {finest:e}: a cell at the finest gap level (the surface cell {:e} over 2^gap_levels = 2^{levels})",
            setup.surface_h()
        ),
    ))
}
