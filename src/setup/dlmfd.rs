//! A DLM/FD run from a case file: `[flow]` and `[dlmfd]` mapped onto the solver's
//! own structs — the domain and its sides, `FlowParams`, the particles
//! (`Particle`), `DlmfdParams` (with `UzawaParams` and `WallContact`), the
//! surface-following mesh (`SurfaceRefine`) and the wavelet adaptation
//! (`AdaptParams`) — and the start of the run from them (the tree refined to the
//! surfaces, partitioned by the multiplier points, the flow at t = 0, the
//! constraint). `octograin run` and the `validate` commands both start here, the
//! validations from the case files of `cases/` with the resolution overridden, so
//! that a case file and its validation run the same setup.
//!
//! The surface level is `SurfaceRefine::for_diameter` of `dlmfd.refine.
//! cells_per_diameter` across the smallest particle (its volume-equivalent
//! diameter for a non-sphere), or `mesh.max_level` when that key is 0; the
//! wavelet criterion refines the wake up to `dlmfd.refine.wake_cells_per_diameter`
//! (0: the surface's), so a thin boundary layer need not drag the whole wake to
//! its level. `dlmfd.refine.boundary_layer_cells` = N raises the surface level
//! until N cells span the boundary layer d Re^(-1/2) (`dlmfd::BoundaryLayer`;
//! Re = U d / ν, U the fastest inlet, particle or `dlmfd.velocity_scale`) and
//! keeps the wake at the level of `cells_per_diameter`. With
//! `dlmfd.velocity_scale` = U_s > 0 the step is capped at cfl · h / U_s at the
//! surface cell size h: a fluid at rest gives the CFL rule nothing to go on, and
//! U_s says how fast it will soon move (ten Cate's gravitational scale
//! √((ρ_p/ρ_f − 1) g d)).

use dlmfd::coupling::check_particles;

use crate::setup::flow as flow_setup;
use case::{Case, CaseError, DlmfdSpec, GrainShape, MotionSpec, ParticleShape, ParticleSpec};
use dlmfd::{
    BoundaryLayer, DlmfdError, DlmfdParams, GapRefine, Motion, Particle, Setup, SurfaceRefine,
    Trajectory,
};
use flow::AdaptParams;
use math::Real;

use shape::Shape;

/// A case error about `key` (the line is filled in by the case checker).
pub(crate) fn bad(
    file: &str,
    key: String,
    value: impl std::fmt::Display,
    allowed: String,
) -> CaseError {
    CaseError::OutOfRange {
        file: file.to_string(),
        line: None,
        key,
        value: value.to_string(),
        allowed,
    }
}

/// The particles of `[[dlmfd.particles]]`, in file order, then those of
/// `[[dlmfd.insert]]` (`inserted`); not yet checked against the domain or
/// each other.
pub fn particles(d: &DlmfdSpec, file: &str) -> Result<Vec<Particle>, CaseError> {
    let mut out = Vec::with_capacity(d.particles.len());
    for (k, ps) in d.particles.iter().enumerate() {
        out.push(particle(ps, &format!("dlmfd.particles[{k}]"), file)?);
    }
    for (table, ps) in inserted(d, &out, file)? {
        out.push(particle(&ps, &table, file)?);
    }
    Ok(out)
}

