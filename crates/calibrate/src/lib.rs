//! The statistics of the stochastic drag calibration: filtered samples of
//! particle-resolved runs → per-bin fits → the table of the meso model's
//! stochastic drag (`twel::stochastic`).
//!
//! Esteghamatian, Rahmani & Wachs 2017 (Chem. Eng. Sci., §3, Fig. 4) filter
//! particle-resolved arrays onto the meso grid, find the drag of a grain at
//! given (Re, ε) to be a distribution rather than a value, and model it as
//! C_d^t = C̄_d + C′_d, C′_d an Ornstein–Uhlenbeck process per grain with
//! standard deviation σ(Re, ε) and correlation time T(Re, ε). This crate turns
//! the samples (`Sample`, one per particle and output step) into those numbers:
//!
//! - `bins`: the (Re, ε) bins, in the order of the meso table's rows;
//! - `series`: the samples sorted and cut into one series per particle;
//! - `sums`, `correlation`, `bootstrap`, `histogram`: the estimators;
//! - `fit`: every bin's m, σ, T with bootstrap errors (`Params` → `Fit`);
//! - `table`: the result as TOML, with a `[twel.stochastic]` block that
//!   `twel::stochastic::Table::from_rows` accepts, and read back;
//! - `plots`: the histograms against the standard normal and the
//!   autocorrelations against exp(−τ/T), as PNG.
//!
//! - `filter`: the micro flow restricted to the meso level (the tree
//!   coarsened) and read at the particles with the meso model's kernel, which
//!   makes the samples' filtered slip and fluid fraction.
//!
//! The fit knows no flow solver; `filter` reads a tree, its velocity and spheres.

pub mod bins;
pub mod bootstrap;
pub mod correlation;
pub mod error;
pub mod filter;
pub mod fit;
pub mod histogram;
pub mod plots;
pub mod sample;
pub mod series;
pub mod sums;
pub mod table;

pub use bins::Bins;
pub use correlation::Correlation;
pub use error::Error;
pub use filter::FilterError;
pub use fit::{fit, BinFit, Fit, Params};
pub use sample::Sample;
pub use table::{Calibration, Header, Unresolved};
