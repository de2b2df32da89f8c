//! The case-file schema: one struct per TOML section, with the defaults of `keys.rs`.
//!
//! These types are what the rest of the program reads; `parse` only hands them out
//! after `validate` has checked every range, so a solver never re-checks its input.
//! Two sections are read through a flat "file" shape and converted: `[mesh]` (the
//! default of `max_level` is `level`) and `[[mesh.refine]]` (the keys allowed depend on
//! `shape`, and a Rust enum says that better than optional fields).

use serde::{Deserialize, Serialize};

use math::{Real, Vec3};

/// A whole case file, version 1.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Case-file format version; only `1` is read.
    pub version: u32,
    pub domain: DomainSpec,
    /// Required, except in a DEM case (checked in `validate.rs`).
    #[serde(default)]
    pub mesh: MeshSpec,
    #[serde(default)]
    pub poisson: PoissonSpec,
    #[serde(default)]
    pub run: RunSpec,
    #[serde(default)]
    pub output: OutputSpec,
    #[serde(default)]
    pub parallel: ParallelSpec,
    /// `[flow]`: present in a Navier–Stokes case (then there is no `[poisson]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow: Option<super::flow::FlowSpec>,
    /// `[dem]`: present in a discrete-element case (no `[flow]`, no `[poisson]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dem: Option<super::dem::DemSpec>,
    /// `[dlmfd]`: resolved particles in a flow case (needs `[flow]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dlmfd: Option<super::dlmfd::DlmfdSpec>,
    /// `[twel]`: the meso model, grains of `[dem]` in the fluid of `[flow]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub twel: Option<super::twel::TwelSpec>,
    /// `[calibrate]`: the stochastic drag's calibration from random arrays of
    /// the `[dlmfd]` coupling (`octograin calibrate`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibrate: Option<super::calibrate::CalibrateSpec>,
}

/// `[domain]`: a brick of root cubes.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Root cubes per axis.
    pub roots: [u32; 3],
    /// Edge of one root cube (m).
    pub root_size: Real,
    /// Lower corner of the domain (m).
    #[serde(default)]
    pub origin: Vec3,
    /// Periodic axes.
    #[serde(default)]
    pub periodic: [bool; 3],
}

/// `[mesh]`: the base level and how deep refinement may go (the default, level 0,
/// is for DEM cases, which need no mesh).
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(from = "MeshFile")]
pub struct MeshSpec {
    /// Level of the uniform starting mesh below each root.
    pub level: u8,
    /// Finest level any cell may reach.
    pub max_level: u8,
    /// Geometric refinement regions.
    pub refine: Vec<RefineSpec>,
}

/// `[mesh]` as written: `max_level` may be left out.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshFile {
    level: u8,
    max_level: Option<u8>,
    #[serde(default)]
    refine: Vec<RefineSpec>,
}

impl From<MeshFile> for MeshSpec {
    fn from(m: MeshFile) -> MeshSpec {
        MeshSpec {
            level: m.level,
            max_level: m.max_level.unwrap_or(m.level),
            refine: m.refine,
        }
    }
}

/// One `[[mesh.refine]]` region: cells inside `region` are refined to `level`, and the
/// region moves at `velocity` during a run.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(try_from = "RefineFile", into = "RefineFile")]
pub struct RefineSpec {
    pub region: Region,
    /// Speed of the region (m/s); it is at `centre + velocity * t` at time t.
    pub velocity: Vec3,
    /// Target level inside the region.
    pub level: u8,
}

/// The shape of a refinement region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    /// A ball of radius `radius`.
    Sphere { centre: Vec3, radius: Real },
    /// The band `|r - radius| <= width` around a sphere (e.g. a particle surface).
    SphereShell {
        centre: Vec3,
        radius: Real,
        width: Real,
    },
    /// An axis-aligned box.
    Box { lo: Vec3, hi: Vec3 },
    /// Every cell whose near face lies within `width` of a bounded side of the
    /// domain (boundary layers along walls).
    Walls { width: Real },
}

impl Region {
    /// The value of the `shape` key.
    pub fn shape_name(&self) -> &'static str {
        self.shape().name()
    }

    fn shape(&self) -> Shape {
        match self {
            Region::Sphere { .. } => Shape::Sphere,
            Region::SphereShell { .. } => Shape::SphereShell,
            Region::Box { .. } => Shape::Box,
            Region::Walls { .. } => Shape::Walls,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
enum Shape {
    Sphere,
    SphereShell,
    Box,
    Walls,
}

impl Shape {
    fn name(self) -> &'static str {
        match self {
            Shape::Sphere => "sphere",
            Shape::SphereShell => "sphere_shell",
            Shape::Box => "box",
            Shape::Walls => "walls",
        }
    }

    /// The geometric keys this shape needs (and the only ones it accepts).
    fn keys(self) -> &'static [&'static str] {
        match self {
            Shape::Sphere => &["centre", "radius"],
            Shape::SphereShell => &["centre", "radius", "width"],
            Shape::Box => &["lo", "hi"],
            Shape::Walls => &["width"],
        }
    }
}

/// `[[mesh.refine]]` as written: every geometric key optional, checked against `shape`.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RefineFile {
    shape: Shape,
    #[serde(skip_serializing_if = "Option::is_none")]
    centre: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    radius: Option<Real>,
    #[serde(skip_serializing_if = "Option::is_none")]
    width: Option<Real>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lo: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    hi: Option<Vec3>,
    #[serde(default)]
    velocity: Vec3,
    level: u8,
}

