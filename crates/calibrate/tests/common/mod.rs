//! Synthetic samples for the tests: Ornstein–Uhlenbeck series from the meso
//! model's own generator (`twel::stochastic::Fluctuation`, exact over a step,
//! Gillespie 1996), and series of constant C′ (fixed particles in steady flow).

#![allow(dead_code)]

use octograin_calibrate::Sample;
use twel::stochastic::{noise, Fluctuation, Params};

/// One bin's worth of OU series: `series` particles of run `run`, `len` samples
/// each, Δt apart, at (re, eps), c̄ = 1 and c_d = m + C′.
pub struct Ou {
    pub run: u32,
    pub re: f64,
    pub eps: f64,
    pub m: f64,
    pub sigma: f64,
    pub t: f64,
    pub dt: f64,
    pub series: u32,
    pub len: u64,
}

impl Ou {
    pub fn samples(&self, seed: u64) -> Vec<Sample> {
        let f = Fluctuation { seed };
        let p = Params {
            sigma: self.sigma,
            t: self.t,
            clamped: false,
            empty: None,
        };
        let mut out = Vec::new();
        for particle in 0..self.series {
            let id = (self.run as u64) << 32 | particle as u64;
            let mut c = f.start(id, 0, self.sigma);
            for step in 0..self.len {
                if step > 0 {
                    c = f.advance(c, &p, self.dt, id, step);
                }
                out.push(Sample {
                    run: self.run,
                    particle,
                    step,
                    t: step as f64 * self.dt,
                    re: self.re,
                    eps: self.eps,
                    c_bar: 1.0,
                    c_d: self.m + c,
                });
            }
        }
        out
    }
}

/// `series` fixed particles of run `run`: C′ drawn once per particle (σ ξ),
/// constant over the `len` samples.
pub fn constant(run: u32, series: u32, len: u64, dt: f64, re: f64, eps: f64) -> Vec<Sample> {
    let mut out = Vec::new();
    for particle in 0..series {
        let c = 0.1 * noise::standard_normal(11, particle as u64, 0);
        for step in 0..len {
            out.push(Sample {
                run,
                particle,
                step,
                t: step as f64 * dt,
                re,
                eps,
                c_bar: 2.0,
                c_d: 2.0 * 1.05 + c,
            });
        }
    }
    out
}
