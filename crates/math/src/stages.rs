//! Named, timed stages of a step; printed at the end of a run and in `--json`.

use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug, Default, Serialize)]
pub struct Stages {
    pub names: Vec<&'static str>,
    pub seconds: Vec<f64>,
}

impl Stages {
    /// Run `f` as stage `name`, adding its wall time.
    pub fn time<T>(&mut self, name: &'static str, f: impl FnOnce() -> T) -> T {
        let t0 = Instant::now();
        let out = f();
        let dt = t0.elapsed().as_secs_f64();
        match self.names.iter().position(|n| *n == name) {
            Some(i) => self.seconds[i] += dt,
            None => {
                self.names.push(name);
                self.seconds.push(dt);
            }
        }
        out
    }

    /// The seconds of stage `name` so far (0 if it never ran).
    pub fn seconds_of(&self, name: &str) -> f64 {
        self.names
            .iter()
            .position(|n| *n == name)
            .map_or(0.0, |i| self.seconds[i])
    }

    /// The seconds of every stage.
    pub fn total(&self) -> f64 {
        self.seconds.iter().sum()
    }
}

impl std::fmt::Display for Stages {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let total: f64 = self.seconds.iter().sum();
        for (n, s) in self.names.iter().zip(&self.seconds) {
            writeln!(
                f,
                "  {:<12} {:>9.3} s  {:>5.1} %",
                n,
                s,
                100.0 * s / total.max(1e-300)
            )?;
        }
        Ok(())
    }
}
