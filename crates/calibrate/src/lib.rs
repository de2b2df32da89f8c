//! The calibration of the meso model's stochastic drag (Esteghamatian, Rahmani &
//! Wachs 2017, §3, Fig. 4) from particle-resolved runs: the resolved fields
//! filtered onto the meso grid, which is the micro tree coarsened (`filter`).

pub mod filter;

pub use filter::FilterError;
