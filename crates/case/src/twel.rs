//! `[twel]`: the meso model (two-way Euler/Lagrange, `twel::coupling`) in a case
//! that also has `[flow]` (the volume-averaged fluid on the meso cells) and
//! `[dem]` (every grain): the kernel between grains and cells, the meso cell
//! size, the drag closure by name and an optional stochastic drag table, read
//! as a CFDEMcoupling user writes `couplingProperties` (the voidage and force
//! models, the drag law, the fluid density).
//!
//! The meso cell size is `mesh.level` as in any flow case, or `twel.cell_size`
//! in grain diameters (the level then follows from `domain.root_size`; `[mesh]`
//! may be left out). Checked in `twel_check.rs`.

use serde::{Deserialize, Serialize};

use math::Real;

/// `[twel]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TwelSpec {
    /// "bounding_cube" or "gaussian".
    pub kernel: String,
    /// The Gaussian's standard deviation in grain diameters.
    pub kernel_width: Real,
    /// How the Gaussian's diffusion steps: "implicit" or "explicit".
    pub diffusion: String,
    /// Implicit diffusion steps of the Gaussian.
    pub diffusion_steps: u32,
    /// Meso cell edge in grain diameters; 0: from `mesh.level`.
    pub cell_size: Real,
    /// Reference grain diameter (m); 0: the spheres' (constant) diameter.
    pub diameter: Real,
    /// The drag closure's name.
    pub closure: String,
    /// Fluid density (kg/m³); the viscosity is `flow.nu` times it.
    pub fluid_density: Real,
    /// Smallest fluid fraction a cell may reach (denser stops the run).
    pub eps_min: Real,
    /// Relative tolerance of the Gaussian's diffusion solves.
    pub tolerance: Real,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stochastic: Option<StochasticSpec>,
}

impl Default for TwelSpec {
    fn default() -> TwelSpec {
        TwelSpec {
            kernel: "gaussian".into(),
            kernel_width: 1.5,
            diffusion: "explicit".into(),
            diffusion_steps: 4,
            cell_size: 0.0,
            diameter: 0.0,
            closure: "esteghamatian_2017".into(),
            fluid_density: 1000.0,
            eps_min: 0.2,
            tolerance: 1e-10,
            stochastic: None,
        }
    }
}

/// `[twel.stochastic]`: the Ornstein–Uhlenbeck drag fluctuation.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StochasticSpec {
    /// Seed of the counter-based draws.
    #[serde(default = "one")]
    pub seed: u64,
    /// Rows [re, eps, sigma, T] on a full grid, sorted by re then eps.
    pub table: Vec<[Real; 4]>,
    /// Samples each row was fitted to (a calibrated table); empty: not given.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub counts: Vec<u64>,
    /// Whether each row's T was measured (a calibrated table); empty: not given.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub t_resolved: Vec<bool>,
}

fn one() -> u64 {
    1
}

/// The kernel names `twel.kernel` takes.
pub const KERNELS: [&str; 2] = ["bounding_cube", "gaussian"];

/// The closure names `twel.closure` takes (the setup layer checks they are the
/// model's own, `twel::DragLaw::ALL`).
pub const CLOSURES: [&str; 4] = [
    "esteghamatian_2017",
    "di_felice_1994",
    "beetstra_2007",
    "tenneti_2011",
];
