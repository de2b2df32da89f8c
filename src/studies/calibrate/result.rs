//! What a finished array of a calibration gives, and its record
//! (`studies::dlmfd::record`): the array's figures, each sphere at the end
//! (centre, resolved force, ε_p, u_p), a free array's samples, and the
//! superficial velocity's history.

use crate::studies::dlmfd::record::{Histories, Recorded, Scalars};
use crate::studies::report::FromRecord;
use math::Real;

/// The columns of a free run's samples.
pub const SAMPLED: [&str; 13] = [
    "step", "t", "sphere", "fx", "fy", "fz", "eps", "ux", "uy", "uz", "vx", "vy", "vz",
];

/// What one finished array gives.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ArrayResult {
    pub n: u64,
    pub solid_fraction: Real,
    pub body_force: Real,
    pub superficial_velocity: Real,
    /// reached the steady test (1) or stopped at flow.end_time (0)
    pub steady: u64,
    pub cells: u64,
    pub steps: u64,
    pub t: Real,
    pub wall_s: Real,
    /// per sphere: centre, resolved force, ε_p, u_p (fixed: at the last step)
    pub spheres: Vec<[Real; 10]>,
    /// free: per sample and sphere: step, t, sphere, resolved force, ε_p, u_p, U_p
    pub sampled: Vec<[Real; 13]>,
    /// (t, U) every step
    pub history: Vec<(Real, Real)>,
    #[serde(skip)]
    pub from_record: Option<FromRecord>,
}

impl Recorded for ArrayResult {
    const STUDY: &'static str = "calibrate-array";

    fn write(&self, s: &mut Scalars, h: &mut Histories) {
        s.count("n", self.n);
        s.real("solid_fraction", self.solid_fraction);
        s.real("body_force", self.body_force);
        s.real("superficial_velocity", self.superficial_velocity);
        s.count("steady", self.steady);
        s.count("cells", self.cells);
        s.count("steps", self.steps);
        s.real("t", self.t);
        s.real("wall_s", self.wall_s);
        h.put(
            "spheres",
            ["x", "y", "z", "fx", "fy", "fz", "eps", "ux", "uy", "uz"],
            &self.spheres,
        );
        let history: Vec<[Real; 2]> = self.history.iter().map(|&(t, u)| [t, u]).collect();
        h.put("history", ["t", "U"], &history);
        if !self.sampled.is_empty() {
            h.put("sampled", SAMPLED, &self.sampled);
        }
    }

    fn read(s: &Scalars, h: &Histories) -> Result<ArrayResult, String> {
        Ok(ArrayResult {
            n: s.get_count("n")?,
            solid_fraction: s.get_real("solid_fraction")?,
            body_force: s.get_real("body_force")?,
            superficial_velocity: s.get_real("superficial_velocity")?,
            steady: s.get_count("steady")?,
            cells: s.get_count("cells")?,
            steps: s.get_count("steps")?,
            t: s.get_real("t")?,
            wall_s: s.get_real("wall_s")?,
            spheres: h.get::<10>("spheres")?,
            // a fixed array's record has none
            sampled: h.get::<13>("sampled").unwrap_or_default(),
            history: h
                .get::<2>("history")?
                .into_iter()
                .map(|[t, u]| (t, u))
                .collect(),
            from_record: None,
        })
    }
}
