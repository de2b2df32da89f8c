//! One filtered sample of the micro side: the drag of particle `particle` of
//! particle-resolved run `run` at output `step`, filtered onto the meso grid as
//! Esteghamatian, Rahmani & Wachs 2017 (§3) do, beside the deterministic
//! closure's value at the same filtered (Re, ε). Both drag coefficients use the
//! normalisation of `twel::closure` (F̂ = F_d / (3π μ d ε|w|)); only their ratio
//! and difference enter the fit, so any common normalisation works.

use crate::error::Error;
use math::Real;

/// One filtered sample: particle `particle` of micro run `run` at `step` (time `t`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sample {
    pub run: u32,
    pub particle: u32,
    pub step: u64,
    pub t: Real,
    /// filtered particle Reynolds number, ρ ε |w| d / μ
    pub re: Real,
    /// filtered fluid fraction at the particle
    pub eps: Real,
    /// the deterministic closure's drag coefficient at (re, eps)
    pub c_bar: Real,
    /// the resolved drag coefficient, same normalisation
    pub c_d: Real,
}

impl Sample {
    /// The order every sum runs in: by run, particle, step.
    pub fn key(&self) -> (u32, u32, u64) {
        (self.run, self.particle, self.step)
    }

    /// Refuse a sample no fit can use; `index` is its place in the caller's slice.
    pub fn check(&self, index: usize) -> Result<(), Error> {
        let fail = |key, value, allowed| {
            Err(Error::Sample {
                index,
                run: self.run,
                particle: self.particle,
                step: self.step,
                key,
                value,
                allowed,
            })
        };
        if !self.t.is_finite() {
            return fail("t", self.t, "must be finite");
        }
        // NaN (Re, ε) would be "outside every bin"; a NaN is a bug upstream, not a bin
        if !self.re.is_finite() {
            return fail("re", self.re, "must be finite");
        }
        if !self.eps.is_finite() {
            return fail("eps", self.eps, "must be finite");
        }
        if !(self.c_bar > 0.0 && self.c_bar.is_finite()) {
            return fail("c_bar", self.c_bar, "must be finite and > 0");
        }
        if !self.c_d.is_finite() {
            return fail("c_d", self.c_d, "must be finite");
        }
        Ok(())
    }
}