/// The free particles of `[[dlmfd.insert]]` as particle tables (with the key
/// of the table each came from), placed clear of the `listed` particles and
/// of each other as `[[dem.insert]]` places grains (`setup::dem::draws`).
fn inserted(
    d: &DlmfdSpec,
    listed: &[Particle],
    file: &str,
) -> Result<Vec<(String, ParticleSpec)>, CaseError> {
    if d.insert.is_empty() {
        return Ok(Vec::new());
    }
    let fail = |b: super::dem::Bad| bad(file, b.key, b.value, b.allowed);
    let mut r_all = listed
        .iter()
        .map(|p| p.bounding_radius())
        .fold(0.0, Real::max);
    for (k, ins) in d.insert.iter().enumerate() {
        let (_, hi) = super::dem::bound_radius(ins, &format!("dlmfd.insert[{k}]")).map_err(fail)?;
        r_all = r_all.max(hi);
    }
    let mut placed = super::dem::Placed::new(2.0 * r_all.max(1e-300));
    for p in listed {
        placed.add(p.centre, p.bounding_radius());
    }
    let mut out = Vec::new();
    for (k, ins) in d.insert.iter().enumerate() {
        let table = format!("dlmfd.insert[{k}]");
        let (_, grains) = super::dem::draws(&mut placed, d.seed, &table, k, ins).map_err(fail)?;
        let (shape, vertices) = match ins.shape {
            GrainShape::Sphere => (ParticleShape::Sphere, None),
            GrainShape::Cube => (ParticleShape::Cube, None),
            GrainShape::Tetrahedron => (ParticleShape::Polyhedron, ins.edge.map(tetrahedron)),
            GrainShape::Polyhedron => (ParticleShape::Polyhedron, ins.vertices.clone()),
            GrainShape::Composite => (ParticleShape::Composite, None),
        };
        for g in grains {
            out.push((
                table.clone(),
                ParticleSpec {
                    shape,
                    diameter: (shape == ParticleShape::Sphere).then_some(2.0 * g.r),
                    aspect_ratio: None,
                    edge: ins.edge.filter(|_| shape == ParticleShape::Cube),
                    vertices: vertices.clone(),
                    parts: ins.parts.clone(),
                    density: ins.density,
                    centre: g.x,
                    orientation: g.q,
                    velocity: g.v,
                    omega: [0.0; 3],
                    motion: MotionSpec::Free,
                    amplitude: [0.0; 3],
                    angular_amplitude: [0.0; 3],
                    frequency: 0.0,
                },
            ));
        }
    }
    Ok(out)
}

/// The regular tetrahedron of edge `e` about its centroid: alternate corners of
/// the cube of edge e/√2.
fn tetrahedron(e: Real) -> Vec<math::Vec3> {
    let h = e / (2.0 * std::f64::consts::SQRT_2);
    vec![[h, h, h], [h, -h, -h], [-h, h, -h], [-h, -h, h]]
}

/// One particle of `[[dlmfd.particles]]` (or of an insertion), `table` its key.
fn particle(ps: &ParticleSpec, table: &str, file: &str) -> Result<Particle, CaseError> {
    let at = |key: &str| format!("{table}.{key}");
    let size_key = at(ps.shape.size_key());
    let missing = || CaseError::MissingKey {
        file: file.to_string(),
        line: None,
        key: size_key.clone(),
        allowed: format!(
            "required for shape = \"{}\": {}",
            ps.shape.name(),
            case::keys::allowed(&size_key)
        ),
    };
    let shape = match ps.shape {
        ParticleShape::Sphere => Ok(Shape::Sphere),
        ParticleShape::Cube => Shape::cube(ps.edge.ok_or_else(missing)?),
        ParticleShape::Polyhedron => {
            Shape::convex("polyhedron", ps.vertices.as_ref().ok_or_else(missing)?)
        }
        ParticleShape::Composite => {
            Shape::composite("composite", ps.parts.as_ref().ok_or_else(missing)?)
        }
        ParticleShape::Spheroid => {
            let (a, b) = spheroid_axes(
                ps.diameter.ok_or_else(missing)?,
                ps.aspect_ratio.ok_or_else(|| CaseError::MissingKey {
                    file: file.to_string(),
                    line: None,
                    key: at("aspect_ratio"),
                    allowed: format!(
                        "required for shape = \"spheroid\": {}",
                        case::keys::allowed(&at("aspect_ratio"))
                    ),
                })?,
            );
            Shape::spheroid(a, b)
        }
    }
    .map_err(|e| bad(file, size_key.clone(), "(this shape)", e.to_string()))?;
    let motion = match ps.motion {
        MotionSpec::Fixed => Motion::Fixed,
        MotionSpec::Imposed => Motion::Imposed,
        MotionSpec::Free => Motion::Free,
    };
    let mut p = match ps.shape {
        ParticleShape::Sphere => {
            let dia = ps.diameter.ok_or_else(missing)?;
            Particle::sphere(dia, ps.density, ps.centre, motion)
        }
        _ => {
            let mut p = Particle::sphere(0.0, ps.density, ps.centre, motion);
            p.radius = shape.bounding_radius(0.0);
            p.shape = shape;
            p
        }
    };
    p.orientation = if p.shape.is_sphere() {
        ps.orientation
    } else {
        // the body frame is the principal one: turn the points as given
        math::quat::compose(ps.orientation, p.shape.frame())
    };
    if motion == Motion::Imposed {
        let tr = Trajectory {
            velocity: ps.velocity,
            omega: ps.omega,
            amplitude: ps.amplitude,
            angular_amplitude: ps.angular_amplitude,
            frequency: ps.frequency,
        };
        p.velocity = tr.velocity_at(0.0);
        p.omega = tr.omega_at(0.0);
        p.trajectory = Some(tr);
    } else {
        p.velocity = ps.velocity;
        p.omega = ps.omega;
    }
    Ok(p)
}

