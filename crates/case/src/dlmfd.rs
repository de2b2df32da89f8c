//! `[dlmfd]`: resolved particles in a Navier–Stokes case, by the distributed
//! Lagrange multiplier / fictitious domain method (`crate::dlmfd`: Glowinski et al.
//! 1999, Wachs 2011; seed eqs. 1–5, 18–19). The fluid is the `[flow]` table's (ν,
//! sides, initial field, time step, wavelet adaptation); `[dlmfd]` adds the
//! particles (`[[dlmfd.particles]]`: shape, size, density, centre, orientation,
//! velocity, motion "fixed" | "imposed" | "free", the oscillation of an imposed
//! one), the fluid density ρ_f (forces
//! are ρ_f × the multiplier sums), the coupling's settings (boundary-point spacing
//! α, the viscous stage, the Uzawa stopping rule `[dlmfd.uzawa]`), the
//! surface-following mesh (`[dlmfd.refine]`: cells per diameter or the surface
//! level `mesh.max_level`, shell and grading, the gaps between surfaces), gravity
//! and the wall contacts of free particles (`[dlmfd.wall_contact]`), or the
//! contacts of free particles with each other and the walls through the DEM
//! (`[dlmfd.contacts]`, the laws as `[dem.contact]` writes them).
//!
//! These are the file's shapes only: `dlmfd::setup` maps them onto the solver's
//! own structs (`DlmfdParams`, `UzawaParams`, `WallContact`, `SurfaceRefine`,
//! `Particle`); the defaults here are those structs' `Default`s, and a test of
//! the setup layer checks that the two agree.
//! Ranges are checked in `dlmfd_check.rs`; the meaning of every key is in `keys.rs`.

use serde::{Deserialize, Serialize};

use math::{Real, Vec3};

/// `[dlmfd]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DlmfdSpec {
    /// ρ_f (kg/m³).
    pub fluid_density: Real,
    /// Boundary-point spacing / local cell size.
    pub alpha: Real,
    /// Boundary points retracted inwards by this × the surface cell size.
    pub retract: Real,
    /// Impose the constraint inside the viscous solve too.
    pub viscous_stage: bool,
    /// Hold the MAC faces inside a particle at its rigid velocity.
    pub rigid_faces: bool,
    /// The control-volume force check's boxes: bounding radius + this many
    /// surface cells, one box per entry (empty: no check).
    pub control_volume_cells: Vec<Real>,
    /// Gravity on free particles (their buoyant weight) (m/s²).
    pub gravity: Vec3,
    /// A velocity the flow will reach (m/s): dt ≤ cfl h / velocity_scale at the
    /// surface cell size h, for the first steps from rest; 0: no such cap.
    pub velocity_scale: Real,
    pub uzawa: UzawaSpec,
    pub refine: RefineSurfaceSpec,
    pub wall_contact: WallContactSpec,
    /// Contacts between free particles and with the walls through the DEM
    /// (`[dlmfd.contacts]`); absent: each particle alone against the walls.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contacts: Option<ContactsSpec>,
    pub particles: Vec<ParticleSpec>,
    /// Free particles placed in a region (`[[dlmfd.insert]]`, the keys of
    /// `[[dem.insert]]`), after the listed ones.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub insert: Vec<super::dem::InsertSpec>,
    /// Seed of the insertions' random streams (one per table, seed + index).
    pub seed: u64,
}

impl Default for DlmfdSpec {
    fn default() -> DlmfdSpec {
        DlmfdSpec {
            fluid_density: 1.0,
            alpha: 2.0,
            retract: 0.3,
            viscous_stage: true,
            rigid_faces: false,
            control_volume_cells: vec![3.0],
            gravity: [0.0; 3],
            velocity_scale: 0.0,
            uzawa: UzawaSpec::default(),
            refine: RefineSurfaceSpec::default(),
            wall_contact: WallContactSpec::default(),
            contacts: None,
            particles: Vec::new(),
            insert: Vec::new(),
            seed: 1,
        }
    }
}

