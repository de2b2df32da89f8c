//! `octograin validate meso-…`: the meso model (two-way Euler/Lagrange,
//! `twel`) against a single-particle law, starting from its case file in
//! `cases/` as a user's run does.
//!
//! - `settling`: one sphere settling on meso cells of 2 d, 1 d and d/2 with the
//!   Gaussian kernel (and 2 d, 1 d with the bounding cube): the terminal
//!   velocity against Schiller & Naumann's (1935) single-sphere law;
//! - `packed_bed`: fluid driven through a fixed bed at ε = 0.4 and 0.5, Re 1 to
//!   100: the pressure drop against Ergun (1952) and the closure's own;
//! - `min_fluidization`: the inflow stepped up through u_mf and down again
//!   under a bed of grains: u_mf against Wen & Yu (1966);
//! - `fluidized_bed`: the fluidized bed of Esteghamatian, Rahmani & Wachs 2017
//!   with three kernels/drags: Δp against the buoyant weight, bed height, ε(z),
//!   granular temperatures (`bed`: the measurements, `bed_plots`: the PNGs).

pub mod bed;
pub mod bed_plots;
pub mod fluidized_bed;
pub mod min_fluidization;
pub mod packed_bed;
pub mod settling;

use crate::studies::report::Report;
use parallel::Comm;
use std::path::Path;

pub const CASES: &[(&str, &str)] = &[
    ("meso-settling", "meso model: one sphere (d = 1 mm glass in water, Re ~ 146) settling on meso cells of 2 d, 1 d, d/2 with the Gaussian kernel (1.5 d): terminal velocity within 3 % of Schiller-Naumann's single-sphere law, the three within 1 % of each other; the bounding cube on 2 d and 1 d reported (PNG of w(t) with --out)"),
    ("meso-bed", "meso model: the fluidized bed of Esteghamatian, Rahmani & Wachs 2017 (2000 spheres, 10 x 10 x 35 d, rho_p/rho_f 10, u_in/u_mf 3, Re_in 6) with the bounding cube, the Gaussian kernel and the Gaussian kernel plus stochastic drag: dp within 1 % of the buoyant weight per area; bed height, eps profile, granular temperatures, particle-steps/s and cell-steps/s reported (PNGs with --out)"),
    ("min-fluidization", "meso model: the inflow under a poured bed of 1500 glass beads in water (d = 1 mm, Ar 14715) stepped up through u_mf and down again: u_mf (fixed-bed branch of the decreasing curve meeting the buoyant weight per area) within 15 % of Wen & Yu 1966 (PNG of dp against u with Ergun's line with --out)"),
    ("min-fluidization-di_felice_1994", "min-fluidization with Di Felice's 1994 drag in place of Esteghamatian et al.'s (same gate)"),
    ("min-fluidization-beetstra_2007", "min-fluidization with Beetstra, van der Hoef & Kuipers' 2007 drag (same gate)"),
    ("min-fluidization-tenneti_2011", "min-fluidization with Tenneti, Garg & Subramaniam's 2011 drag (same gate)"),
    ("packed-bed", "meso model: water driven through a fixed body-centred cubic bed of spheres at eps 0.4 and 0.5, Re 1, 10, 100: dp/L within 10 % of Ergun and within 1 % of the closure's (tenneti_2011) own n F_d/eps"),
];

/// The validation `name` (one of `CASES`).
pub fn run(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&Path>,
) -> Result<Report, crate::Error> {
    parallel::pool::on_this_thread(0, || match name {
        "meso-settling" => settling::validate(comm, name, quick, out),
        "packed-bed" => packed_bed::validate(comm, name, quick),
        "meso-bed" => fluidized_bed::validate(comm, name, quick, out),
        n if n.starts_with("min-fluidization") => {
            min_fluidization::validate(comm, name, quick, out)
        }
        _ => Err(crate::Error::UnknownCase(format!(
            "unknown meso validation '{name}': allowed {}",
            CASES.iter().map(|c| c.0).collect::<Vec<_>>().join(", ")
        ))),
    })
}