/// The errors below use serde's own wording ("missing field `x`", "unknown field `x`")
/// so that `parse` maps them to a key and a line the same way as serde's errors.
impl TryFrom<RefineFile> for RefineSpec {
    type Error = String;

    fn try_from(f: RefineFile) -> Result<RefineSpec, String> {
        let present = [
            ("centre", f.centre.is_some()),
            ("radius", f.radius.is_some()),
            ("width", f.width.is_some()),
            ("lo", f.lo.is_some()),
            ("hi", f.hi.is_some()),
        ];
        let wanted = f.shape.keys();
        let list = wanted.join(", ");
        let name = f.shape.name();
        for (key, is_set) in present {
            if is_set && !wanted.contains(&key) {
                return Err(format!(
                    "unknown field `{key}`, shape \"{name}\" takes {list}"
                ));
            }
            if !is_set && wanted.contains(&key) {
                return Err(format!(
                    "missing field `{key}`, shape \"{name}\" needs {list}"
                ));
            }
        }
        // Every key the shape needs is present (checked just above).
        let region = match f.shape {
            Shape::Sphere => Region::Sphere {
                centre: f.centre.unwrap_or_default(),
                radius: f.radius.unwrap_or_default(),
            },
            Shape::SphereShell => Region::SphereShell {
                centre: f.centre.unwrap_or_default(),
                radius: f.radius.unwrap_or_default(),
                width: f.width.unwrap_or_default(),
            },
            Shape::Box => Region::Box {
                lo: f.lo.unwrap_or_default(),
                hi: f.hi.unwrap_or_default(),
            },
            Shape::Walls => Region::Walls {
                width: f.width.unwrap_or_default(),
            },
        };
        Ok(RefineSpec {
            region,
            velocity: f.velocity,
            level: f.level,
        })
    }
}

impl From<RefineSpec> for RefineFile {
    fn from(r: RefineSpec) -> RefineFile {
        let mut f = RefineFile {
            shape: r.region.shape(),
            centre: None,
            radius: None,
            width: None,
            lo: None,
            hi: None,
            velocity: r.velocity,
            level: r.level,
        };
        match r.region {
            Region::Sphere { centre, radius } => {
                f.centre = Some(centre);
                f.radius = Some(radius);
            }
            Region::SphereShell {
                centre,
                radius,
                width,
            } => {
                f.centre = Some(centre);
                f.radius = Some(radius);
                f.width = Some(width);
            }
            Region::Box { lo, hi } => {
                f.lo = Some(lo);
                f.hi = Some(hi);
            }
            Region::Walls { width } => f.width = Some(width),
        }
        f
    }
}

/// `[poisson]`: the elliptic problem −∇·(β∇u) + λu = f and how multigrid solves it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PoissonSpec {
    pub problem: Problem,
    pub boundary: Boundary,
    pub beta: Beta,
    /// Helmholtz coefficient; kept ≤ 0 so that the operator stays definite.
    pub lambda: Real,
    /// Relative residual at which the V-cycles stop.
    pub tolerance: Real,
    pub max_cycles: u32,
    pub pre_smooth: u32,
    pub post_smooth: u32,
}

impl Default for PoissonSpec {
    fn default() -> PoissonSpec {
        PoissonSpec {
            problem: Problem::Manufactured,
            boundary: Boundary::Neumann,
            beta: Beta::Constant,
            lambda: 0.0,
            tolerance: 1e-9,
            max_cycles: 50,
            pre_smooth: 2,
            post_smooth: 3,
        }
    }
}

/// Which right-hand side and exact solution the Poisson run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Problem {
    /// A manufactured solution with a known exact answer.
    Manufactured,
}

/// Boundary condition on every non-periodic face of the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Boundary {
    Neumann,
    Dirichlet,
    Periodic,
}

impl Boundary {
    pub fn name(self) -> &'static str {
        match self {
            Boundary::Neumann => "neumann",
            Boundary::Dirichlet => "dirichlet",
            Boundary::Periodic => "periodic",
        }
    }
}

/// The diffusion coefficient β.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Beta {
    /// β = 1.
    Constant,
    /// A smooth, strictly positive β(x).
    Variable,
}

/// `[run]`: how many adapt + solve steps, and how far the regions move per step.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunSpec {
    pub steps: u32,
    /// Time per step (s).
    pub dt: Real,
    /// Adapt the mesh every this many steps.
    pub adapt_every: u32,
}

impl Default for RunSpec {
    fn default() -> RunSpec {
        RunSpec {
            steps: 1,
            dt: 0.1,
            adapt_every: 1,
        }
    }
}

/// `[output]`: where VTKHDF files and checkpoints go, and how often.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Output folder, relative to the current directory (`--out` overrides it).
    pub dir: String,
    /// Write a VTKHDF snapshot every this many steps; 0 = never.
    pub every: u32,
    /// Write a checkpoint every this many steps; 0 = never.
    pub checkpoint_every: u32,
    /// Base name of the output files; `parse` fills in the case file's stem when the
    /// key is absent.
    pub name: String,
}

impl Default for OutputSpec {
    fn default() -> OutputSpec {
        OutputSpec {
            dir: "out".into(),
            every: 1,
            checkpoint_every: 0,
            name: String::new(),
        }
    }
}

/// `[parallel]`: ghost-layer depth and thread count.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ParallelSpec {
    /// Ghost cells kept around each rank's partition, in cell layers.
    pub ghost_depth: u32,
    /// Rayon threads per rank; 0 = all cores.
    pub threads: u32,
}

impl Default for ParallelSpec {
    fn default() -> ParallelSpec {
        ParallelSpec {
            ghost_depth: 1,
            threads: 0,
        }
    }
}