/// `[dlmfd.uzawa]`: the stopping rule of the constraint solve.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct UzawaSpec {
    /// RMS constraint residual relative to the largest velocity on the points.
    pub tolerance: Real,
    pub max_iterations: u32,
}

impl Default for UzawaSpec {
    fn default() -> UzawaSpec {
        UzawaSpec {
            tolerance: 1e-7,
            max_iterations: 500,
        }
    }
}

/// `[dlmfd.refine]`: the mesh around the particle surfaces.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RefineSurfaceSpec {
    /// Cells across the smallest particle's diameter (a power of two); 0: the
    /// surface sits at `mesh.max_level`.
    pub cells_per_diameter: u32,
    /// Half-width of the finest shell, in surface cells.
    pub shell: Real,
    /// Cells of each coarser level before the next coarsening.
    pub grading: Real,
    /// Cells per diameter the wavelet criterion may refine the wake to (a power
    /// of two ≤ `cells_per_diameter`); 0: the surface's.
    pub wake_cells_per_diameter: u32,
    /// Levels beyond the surface level the gaps between two surfaces (particles,
    /// no-slip and free-slip sides) may take; 0: no gap refinement.
    pub gap_levels: u32,
    /// A gap narrower than this many surface cells is refined until it holds
    /// about this many cells.
    pub gap_cells: Real,
    /// Cells across the boundary-layer thickness d Re^(-1/2) at the surface
    /// (`dlmfd::BoundaryLayer`); 0: off, the surface level is
    /// `cells_per_diameter`'s.
    pub boundary_layer_cells: u32,
}

impl Default for RefineSurfaceSpec {
    fn default() -> RefineSurfaceSpec {
        // the shell and grading `SurfaceRefine::for_diameter` uses
        RefineSurfaceSpec {
            cells_per_diameter: 0,
            shell: 3.0,
            grading: 4.0,
            wake_cells_per_diameter: 0,
            gap_levels: 0,
            gap_cells: 2.0,
            boundary_layer_cells: 0,
        }
    }
}

/// `[dlmfd.wall_contact]`: free particles against the domain's walls.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallContactSpec {
    /// Contact duration (s); 0: no contacts.
    pub contact_time: Real,
    pub restitution: Real,
    /// The contact starts at this gap, in surface cells.
    pub range_cells: Real,
}

impl Default for WallContactSpec {
    fn default() -> WallContactSpec {
        WallContactSpec {
            contact_time: 0.0,
            restitution: 0.9,
            range_cells: 0.0,
        }
    }
}

/// `[dlmfd.contacts]`: free particles collide through the DEM, sub-cycled within
/// each fluid step with the hydrodynamic force held.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactsSpec {
    /// DEM sub-steps per contact time of the stiffest contact.
    pub steps_per_contact: Real,
    /// The gap at which a contact starts (m): the roughness height.
    pub roughness: Real,
    /// Add the lubrication correction below `lubrication_cutoff_cells` (for
    /// comparison: the film is otherwise what the mesh resolves).
    pub lubrication: bool,
    /// Its cut-off gap, in surface cells.
    pub lubrication_cutoff_cells: Real,
    /// The gap at which it saturates (m); 0: the roughness height, or 0.001 of
    /// the smallest radius without one.
    pub lubrication_min_gap: Real,
    /// `[dlmfd.contacts.pair]`: the law between particles, as `[dem.contact]`.
    pub pair: super::dem::ContactSpec,
    /// `[dlmfd.contacts.wall]`: against the walls; absent: the pair law.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<super::dem::ContactSpec>,
}

impl Default for ContactsSpec {
    fn default() -> ContactsSpec {
        ContactsSpec {
            steps_per_contact: 20.0,
            roughness: 0.0,
            lubrication: false,
            lubrication_cutoff_cells: 2.0,
            lubrication_min_gap: 0.0,
            pair: super::dem::ContactSpec::default(),
            wall: None,
        }
    }
}