/// The semi-axes (a along body x, b across) of the spheroid of equal-volume
/// diameter `d` and aspect ratio a/b = `aspect`: b = (d/2)/aspect^(1/3), a b² = (d/2)³.
pub fn spheroid_axes(d: Real, aspect: Real) -> (Real, Real) {
    let b = 0.5 * d / aspect.cbrt();
    (aspect * b, b)
}

/// The diameter the mesh resolves: the smallest particle's (volume-equivalent
/// for a non-sphere).
pub fn resolved_diameter(particles: &[Particle]) -> Real {
    particles
        .iter()
        .map(|p| {
            if p.shape.is_sphere() {
                2.0 * p.radius
            } else {
                (6.0 * p.volume() / std::f64::consts::PI).cbrt()
            }
        })
        .fold(Real::INFINITY, Real::min)
}

/// The case's key for a refused particle (`check_particles`).
pub fn particle_error(e: &DlmfdError, file: &str, d: &DlmfdSpec) -> CaseError {
    let at = |k: usize, key: &str| match k.checked_sub(d.particles.len()) {
        None => format!("dlmfd.particles[{k}].{key}"),
        // an inserted particle: its table's region
        Some(mut j) => {
            let table = d
                .insert
                .iter()
                .position(|ins| {
                    let here = j < ins.count as usize;
                    j = j.saturating_sub(ins.count as usize);
                    here
                })
                .unwrap_or(0);
            let key = match key {
                "centre" => "hi",
                "diameter" => "radius",
                other => other,
            };
            format!("dlmfd.insert[{table}].{key}")
        }
    };
    let (key, value) = match e {
        DlmfdError::Density { index, value } => (at(*index, "density"), format!("{value:?}")),
        DlmfdError::Size { index, value, .. } => {
            let key = d
                .particles
                .get(*index)
                .map_or("diameter", |p| p.shape.size_key());
            (at(*index, key), format!("{value:?}"))
        }
        DlmfdError::Quaternion { index, q, .. } => (at(*index, "orientation"), format!("{q:?}")),
        DlmfdError::Outside { index, centre, .. } => (at(*index, "centre"), format!("{centre:?}")),
        DlmfdError::Overlap { b, cb, .. } => (at(*b, "centre"), format!("{cb:?}")),
        DlmfdError::WiderThanPeriod { index, width, .. } => {
            let key = d
                .particles
                .get(*index)
                .map_or("diameter", |p| p.shape.size_key());
            (at(*index, key), format!("(bounding width {width:?})"))
        }
        other => ("dlmfd".to_string(), format!("({other})")),
    };
    let allowed = match e {
        DlmfdError::Outside { .. }
        | DlmfdError::Overlap { .. }
        | DlmfdError::Quaternion { .. }
        | DlmfdError::WiderThanPeriod { .. } => {
            format!("{} ({e})", case::keys::allowed(&key))
        }
        _ => case::keys::allowed(&key).to_string(),
    };
    bad(file, key, value, allowed)
}

