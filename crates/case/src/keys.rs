//! Every key of a version-1 case file: what it means, its default, its allowed range.
//!
//! One table serves the error messages (the "allowed ..." part, also for type errors
//! caught by serde) and the case-file reference in `docs/cases.md`; a unit test checks that the
//! reference lists every key, so the two cannot drift apart.

/// Documentation of one case-file key.
#[derive(Debug, Clone, Copy)]
pub struct KeyDoc {
    /// Dotted path; `[]` stands for any element of an array of tables.
    pub key: &'static str,
    pub meaning: &'static str,
    /// Default when the key is absent; "required" when it must be given.
    pub default: &'static str,
    pub allowed: &'static str,
}

const fn k(
    key: &'static str,
    meaning: &'static str,
    default: &'static str,
    allowed: &'static str,
) -> KeyDoc {
    KeyDoc {
        key,
        meaning,
        default,
        allowed,
    }
}

/// All keys, in file order.
pub const KEYS: &[KeyDoc] = &[
    k("version", "case-file format version", "required", "1"),
    k("domain.roots", "root cubes per axis", "required", "3 integers, each 1..=2048, product <= 2048"),
    k("domain.root_size", "edge of one root cube (m)", "required", "finite, > 0"),
    k("domain.origin", "lower corner of the domain (m)", "[0.0, 0.0, 0.0]", "3 finite numbers"),
    k("domain.periodic", "periodic axes", "[false, false, false]", "3 booleans"),
    k("mesh.level", "base level below each root ([mesh] is required except in a DEM case; a DLM/FD case: the far-field level)", "required", "0..=16"),
    k("mesh.max_level", "finest level allowed (a DLM/FD case: the particle surfaces' level, unless dlmfd.refine.cells_per_diameter sets it)", "= mesh.level", "0..=16 (and >= mesh.level)"),
    k("mesh.refine", "geometric refinement regions ([[mesh.refine]] tables)", "none", "array of tables; none in a DLM/FD case"),
    k("mesh.refine[].shape", "shape of the region", "required", "\"sphere\", \"sphere_shell\", \"box\" or \"walls\""),
    k(
        "mesh.refine[].centre",
        "centre of a sphere or sphere_shell (m)",
        "required (sphere, sphere_shell)",
        "3 finite numbers",
    ),
    k(
        "mesh.refine[].radius",
        "radius of a sphere or sphere_shell (m)",
        "required (sphere, sphere_shell)",
        "finite, > 0",
    ),
    k(
        "mesh.refine[].width",
        "half-width of a sphere_shell band; distance from the bounded sides for walls (m)",
        "required (sphere_shell, walls)",
        "finite, > 0",
    ),
    k("mesh.refine[].lo", "low corner of a box (m)", "required (box)", "3 finite numbers, < hi componentwise"),
    k("mesh.refine[].hi", "high corner of a box (m)", "required (box)", "3 finite numbers, > lo componentwise"),
    k("mesh.refine[].velocity", "speed of the region during a run (m/s)", "[0.0, 0.0, 0.0]", "3 finite numbers"),
    k("mesh.refine[].level", "target level inside the region", "required", "mesh.level..=mesh.max_level"),
    k("poisson.problem", "right-hand side and exact solution", "\"manufactured\"", "\"manufactured\""),
    k(
        "poisson.boundary",
        "condition on the domain faces",
        "\"neumann\"",
        "\"neumann\", \"dirichlet\" or \"periodic\"; \"periodic\" exactly when domain.periodic is all true",
    ),
    k("poisson.beta", "diffusion coefficient", "\"constant\"", "\"constant\" or \"variable\" (smooth)"),
    k("poisson.lambda", "Helmholtz term (keeps the operator definite)", "0.0", "finite, <= 0"),
    k("poisson.tolerance", "relative residual to reach", "1e-9", "0 < tolerance < 1"),
    k("poisson.max_cycles", "V-cycles before giving up", "50", "1..=1000"),
    k("poisson.pre_smooth", "smoothing sweeps before restriction", "2", "0..=10 (and pre_smooth + post_smooth >= 1)"),
    k("poisson.post_smooth", "smoothing sweeps after prolongation", "3", "0..=10 (and pre_smooth + post_smooth >= 1)"),
    k("flow.nu", "kinematic viscosity (m^2/s)", "1e-3", "finite, >= 0"),
    k("flow.cfl", "CFL number of the adaptive time step", "0.8", "0 < cfl <= 1"),
    k("flow.cfl_limit", "a step past this CFL number stops the run", "1.5", "flow.cfl..=10"),
    k("flow.viscous_limit", "dt <= viscous_limit h^2/nu", "0.0 (none: the viscous step is implicit); a DLM/FD case: 0.5", "finite, >= 0"),
    k("flow.dt_max", "largest time step (s)", "0.0 (no cap)", "finite, >= 0"),
    k("flow.fixed_dt", "a fixed time step instead of the adaptive one (s)", "0.0 (adaptive)", "finite, >= 0, and stable (checked before the run)"),
    k("flow.dt_growth", "largest ratio of a step to the previous one", "1.1", "1..=10"),
    k("flow.body_force", "body force per unit mass (m/s^2)", "[0.0, 0.0, 0.0]", "3 finite numbers"),
    k("flow.tolerance", "relative residual of the pressure and viscous solves", "1e-9", "0 < tolerance <= 1e-3"),
    k("flow.end_time", "time to run to (s)", "0.0 (run.steps steps)", "finite, >= 0"),
    k("flow.initial", "initial velocity field", "\"rest\"", "\"rest\", \"uniform\", \"taylor_green\" or \"abc\"; taylor_green and abc need a periodic cube"),
    k("flow.velocity", "value (uniform) or amplitude in x (taylor_green, abc) of the initial field (m/s)", "[0.0, 0.0, 0.0]", "3 finite numbers"),
    k("flow.sides.x_lo", "condition on the -x side: an inline table { type = ... }", "no_slip at rest (periodic on a periodic axis)", "type = \"no_slip\" (velocity, tangential), \"free_slip\", \"inlet\" (velocity, inwards), \"parabolic_inlet\" (peak velocity; 4s(1-s) across each bounded tangential axis), \"outflow\" or \"periodic\" (exactly on periodic axes); an inlet needs an outflow side"),
    k("flow.sides.x_hi", "condition on the +x side: an inline table { type = ... }", "no_slip at rest (periodic on a periodic axis)", "type = \"no_slip\" (velocity, tangential), \"free_slip\", \"inlet\" (velocity, inwards), \"parabolic_inlet\" (peak velocity; 4s(1-s) across each bounded tangential axis), \"outflow\" or \"periodic\" (exactly on periodic axes); an inlet needs an outflow side"),
    k("flow.sides.y_lo", "condition on the -y side: an inline table { type = ... }", "no_slip at rest (periodic on a periodic axis)", "type = \"no_slip\" (velocity, tangential), \"free_slip\", \"inlet\" (velocity, inwards), \"parabolic_inlet\" (peak velocity; 4s(1-s) across each bounded tangential axis), \"outflow\" or \"periodic\" (exactly on periodic axes); an inlet needs an outflow side"),
    k("flow.sides.y_hi", "condition on the +y side: an inline table { type = ... }", "no_slip at rest (periodic on a periodic axis)", "type = \"no_slip\" (velocity, tangential), \"free_slip\", \"inlet\" (velocity, inwards), \"parabolic_inlet\" (peak velocity; 4s(1-s) across each bounded tangential axis), \"outflow\" or \"periodic\" (exactly on periodic axes); an inlet needs an outflow side"),
    k("flow.sides.z_lo", "condition on the -z side: an inline table { type = ... }", "no_slip at rest (periodic on a periodic axis)", "type = \"no_slip\" (velocity, tangential), \"free_slip\", \"inlet\" (velocity, inwards), \"parabolic_inlet\" (peak velocity; 4s(1-s) across each bounded tangential axis), \"outflow\" or \"periodic\" (exactly on periodic axes); an inlet needs an outflow side"),
    k("flow.sides.z_hi", "condition on the +z side: an inline table { type = ... }", "no_slip at rest (periodic on a periodic axis)", "type = \"no_slip\" (velocity, tangential), \"free_slip\", \"inlet\" (velocity, inwards), \"parabolic_inlet\" (peak velocity; 4s(1-s) across each bounded tangential axis), \"outflow\" or \"periodic\" (exactly on periodic axes); an inlet needs an outflow side"),
    k("flow.adapt.every", "adapt the mesh to the flow every N steps", "0 (never)", "0..=run.steps; >= 1 in a DLM/FD case with a moving imposed particle"),
    k("flow.adapt.tolerance", "wavelet tolerance on each velocity component (m/s)", "1e-2", "finite, > 0"),
    k("dem.end_time", "time to run to (s) (run.steps caps the steps when written)", "required", "finite, > 0"),
    k("dem.dt", "time step (s)", "0.0 (t_c/20 of the stiffest contact)", "finite, >= 0, and <= t_c/10 (checked before the run)"),
    k("dem.gravity", "gravity (m/s^2)", "[0.0, 0.0, -9.81]", "3 finite numbers"),
    k("dem.skin", "Verlet list skin (m)", "0.0 (0.2 of the smallest radius)", "finite, >= 0"),
    k("dem.max_overlap", "largest overlap allowed at start, as a fraction of the smaller radius", "0.05", "0 <= max_overlap < 1"),
    k("dem.seed", "seed of the random insertion, radii, velocities and orientations", "1", "an integer >= 0"),
    k("dem.monitor_every", "a monitor row (kinetic energy, contacts, largest overlap) every N steps", "100", ">= 1"),
    k("dem.contact.model", "particle-particle contact model (LIGGGHTS names)", "\"hooke/history\"", "\"hooke\" (linear, viscous Coulomb slider), \"hooke/history\" (linear, tangential history spring), \"hertz\" (Hertz, viscous Coulomb slider) or \"mindlin\" (Hertz, Mindlin no-slip tangential spring)"),
    k("dem.contact.kn", "normal stiffness (N/m), hooke models", "0.0 (from contact_time)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dem.contact.contact_time", "contact time the stiffness is derived from (s), hooke models: for the mean grain mass m, m_e = m/2 between grains, m on a wall", "0.0 (kn given)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dem.contact.kt_ratio", "tangential history stiffness k_t / k_n (hooke/history)", "0.2857 (2/7)", "finite, >= 0"),
    k("dem.contact.young", "effective Young's modulus Y_e (Pa), hertz and mindlin", "required (hertz, mindlin)", "finite, > 0"),
    k("dem.contact.shear_modulus", "effective shear modulus G_e (Pa), mindlin", "required (mindlin)", "finite, > 0"),
    k("dem.contact.restitution", "normal restitution coefficient e (the dashpot is derived from it)", "0.5", "0 < e <= 1"),
    k("dem.contact.friction", "Coulomb friction coefficient", "0.5", "finite, >= 0"),
    k("dem.contact.rolling", "rolling friction coefficient (spheres; constant directional torque)", "0.0", "finite, >= 0"),
    k("dem.contact.tangential_damping", "tangential damping (1/s): eta_t of the slider (hooke, hertz), gamma_t per unit mass of the history springs", "0.0", "finite, >= 0"),
    k("dem.wall_contact.model", "particle-wall (the whole table defaults to dem.contact) contact model (LIGGGHTS names)", "\"hooke/history\"", "\"hooke\" (linear, viscous Coulomb slider), \"hooke/history\" (linear, tangential history spring), \"hertz\" (Hertz, viscous Coulomb slider) or \"mindlin\" (Hertz, Mindlin no-slip tangential spring)"),
    k("dem.wall_contact.kn", "normal stiffness (N/m), hooke models", "0.0 (from contact_time)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dem.wall_contact.contact_time", "contact time the stiffness is derived from (s), hooke models: for the mean grain mass m, m_e = m/2 between grains, m on a wall", "0.0 (kn given)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dem.wall_contact.kt_ratio", "tangential history stiffness k_t / k_n (hooke/history)", "0.2857 (2/7)", "finite, >= 0"),
    k("dem.wall_contact.young", "effective Young's modulus Y_e (Pa), hertz and mindlin", "required (hertz, mindlin)", "finite, > 0"),
    k("dem.wall_contact.shear_modulus", "effective shear modulus G_e (Pa), mindlin", "required (mindlin)", "finite, > 0"),
    k("dem.wall_contact.restitution", "normal restitution coefficient e (the dashpot is derived from it)", "0.5", "0 < e <= 1"),
    k("dem.wall_contact.friction", "Coulomb friction coefficient", "0.5", "finite, >= 0"),
    k("dem.wall_contact.rolling", "rolling friction coefficient (spheres; constant directional torque)", "0.0", "finite, >= 0"),
    k("dem.wall_contact.tangential_damping", "tangential damping (1/s): eta_t of the slider (hooke, hertz), gamma_t per unit mass of the history springs", "0.0", "finite, >= 0"),
    k("dem.walls", "walls ([[dem.walls]] tables)", "none", "array of tables"),
    k("dem.walls[].type", "kind of wall", "required", "\"plane\" (point, normal), \"box\" (lo, hi), \"domain\" (the [domain] faces on its bounded axes) or \"cylinder\" (point, axis, radius, span)"),
    k("dem.walls[].point", "a point of a plane; a point on a cylinder's axis (m)", "required (plane, cylinder)", "3 finite numbers"),
    k("dem.walls[].normal", "inward normal of a plane", "required (plane)", "3 finite numbers, not all 0"),
    k("dem.walls[].lo", "low corner of a box of walls (m)", "required (box)", "3 finite numbers, < hi componentwise"),
    k("dem.walls[].hi", "high corner of a box of walls (m)", "required (box)", "3 finite numbers, > lo componentwise"),
    k("dem.walls[].axis", "axis direction of a cylinder", "required (cylinder)", "3 finite numbers, not all 0"),
    k("dem.walls[].radius", "radius of a cylinder (m)", "required (cylinder)", "finite, > 0"),
    k("dem.walls[].span", "axial extent of a cylinder's side from point, [start, end] (m)", "required (cylinder)", "2 finite numbers, start < end"),
    k("dem.walls[].top", "include the upper z face (box, domain)", "false", "true or false (box, domain only)"),
    k("dem.insert", "grain insertions ([[dem.insert]] tables), in file order", "required", "at least one table; every grain inside every wall, clear of the others within dem.max_overlap"),
    k("dem.insert[].shape", "grain shape", "required", "\"sphere\", \"cube\", \"tetrahedron\", \"polyhedron\" (vertices) or \"composite\" (parts)"),
    k("dem.insert[].count", "number of grains", "required", "1..=10000000, and they must fit in lo..hi"),
    k("dem.insert[].density", "grain density (kg/m^3)", "2500.0", "finite, > 0"),
    k("dem.insert[].radius", "sphere radius; the mean of a normal or lognormal distribution (m)", "required (sphere: constant, normal, lognormal)", "finite, > 0"),
    k("dem.insert[].radius_distribution", "sphere radius distribution (rand_distr), truncated to radius_min..=radius_max", "\"constant\"", "\"constant\", \"uniform\" (radius_min, radius_max), \"normal\" (radius, radius_sigma in m) or \"lognormal\" (radius = median, radius_sigma of ln r)"),
    k("dem.insert[].radius_min", "smallest sphere radius (m)", "radius - 3 sigma (normal, at least radius/10), radius e^(-3 sigma) (lognormal)", "finite, > 0, <= radius_max"),
    k("dem.insert[].radius_max", "largest sphere radius (m)", "radius + 3 sigma (normal), radius e^(3 sigma) (lognormal)", "finite, > 0, >= radius_min"),
    k("dem.insert[].radius_sigma", "standard deviation of the radius (normal, m) or of ln r (lognormal)", "required (normal, lognormal)", "finite, > 0"),
    k("dem.insert[].edge", "edge of a cube or regular tetrahedron (m)", "required (cube, tetrahedron)", "finite, > 0"),
    k("dem.insert[].vertices", "points whose convex hull is the grain (m)", "required (polyhedron)", "an array of [x, y, z], not all in one plane"),
    k("dem.insert[].parts", "convex parts of a glued grain, each an array of points (m)", "required (composite)", "an array of arrays of [x, y, z]"),
    k("dem.insert[].lo", "low corner of the insertion region (m)", "required", "3 finite numbers, < hi componentwise, inside the walls"),
    k("dem.insert[].hi", "high corner of the insertion region (m)", "required", "3 finite numbers, > lo componentwise, inside the walls"),
    k("dem.insert[].method", "placement in the region", "\"lattice\"", "\"lattice\" (cubic, pitch spacing, x fastest) or \"random\" (uniform centres, bounding spheres clear of all grains so far)"),
    k("dem.insert[].spacing", "lattice pitch (m)", "0.0 (1.05 x the largest bounding diameter)", "finite, >= 0 (lattice only)"),
    k("dem.insert[].velocity", "initial velocity (m/s)", "[0.0, 0.0, 0.0]", "3 finite numbers"),
    k("dem.insert[].velocity_jitter", "each velocity component gets a uniform random part in +-jitter (m/s)", "0.0", "finite, >= 0"),
    k("dem.insert[].orientation", "initial orientation of non-spherical grains", "\"random\"", "\"random\" (uniform rotations) or \"fixed\" (as the points were given)"),
    k("dlmfd.fluid_density", "fluid density rho_f (kg/m^3): forces are rho_f x the multiplier sums", "1.0", "finite, > 0"),
    k("dlmfd.alpha", "boundary-point spacing / local cell size", "2.0", "0.25..=4"),
    k("dlmfd.retract", "boundary points retracted inwards by this x the surface cell size (Breugem 2012 r_d)", "0.3", "0..=1"),
    k("dlmfd.rigid_faces", "the forcing stage also holds the MAC faces whose centre is inside a particle at its rigid velocity", "false", "true or false"),
    k("dlmfd.control_volume_cells", "the control-volume force check beside the multipliers' force: one box per entry, half-width the bounding radius + this many surface cells (a diagnostic: the flow is the same)", "[3.0]", "an array of finite numbers > 0 (empty: no check)"),
    k("dlmfd.viscous_stage", "also impose the rigidity constraint inside the viscous solve", "true", "true or false; true needs 0 < flow.viscous_limit <= 0.5"),
    k("dlmfd.gravity", "gravity on free particles, their buoyant weight (m/s^2); the fluid carries no hydrostatic pressure", "[0.0, 0.0, 0.0]", "3 finite numbers"),
    k("dlmfd.velocity_scale", "a speed the flow will reach (m/s): dt <= flow.cfl h / velocity_scale at the surface cell size h (a start from rest)", "0.0 (no cap)", "finite, >= 0"),
    k("dlmfd.uzawa.tolerance", "RMS rigidity residual at the boundary points, relative to the largest velocity there", "1e-7", "0 < tolerance < 1"),
    k("dlmfd.uzawa.max_iterations", "most Uzawa-CG iterations per solve (more is an error)", "500", "1..=100000"),
    k("dlmfd.refine.cells_per_diameter", "cells across the smallest particle's diameter (volume-equivalent for a non-sphere): sets the surface level", "0 (the surface level is mesh.max_level)", "0, or a power of two in 4..=256 whose level lies in mesh.level..=16 (mesh.max_level then left out or equal)"),
    k("dlmfd.refine.shell", "half-width of the finest shell around each surface, in surface cells", "3.0", "finite, > 0"),
    k("dlmfd.refine.grading", "cells of each coarser level before the next coarsening", "4.0", "finite, > 0"),
    k("dlmfd.refine.wake_cells_per_diameter", "cells per diameter the wavelet criterion may refine the wake to (the surface shell and its grading keep theirs)", "0 (the surface's)", "0, or a power of two <= dlmfd.refine.cells_per_diameter (which must then be set)"),
    k("dlmfd.refine.gap_levels", "levels beyond the surface level the gaps between two surfaces (two particles, a particle and a no-slip or free-slip side) may take, so that a gap narrower than gap_cells surface cells holds about gap_cells cells", "0 (no gap refinement)", "0..=16, and the surface level + gap_levels <= 16 (the tree's finest level)"),
    k("dlmfd.refine.gap_cells", "cells the local gap should hold: a gap narrower than this many surface cells is refined (the cells whose distances to the two nearest surfaces sum to less)", "2.0", "finite, 0 < gap_cells <= 64"),
    k("dlmfd.refine.boundary_layer_cells", "cells across the laminar boundary layer delta = d Re^-1/2 (Re = U d / flow.nu, U the fastest inlet side, particle or dlmfd.velocity_scale): the surface level is raised to the coarsest with h <= delta / N, the finest shell widened to 2 delta, the wake kept at cells_per_diameter's level (or wake_cells_per_diameter's)", "0 (off: the surface level is cells_per_diameter's)", "0..=8; when > 0, dlmfd.refine.cells_per_diameter set (the floor), flow.nu > 0, a speed U > 0, and the chosen level <= 15"),
    k("dlmfd.wall_contact.contact_time", "contact duration of a free particle against a bounded side (s)", "0.0 (no contacts)", "finite, >= 0"),
    k("dlmfd.wall_contact.restitution", "normal restitution coefficient of the wall contacts", "0.9", "0 < e <= 1"),
    k("dlmfd.wall_contact.range_cells", "the contact starts at this gap, in surface cells (Glowinski's safety zone)", "0.0", "0..=4"),
    k("dlmfd.contacts.steps_per_contact", "DEM sub-steps per contact time of the stiffest contact ([dlmfd.contacts]: free particles collide with each other and the walls through the DEM, sub-cycled in each fluid step with the hydrodynamic force held; every particle free, spheres and polyhedra; not with [dlmfd.wall_contact])", "20.0", "finite, >= 10"),
    k("dlmfd.contacts.roughness", "the gap at which a contact starts (m): the roughness height; a sphere's DEM radius grows by half of it, each wall moves in by half", "0.0", "finite, >= 0 (0 for polyhedra)"),
    k("dlmfd.contacts.lubrication", "add the lubrication correction 6 pi mu a*^2 (1/delta - 1/delta_c) v_n below the cut-off (for comparison: otherwise the film is what the mesh resolves); spheres only", "false", "true or false"),
    k("dlmfd.contacts.lubrication_cutoff_cells", "the correction's cut-off gap delta_c, in surface cells", "2.0", "0 < cells <= 8"),
    k("dlmfd.contacts.lubrication_min_gap", "the gap below which the correction saturates (m)", "0.0 (the roughness height, or 0.001 of the smallest radius without one)", "finite, >= 0; below the cut-off"),
    k("dlmfd.contacts.pair.model", "particle-particle contact model (LIGGGHTS names)", "\"hooke/history\"", "\"hooke\" (linear, viscous Coulomb slider), \"hooke/history\" (linear, tangential history spring), \"hertz\" (Hertz, viscous Coulomb slider) or \"mindlin\" (Hertz, Mindlin no-slip tangential spring)"),
    k("dlmfd.contacts.pair.kn", "normal stiffness (N/m), hooke models", "0.0 (from contact_time)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dlmfd.contacts.pair.contact_time", "contact time the stiffness is derived from (s), hooke models: for the mean particle mass m, m_e = m/2 between particles, m on a wall", "0.0 (kn given)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dlmfd.contacts.pair.kt_ratio", "tangential history stiffness k_t / k_n (hooke/history)", "0.2857 (2/7)", "finite, >= 0"),
    k("dlmfd.contacts.pair.young", "effective Young's modulus Y_e (Pa), hertz and mindlin", "required (hertz, mindlin)", "finite, > 0"),
    k("dlmfd.contacts.pair.shear_modulus", "effective shear modulus G_e (Pa), mindlin", "required (mindlin)", "finite, > 0"),
    k("dlmfd.contacts.pair.restitution", "normal restitution coefficient e (the dashpot is derived from it)", "0.5", "0 < e <= 1"),
    k("dlmfd.contacts.pair.friction", "Coulomb friction coefficient", "0.5", "finite, >= 0"),
    k("dlmfd.contacts.pair.rolling", "rolling friction coefficient (spheres; constant directional torque)", "0.0", "finite, >= 0"),
    k("dlmfd.contacts.pair.tangential_damping", "tangential damping (1/s): eta_t of the slider (hooke, hertz), gamma_t per unit mass of the history springs", "0.0", "finite, >= 0"),
    k("dlmfd.contacts.wall.model", "particle-wall (the whole table defaults to dlmfd.contacts.pair) contact model (LIGGGHTS names)", "\"hooke/history\"", "\"hooke\" (linear, viscous Coulomb slider), \"hooke/history\" (linear, tangential history spring), \"hertz\" (Hertz, viscous Coulomb slider) or \"mindlin\" (Hertz, Mindlin no-slip tangential spring)"),
    k("dlmfd.contacts.wall.kn", "normal stiffness (N/m), hooke models", "0.0 (from contact_time)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dlmfd.contacts.wall.contact_time", "contact time the stiffness is derived from (s), hooke models: for the mean particle mass m, m_e = m/2 between particles, m on a wall", "0.0 (kn given)", "finite, >= 0; kn > 0 or contact_time > 0, not both"),
    k("dlmfd.contacts.wall.kt_ratio", "tangential history stiffness k_t / k_n (hooke/history)", "0.2857 (2/7)", "finite, >= 0"),
    k("dlmfd.contacts.wall.young", "effective Young's modulus Y_e (Pa), hertz and mindlin", "required (hertz, mindlin)", "finite, > 0"),
    k("dlmfd.contacts.wall.shear_modulus", "effective shear modulus G_e (Pa), mindlin", "required (mindlin)", "finite, > 0"),
    k("dlmfd.contacts.wall.restitution", "normal restitution coefficient e (the dashpot is derived from it)", "0.5", "0 < e <= 1"),
    k("dlmfd.contacts.wall.friction", "Coulomb friction coefficient", "0.5", "finite, >= 0"),
    k("dlmfd.contacts.wall.rolling", "rolling friction coefficient (spheres; constant directional torque)", "0.0", "finite, >= 0"),
    k("dlmfd.contacts.wall.tangential_damping", "tangential damping (1/s): eta_t of the slider (hooke, hertz), gamma_t per unit mass of the history springs", "0.0", "finite, >= 0"),
    k("dlmfd.particles", "the resolved particles ([[dlmfd.particles]] tables)", "required (unless [[dlmfd.insert]] places them)", "at least one table; each inside the domain on its bounded axes, none overlapping"),
    k("dlmfd.particles[].shape", "particle shape", "required", "\"sphere\" (diameter), \"cube\" (edge), \"polyhedron\" (vertices), \"composite\" (parts) or \"spheroid\" (diameter and aspect_ratio)"),
    k("dlmfd.particles[].diameter", "sphere diameter; a spheroid's equal-volume diameter (m)", "required (sphere, spheroid)", "finite, > 0"),
    k("dlmfd.particles[].aspect_ratio", "spheroid a/b: x^2/a^2 + (y^2 + z^2)/b^2 = 1 in the body frame, b = (diameter/2)/(a/b)^(1/3)", "required (spheroid)", "0.1..=10 (> 1 prolate, < 1 oblate)"),
    k("dlmfd.particles[].edge", "cube edge (m)", "required (cube)", "finite, > 0"),
    k("dlmfd.particles[].vertices", "points whose convex hull is the particle (m)", "required (polyhedron)", "an array of [x, y, z], not all in one plane"),
    k("dlmfd.particles[].parts", "convex parts of a non-convex particle, each the points of its hull (m), glued where they touch (overlapping parts count their common volume twice in the mass)", "required (composite)", "an array of arrays of [x, y, z], each not all in one plane"),
    k("dlmfd.particles[].density", "particle density (kg/m^3)", "required", "finite, > 0"),
    k("dlmfd.particles[].centre", "centre of mass (m)", "required", "3 finite numbers; the particle inside the domain on its bounded axes, clear of the particles before it"),
    k("dlmfd.particles[].orientation", "body -> world rotation of the shape as given, a quaternion [w, x, y, z]", "[1.0, 0.0, 0.0, 0.0]", "4 finite numbers of norm 1 (within 1e-9)"),
    k("dlmfd.particles[].velocity", "velocity U (m/s): imposed (the constant part of the path), or the start of a free particle", "[0.0, 0.0, 0.0]", "3 finite numbers; 0 for motion = \"fixed\""),
    k("dlmfd.particles[].omega", "angular velocity (rad/s): imposed (the constant part of the path), or the start of a free particle", "[0.0, 0.0, 0.0]", "3 finite numbers; 0 for motion = \"fixed\""),
    k("dlmfd.particles[].motion", "how the particle moves", "required", "\"fixed\" (at rest), \"imposed\" (a prescribed path: velocity and omega, plus the oscillation amplitude / angular_amplitude at frequency; the centre and orientation follow it) or \"free\" (Newton-Euler under the fluid force, gravity and the wall contacts)"),
    k("dlmfd.particles[].amplitude", "imposed motion: translation amplitude A (m), centre x0 + U t + A sin(2 pi f t)", "[0.0, 0.0, 0.0]", "3 finite numbers; 0 unless motion = \"imposed\"; the path inside the domain until flow.end_time"),
    k("dlmfd.particles[].angular_amplitude", "imposed motion: rotation amplitude (rad, axis x angle), turned omega t + amplitude sin(2 pi f t)", "[0.0, 0.0, 0.0]", "3 finite numbers, parallel to omega (or either zero); 0 unless motion = \"imposed\""),
    k("dlmfd.particles[].frequency", "imposed motion: oscillation frequency f (Hz)", "0.0", "finite, >= 0; > 0 with an amplitude; 0 unless motion = \"imposed\""),
    k("dlmfd.insert", "free particles placed in a region ([[dlmfd.insert]] tables, the keys of [[dem.insert]]; after the listed [[dlmfd.particles]]), in file order", "none", "every particle inside the domain, clear of the others and of the listed ones"),
    k("dlmfd.insert[].shape", "grain shape", "required", "\"sphere\", \"cube\", \"tetrahedron\", \"polyhedron\" (vertices) or \"composite\" (parts)"),
    k("dlmfd.insert[].count", "number of grains", "required", "1..=10000000, and they must fit in lo..hi"),
    k("dlmfd.insert[].density", "grain density (kg/m^3)", "2500.0", "finite, > 0"),
    k("dlmfd.insert[].radius", "sphere radius; the mean of a normal or lognormal distribution (m)", "required (sphere: constant, normal, lognormal)", "finite, > 0"),
    k("dlmfd.insert[].radius_distribution", "sphere radius distribution (rand_distr), truncated to radius_min..=radius_max", "\"constant\"", "\"constant\", \"uniform\" (radius_min, radius_max), \"normal\" (radius, radius_sigma in m) or \"lognormal\" (radius = median, radius_sigma of ln r)"),
    k("dlmfd.insert[].radius_min", "smallest sphere radius (m)", "radius - 3 sigma (normal, at least radius/10), radius e^(-3 sigma) (lognormal)", "finite, > 0, <= radius_max"),
    k("dlmfd.insert[].radius_max", "largest sphere radius (m)", "radius + 3 sigma (normal), radius e^(3 sigma) (lognormal)", "finite, > 0, >= radius_min"),
    k("dlmfd.insert[].radius_sigma", "standard deviation of the radius (normal, m) or of ln r (lognormal)", "required (normal, lognormal)", "finite, > 0"),
    k("dlmfd.insert[].edge", "edge of a cube or regular tetrahedron (m)", "required (cube, tetrahedron)", "finite, > 0"),
    k("dlmfd.insert[].vertices", "points whose convex hull is the grain (m)", "required (polyhedron)", "an array of [x, y, z], not all in one plane"),
    k("dlmfd.insert[].parts", "convex parts of a glued grain, each an array of points (m)", "required (composite)", "an array of arrays of [x, y, z]"),
    k("dlmfd.insert[].lo", "low corner of the insertion region (m)", "required", "3 finite numbers, < hi componentwise, inside the walls"),
    k("dlmfd.insert[].hi", "high corner of the insertion region (m)", "required", "3 finite numbers, > lo componentwise, inside the walls"),
    k("dlmfd.insert[].method", "placement in the region", "\"lattice\"", "\"lattice\" (cubic, pitch spacing, x fastest) or \"random\" (uniform centres, bounding spheres clear of all grains so far)"),
    k("dlmfd.insert[].spacing", "lattice pitch (m)", "0.0 (1.05 x the largest bounding diameter)", "finite, >= 0 (lattice only)"),
    k("dlmfd.insert[].velocity", "initial velocity (m/s)", "[0.0, 0.0, 0.0]", "3 finite numbers"),
    k("dlmfd.insert[].velocity_jitter", "each velocity component gets a uniform random part in +-jitter (m/s)", "0.0", "finite, >= 0"),
    k("dlmfd.insert[].orientation", "initial orientation of non-spherical grains", "\"random\"", "\"random\" (uniform rotations) or \"fixed\" (as the points were given)"),
    k("dlmfd.seed", "seed of the [[dlmfd.insert]] tables' random streams (table k draws from seed + k)", "1", "0..=2^64-1"),
    k("twel", "the meso model (two-way Euler/Lagrange): grains of [dem] in the volume-averaged fluid of [flow], coupled by a kernel and a drag closure", "none", "a table, with [flow] and [dem]; no [dlmfd]"),
    k("twel.kernel", "kernel between grains and meso cells (ε, the drag fed back, the fluid velocity read)", "\"gaussian\"", "\"bounding_cube\" (cells >= the largest grain) or \"gaussian\" (the cube diffused on the tree to kernel_width)"),
    k("twel.kernel_width", "the Gaussian's standard deviation per axis, in grain diameters", "1.5", "finite, > 1/sqrt(12) = 0.2887, and kernel_width x twel.diameter <= 1/4 of the shortest domain side (the kernel within +-2 sigma); \"gaussian\" only"),
    k("twel.diffusion", "how the Gaussian's diffusion steps: \"implicit\" (backward Euler, twel.diffusion_steps multigrid solves) or \"explicit\" (forward Euler, as many steps as keep each cell's own share >= 1/2; one product with the Laplacian a step, about a tenth of the implicit work on cells of d or more)", "\"explicit\"", "\"implicit\" or \"explicit\"; \"gaussian\" only"),
    k("twel.diffusion_steps", "implicit diffusion steps of the Gaussian (excess kurtosis 3/n)", "4", "1..=64; \"gaussian\" with diffusion = \"implicit\" only"),
    k("twel.cell_size", "meso cell edge in grain diameters (sets mesh.level from domain.root_size; [mesh] may then be left out)", "0 (the cells of mesh.level)", "0, or finite > 0 with root_size / (cell_size x twel.diameter) a power of two 2^0..=2^16; bounding_cube: >= 1 (and every grain fits a cell); gaussian: >= 0.25"),
    k("twel.diameter", "reference grain diameter d (m): the unit of kernel_width and cell_size", "0 (the diameter of the [[dem.insert]] spheres, all of one constant radius)", "0, or finite > 0 (required when the spheres' radii differ or follow a distribution)"),
    k("twel.closure", "the drag closure (twel::closure)", "\"esteghamatian_2017\"", "\"esteghamatian_2017\", \"di_felice_1994\", \"beetstra_2007\" or \"tenneti_2011\""),
    k("twel.fluid_density", "fluid density rho_f (kg/m^3); the dynamic viscosity is rho_f x flow.nu", "1000.0", "finite, > 0"),
    k("twel.eps_min", "smallest fluid fraction a meso cell may reach (a denser packing stops the run, naming the cell)", "0.2", "0 < eps_min < 1"),
    k("twel.tolerance", "relative residual of the Gaussian's diffusion solves (conservation does not depend on it)", "1e-10", "0 < tolerance < 1"),
    k("twel.stochastic", "the Ornstein-Uhlenbeck stochastic drag C_d' (a [twel.stochastic] table)", "none (deterministic drag)", "a table with table and seed"),
    k("twel.stochastic.seed", "seed of the counter-based normal draws (seed, grain id, step)", "1", "0..=2^64-1"),
    k("twel.stochastic.table", "rows [re, eps, sigma, T]: sigma (drag-coefficient fluctuation) and T (correlation time, s) on a full (Re, eps) grid", "required", "at least one row; every (re, eps) of the grid once, sorted by re then eps; re >= 0, 0 < eps <= 1, sigma >= 0, T >= 0, all finite"),
    k("twel.stochastic.counts", "samples each row was fitted to (written by octograin calibrate); a grain whose lookup gives weight to a row of 0 samples stops the run", "none", "one non-negative integer per row of table"),
    k("twel.stochastic.t_resolved", "whether each row's T was measured (written by octograin calibrate; false: T is a lower bound or not measured)", "none", "one boolean per row of table"),
    k("calibrate", "a calibration of the stochastic drag (octograin calibrate): random arrays of fixed spheres in the periodic [domain] with the [flow] and [dlmfd] of this file, filtered onto meso cells and compared with a closure", "none", "a table, with [flow] and [dlmfd] (no dlmfd.particles) and domain.periodic all true"),
    k("calibrate.diameter", "the spheres' diameter d (m)", "required", "finite, > 0"),
    k("calibrate.density", "the spheres' density (kg/m^3) in a free run", "2500.0", "finite, > dlmfd.fluid_density (with a free run)"),
    k("calibrate.warmup", "flow time (s) a free run runs before its first sample", "0.0", "finite, > 0 (required with a free run)"),
    k("calibrate.samples", "samples per sphere of a free run", "100", "2..=100000"),
    k("calibrate.sample_every", "steps between two samples of a free run (flow.fixed_dt apart)", "5", "1..=10000"),
    k("calibrate.closure", "the deterministic closure the resolved drag is compared with", "\"esteghamatian_2017\"", "\"esteghamatian_2017\", \"di_felice_1994\", \"beetstra_2007\" or \"tenneti_2011\""),
    k("calibrate.filter_width", "the meso cell edge, in diameters (the micro tree coarsened to it)", "required", "root_size / (filter_width x diameter) a power of two 2^k with k <= mesh.level (the micro tree's coarsest leaves); bounding_cube: >= 1"),
    k("calibrate.kernel", "the meso model's kernel the filtered fields are read with at a particle", "\"bounding_cube\"", "\"bounding_cube\" or \"gaussian\""),
    k("calibrate.kernel_width", "the Gaussian's standard deviation per axis, in diameters", "1.5", "finite, > 1/sqrt(12) = 0.2887; \"gaussian\" only"),
    k("calibrate.diffusion", "how the Gaussian's diffusion steps (as twel.diffusion)", "\"explicit\"", "\"implicit\" or \"explicit\"; \"gaussian\" only"),
    k("calibrate.diffusion_steps", "implicit diffusion steps of the Gaussian", "4", "1..=64; \"gaussian\" with diffusion = \"implicit\" only"),
    k("calibrate.gap", "the smallest surface-to-surface distance of a packing, in diameters", "0.05", "0..=0.5"),
    k("calibrate.steady", "a run is steady when its superficial velocity changed by less than this (relative) over the last hundredth of L^2/nu", "1e-4", "0 < steady < 1"),
    k("calibrate.re_edges", "bin edges in the filtered particle Reynolds number rho_f eps |w| d / mu", "required", "at least 2, finite, >= 0, strictly increasing"),
    k("calibrate.eps_edges", "bin edges in the filtered fluid fraction", "required", "at least 2, in [0, 1], strictly increasing"),
    k("calibrate.unresolved_t", "a bin whose correlation time the runs do not resolve (fixed spheres: a steady drag)", "\"bound\" (its lower bound, flagged)", "\"bound\" or \"refuse\""),
    k("calibrate.meso_case", "a meso case whose grains (twel.diameter) and fluid (flow.nu, twel.fluid_density) the micro runs must match, relative to this file", "none", "a path to a case with [twel]"),
    k("calibrate.runs", "the micro runs ([[calibrate.runs]] tables)", "required", "at least one"),
    k("calibrate.runs[].solid_fraction", "solid fraction phi = 1 - eps of the random array (the box of [domain]; n = round(phi V / (pi d^3 / 6)) spheres)", "required", "0 < phi <= 0.55"),
    k("calibrate.runs[].re", "superficial Reynolds number the mean pressure gradient aims at (from the closure; the filtered Re is measured)", "required", "0 < re <= 1000"),
    k("calibrate.runs[].seed", "seed of the packing", "0 (the run's position in the list, from 1)", "0..=2^64-1"),
    k("calibrate.runs[].motion", "the spheres' motion: at rest, or settling along -x under the gravity that the closure says gives the asked Re, against the mean pressure gradient that carries their buoyant weight (flow.fixed_dt and [dlmfd.contacts] required)", "\"fixed\"", "\"fixed\" or \"free\""),
    k("calibrate.runs[].gravity", "a free run's gravity along -x (m/s^2) instead of the closure's at re (re then sets only the start's slip; the spheres settle at the Re it gives)", "0 (from re)", "0 <= gravity <= 1000, free runs only"),
    k("run.steps", "adapt + solve steps (a flow, DEM or DLM/FD case: the most steps)", "1 (a DEM or DLM/FD case: no cap)", "1..=1000000"),
    k("run.dt", "time per step (s); moves the refine regions (not in a flow case: see flow.fixed_dt)", "0.1", "finite, > 0"),
    k("run.adapt_every", "adapt the mesh every N steps (not in a flow case: see flow.adapt.every)", "1", "1..=run.steps"),
    k("output.dir", "output folder (--out overrides it)", "\"out\"", "non-empty path"),
    k("output.every", "write VTKHDF every N steps (a DEM case: PolyData of the grains; a DLM/FD case: the flow, as a flow case)", "1", ">= 0 (0 = never)"),
    k("output.checkpoint_every", "write a checkpoint every N steps (NAME_000042.ckpt.h5; a DEM case: NAME_000042.dem.ckpt; a DLM/FD case: NAME_000042.dlmfd.ckpt.h5)", "0", ">= 0 (0 = never)"),
    k("output.name", "base name of the output files", "case file stem", "non-empty, no '/' or '\\'"),
    k("parallel.ghost_depth", "ghost cell layers around each partition", "1", "1..=4"),
    k("parallel.threads", "rayon threads per rank", "0 (all cores)", "0..=1024"),
];