/// The shape of a particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParticleShape {
    /// `diameter`.
    Sphere,
    /// `edge`.
    Cube,
    /// The convex hull of `vertices`.
    Polyhedron,
    /// The union of the convex hulls `parts`, glued where they touch: a non-convex
    /// particle (an L, a cross, a dumbbell of polyhedra).
    Composite,
    /// `diameter` (of the sphere of equal volume) and `aspect_ratio` a/b: the
    /// spheroid x²/a² + (y² + z²)/b² = 1 with b = (diameter/2)/(a/b)^(1/3), its
    /// symmetry axis along body x.
    Spheroid,
}

impl ParticleShape {
    pub fn name(self) -> &'static str {
        match self {
            ParticleShape::Sphere => "sphere",
            ParticleShape::Cube => "cube",
            ParticleShape::Polyhedron => "polyhedron",
            ParticleShape::Composite => "composite",
            ParticleShape::Spheroid => "spheroid",
        }
    }

    /// The (first) size key this shape takes.
    pub fn size_key(self) -> &'static str {
        self.size_keys()[0]
    }

    /// The size keys this shape takes (and the only ones).
    pub fn size_keys(self) -> &'static [&'static str] {
        match self {
            ParticleShape::Sphere => &["diameter"],
            ParticleShape::Cube => &["edge"],
            ParticleShape::Polyhedron => &["vertices"],
            ParticleShape::Composite => &["parts"],
            ParticleShape::Spheroid => &["diameter", "aspect_ratio"],
        }
    }
}

/// Every size key of `[[dlmfd.particles]]`.
pub const SIZE_KEYS: [&str; 5] = ["diameter", "edge", "vertices", "parts", "aspect_ratio"];

/// How a particle moves (`dlmfd::Motion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionSpec {
    /// At rest (U = ω = 0).
    Fixed,
    /// A prescribed motion: U and ω, and an optional oscillation (`amplitude`,
    /// `angular_amplitude`, `frequency`); the particle moves along it.
    Imposed,
    /// Newton–Euler under the fluid force, gravity and the wall contacts.
    Free,
}

impl MotionSpec {
    pub fn name(self) -> &'static str {
        match self {
            MotionSpec::Fixed => "fixed",
            MotionSpec::Imposed => "imposed",
            MotionSpec::Free => "free",
        }
    }
}

/// `[[dlmfd.particles]]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    pub shape: ParticleShape,
    /// Sphere diameter, or a spheroid's equal-volume diameter (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter: Option<Real>,
    /// A spheroid's a/b (semi-axis along body x over the other two).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aspect_ratio: Option<Real>,
    /// Cube edge (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<Real>,
    /// Points whose convex hull is the particle (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<Vec3>>,
    /// The convex parts of a composite, each the points of its hull (m), in one
    /// frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parts: Option<Vec<Vec<Vec3>>>,
    /// Density (kg/m³).
    pub density: Real,
    /// Centre of mass (m).
    pub centre: Vec3,
    /// Body → world rotation, a unit quaternion [w, x, y, z], applied to the
    /// shape as its points were given.
    #[serde(default = "identity")]
    pub orientation: [Real; 4],
    #[serde(default)]
    pub velocity: Vec3,
    #[serde(default)]
    pub omega: Vec3,
    pub motion: MotionSpec,
    /// Imposed motion: translation amplitude A (m), x = x0 + U t + A sin(2 pi f t).
    #[serde(default)]
    pub amplitude: Vec3,
    /// Imposed motion: rotation amplitude (rad, axis x angle), parallel to `omega`.
    #[serde(default)]
    pub angular_amplitude: Vec3,
    /// Imposed motion: oscillation frequency f (Hz).
    #[serde(default)]
    pub frequency: Real,
}

fn identity() -> [Real; 4] {
    [1.0, 0.0, 0.0, 0.0]
}