/// Map the case onto the solver's structs; `file` names the case in errors.
pub fn build(case: &Case, file: &str) -> Result<Setup, CaseError> {
    let (Some(f), Some(d)) = (&case.flow, &case.dlmfd) else {
        return Err(CaseError::MissingKey {
            file: file.to_string(),
            line: None,
            key: if case.flow.is_none() { "flow" } else { "dlmfd" }.into(),
            allowed: "required: a DLM/FD case has a [flow] and a [dlmfd] table".into(),
        });
    };
    let domain = crate::setup::mesh::domain(case)
        .map_err(|e| bad(file, "domain.roots".into(), "(this domain)", e.to_string()))?;
    let particles = particles(d, file)?;
    if particles.is_empty() {
        return Err(bad(
            file,
            "dlmfd.particles".into(),
            "(none)",
            case::keys::allowed("dlmfd.particles").into(),
        ));
    }
    check_particles(&domain, &particles).map_err(|e| particle_error(&e, file, d))?;
    let defaults = DlmfdParams::default();
    let params = DlmfdParams {
        alpha: d.alpha,
        rho_f: d.fluid_density,
        retract: d.retract,
        viscous_stage: d.viscous_stage,
        rigid_faces: d.rigid_faces,
        control_volume_cells: d.control_volume_cells.clone(),
        gravity: d.gravity,
        uzawa: dlmfd::UzawaParams {
            tolerance: d.uzawa.tolerance,
            max_iterations: d.uzawa.max_iterations as usize,
        },
        contact: dlmfd::WallContact {
            contact_time: d.wall_contact.contact_time,
            restitution: d.wall_contact.restitution,
            range_cells: d.wall_contact.range_cells,
        },
        ..defaults
    };
    params
        .check()
        .map_err(|e| bad(file, "dlmfd".into(), "(these settings)", e.to_string()))?;
    let min_level = case.mesh.level;
    let mut refine = if d.refine.cells_per_diameter > 0 {
        let dia = resolved_diameter(&particles);
        SurfaceRefine::for_diameter(&domain, dia, d.refine.cells_per_diameter, min_level).map_err(
            |e| {
                bad(
                    file,
                    "dlmfd.refine.cells_per_diameter".into(),
                    d.refine.cells_per_diameter,
                    format!(
                        "{} ({e}; mesh.level = {min_level})",
                        case::keys::allowed("dlmfd.refine.cells_per_diameter")
                    ),
                )
            },
        )?
    } else {
        SurfaceRefine {
            max_level: case.mesh.max_level,
            min_level,
            shell: 0.0,
            grading: 0.0,
            gap: GapRefine::default(),
        }
    };
    refine.shell = d.refine.shell;
    refine.grading = d.refine.grading;
    let bc = flow_setup::boundaries(&domain, &f.sides);
    // the level of cells_per_diameter: the floor of the boundary layer's, the wake's
    let floor_level = refine.max_level;
    if d.refine.boundary_layer_cells > 0 {
        boundary_layer(d, f, &bc, &particles, &domain, &mut refine, file)?;
    }
    refine.gap = gap_refine(&d.refine, &bc, refine.max_level, file)?;
    let mut flow = flow_setup::params(f);
    if d.velocity_scale > 0.0 {
        let h = domain.cell_size(refine.max_level);
        flow.dt_max = flow.dt_max.min(f.cfl * h / d.velocity_scale);
    }
    let mut adapt = AdaptParams {
        tolerance: f.adapt.tolerance,
        min_level,
        max_level: refine.finest_level(),
        wavelet_max_level: refine.max_level,
    };
    // the wake's cap: log2(surface / wake cells per D) levels below the surface
    if d.refine.boundary_layer_cells > 0 {
        // the boundary layer's levels are the surface's alone: the wake keeps
        // cells_per_diameter's level, or wake_cells_per_diameter's below it
        let below = match d.refine.wake_cells_per_diameter {
            0 => 0,
            w => (d.refine.cells_per_diameter / w).trailing_zeros() as u8,
        };
        adapt.wavelet_max_level = floor_level.saturating_sub(below).max(min_level);
    } else if let w @ 1.. = d.refine.wake_cells_per_diameter {
        adapt.cap_wavelet(d.refine.cells_per_diameter / w);
    }
    Ok(Setup {
        bc,
        initial: flow_setup::initial(f, &domain),
        domain,
        flow,
        particles,
        params,
        refine,
        adapt,
        adapt_every: f.adapt.every as u64,
        end_time: f.end_time,
        steps: case.run.steps as u64,
    })
}