/// The documentation of `path` (`mesh.refine[2].level` finds `mesh.refine[].level`;
/// an array element `domain.roots[1]` finds `domain.roots`).
pub fn doc(path: &str) -> Option<&'static KeyDoc> {
    let mut generic = generic_path(path);
    loop {
        if let Some(d) = KEYS.iter().find(|d| d.key == generic) {
            return Some(d);
        }
        // An element of a plain array is documented by the array, a key of an
        // inline side table (`flow.sides.x_lo.type`) by the side.
        generic = match generic.strip_suffix("[]") {
            Some(g) => g.to_string(),
            None if generic.starts_with("flow.sides.") && generic.matches('.').count() > 2 => {
                generic[..generic.rfind('.')?].to_string()
            }
            None => return None,
        };
    }
}

/// The allowed range of `path`, or a neutral phrase for keys the schema lacks.
pub fn allowed(path: &str) -> &'static str {
    doc(path).map_or("a key of the version-1 schema", |d| d.allowed)
}

/// `mesh.refine[3].level` → `mesh.refine[].level`.
pub fn generic_path(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push('[');
            }
            ']' => {
                in_index = false;
                out.push(']');
            }
            _ if in_index => {}
            _ => out.push(c),
        }
    }
    out
}

/// The reference table in Markdown (`docs/cases.md` embeds its output).
pub fn markdown_table() -> String {
    let mut s = String::from("| key | meaning | default | allowed |\n|---|---|---|---|\n");
    for d in KEYS {
        let esc = |t: &str| t.replace('|', "\\|");
        s.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            d.key,
            esc(d.meaning),
            esc(d.default),
            esc(d.allowed)
        ));
    }
    s
}