/// `refine` at the level of `dlmfd.refine.boundary_layer_cells`
/// (`dlmfd::BoundaryLayer`): Re = U d / ν with d the resolved diameter and U the
/// fastest of the inlet sides, the particles' velocities and
/// `dlmfd.velocity_scale` (the fixed-sphere studies: the inlet at x_lo).
fn boundary_layer(
    d: &DlmfdSpec,
    f: &case::FlowSpec,
    bc: &flow::Boundaries,
    particles: &[Particle],
    domain: &octree::Domain,
    refine: &mut SurfaceRefine,
    file: &str,
) -> Result<(), CaseError> {
    let key = "dlmfd.refine.boundary_layer_cells";
    let n = d.refine.boundary_layer_cells;
    let inlets = bc.sides.iter().filter_map(|w| match w {
        flow::Wall::Inlet { velocity } | flow::Wall::ParabolicInlet { velocity } => {
            Some(math::vec3::norm(*velocity))
        }
        _ => None,
    });
    let moving = particles.iter().map(|p| math::vec3::norm(p.velocity));
    let u = inlets
        .chain(moving)
        .fold(d.velocity_scale.max(0.0), Real::max);
    if !(u > 0.0 && f.nu > 0.0) {
        return Err(bad(
            file,
            key.into(),
            n,
            format!(
                "{}: here U = {u} (no inlet side, moving particle or dlmfd.velocity_scale) and flow.nu = {}",
                case::keys::allowed(key),
                f.nu
            ),
        ));
    }
    let layer = BoundaryLayer {
        cells: n,
        reynolds: u * resolved_diameter(particles) / f.nu,
        diameter: resolved_diameter(particles),
    };
    layer.apply(domain, refine).map_err(|e| {
        bad(
            file,
            key.into(),
            n,
            format!(
                "{} ({e}; Re = {})",
                case::keys::allowed(key),
                layer.reynolds
            ),
        )
    })
}

/// The gap refinement of `[dlmfd.refine]` (`gap_levels`, `gap_cells`) on the
/// surface level `surface_level`: the no-slip and free-slip sides are walls;
/// the finest level asked for must be one the tree has.
fn gap_refine(
    r: &case::RefineSurfaceSpec,
    bc: &flow::Boundaries,
    surface_level: u8,
    file: &str,
) -> Result<GapRefine, CaseError> {
    let most = (octree::MAX_LEVEL as u32).saturating_sub(surface_level as u32);
    if r.gap_levels > most {
        return Err(bad(
            file,
            "dlmfd.refine.gap_levels".into(),
            r.gap_levels,
            format!(
                "0..={most}: the surface level {surface_level} + gap_levels may not pass the tree's finest level {}",
                octree::MAX_LEVEL
            ),
        ));
    }
    let walls = std::array::from_fn(|f| {
        matches!(
            bc.sides[f],
            flow::Wall::NoSlip { .. } | flow::Wall::FreeSlip
        )
    });
    let gap = GapRefine {
        levels: r.gap_levels as u8,
        cells: r.gap_cells,
        walls,
    };
    gap.check(surface_level).map_err(|e| {
        bad(
            file,
            "dlmfd.refine.gap_cells".into(),
            r.gap_cells,
            format!("{} ({e})", case::keys::allowed("dlmfd.refine.gap_cells")),
        )
    })?;
    Ok(gap)
}
