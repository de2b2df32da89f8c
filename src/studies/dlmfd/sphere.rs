//! Fixed sphere in a uniform stream (docs/validation.md §1): the drag coefficient
//! C_D = F_x / (½ ρ U² π d²/4) against Clift, Grace & Weber (1978, Table 5.2):
//!
//!   Re ≤ 20:        C_D = 24/Re (1 + 0.1315 Re^(0.82 − 0.05 log10 Re))
//!   20 < Re ≤ 260:  C_D = 24/Re (1 + 0.1935 Re^0.6305)
//!   260 < Re ≤ 1500: log10 C_D = 1.6435 − 1.1242 w + 0.1558 w², w = log10 Re
//!
//! Two domains (`SphereBox`). `Gerris` is the deck's (`peers/gerris/sphere_re100.gfs`),
//! for the side-by-side bench: x ∈ [−4, 12], y, z ∈ [−4, 4] (two roots of side 8),
//! sphere of diameter 1 centred at (−1, 0, 0). Its sides 4 D away and its inlet 3 D
//! upstream confine the flow: a sphere's disturbance decays like 1/r at low Re, so the
//! drag there is not Clift's unbounded one. `Wide`, for the validation against Clift:
//! x ∈ [−8, 24], y, z ∈ [−8, 8] (4 × 2 × 2 roots), sphere at the origin, 8 D upstream
//! and to the sides (a quarter of the Gerris box's blockage). Both: inlet U = 1 at
//! x_lo, outflow at x_hi, free-slip sides, ν = 1/Re, the fluid
//! started at u = U. The mesh: level 3 (h = D) far away, the surface shell at the
//! level giving the asked cells per diameter, the wake followed by the wavelet
//! criterion, adapted every few steps. The run stops when the mean C_D over the
//! last time unit D/U differs from the mean over the unit before by less than
//! `steady` (relative), or at `t_end`, and reports that last mean (C_D jumps a
//! little at each adapt: a single sample once stopped a run early); for unsteady
//! flow (Re 300) C_D is the mean over the last `average` time units.
//!
//! Past Re ≈ 210 the wake breaks its axial symmetry (`wake.rs`): from Re 210 on,
//! the sphere spins briefly at the start (`Kick`) to seed the non-axisymmetric
//! mode, and the lift (mean C_L) and, when it oscillates, the Strouhal number are
//! reported; a steady run (Re 250) then also waits for the lift to settle.
//!
//! The setup is the case file `cases/dlmfd_sphere_reRE.toml` (wide box, built in
//! with `include_str!`), with `dlmfd.refine.cells_per_diameter` set to the asked
//! resolution and, for `Gerris`, the deck's roots, origin and sphere centre; Re
//! values without a file of their own (the drag curve's 10, 50, 200) take the
//! Re 20 file with ν = U D / Re. `t_end` is the file's `flow.end_time`.
//! `SphereRun::with_layer` sets `dlmfd.refine.boundary_layer_cells` too (the
//! surface from the boundary layer d Re^(-1/2), `dlmfd::BoundaryLayer`); for a
//! Re without a file of its own it sets ν = U D / Re before the mesh is built,
//! so that the layer is that of the asked Re.
//!
//! `run_checkpointed` writes checkpoints on a schedule and resumes from them
//! (`session`), the C_D and lift histories stored with them: a resumed run stops
//! at the same step with the same C_D, C_L and St bits as an uninterrupted one.

use super::record::{Histories, Recorded, Scalars};
use super::session::{Checkpointing, Session};
use super::wake::{mean_lift, strouhal, Kick};
use crate::setup::from_text;
use crate::studies::report::FromRecord;
use dlmfd::checkpoint::hex;
use dlmfd::DlmfdError;
use dlmfd::Setup;
use flow::Wall;
use math::Real;
use parallel::Comm;
use serde_json::json;
use std::f64::consts::PI;
use std::time::Instant;

/// Clift, Grace & Weber's standard drag curve (docs/validation.md §1).
pub fn clift(re: Real) -> Real {
    let w = re.log10();
    if re <= 20.0 {
        24.0 / re * (1.0 + 0.1315 * re.powf(0.82 - 0.05 * w))
    } else if re <= 260.0 {
        24.0 / re * (1.0 + 0.1935 * re.powf(0.6305))
    } else {
        10f64.powf(1.6435 - 1.1242 * w + 0.1558 * w * w)
    }
}

/// The box around the fixed sphere (see the file header).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum SphereBox {
    /// the Gerris deck's 16 × 8 × 8 D box, sphere 3 D from the inlet
    Gerris,
    /// 32 × 16 × 16 D, sphere 8 D from the inlet and the sides
    Wide,
}

impl SphereBox {
    /// (roots per axis, origin, sphere centre); roots have side 8 D.
    fn layout(self) -> ([u32; 3], [Real; 3], [Real; 3]) {
        match self {
            SphereBox::Gerris => ([2, 1, 1], [-4.0; 3], [-1.0, 0.0, 0.0]),
            SphereBox::Wide => ([4, 2, 2], [-8.0; 3], [0.0; 3]),
        }
    }
}

/// The case files of the fixed sphere: (Re, file name, text).
pub const CASE_FILES: [(Real, &str, &str); 5] = [
    (
        20.0,
        "cases/dlmfd_sphere_re20.toml",
        include_str!("../../../cases/dlmfd_sphere_re20.toml"),
    ),
    (
        100.0,
        "cases/dlmfd_sphere_re100.toml",
        include_str!("../../../cases/dlmfd_sphere_re100.toml"),
    ),
    (
        300.0,
        "cases/dlmfd_sphere_re300.toml",
        include_str!("../../../cases/dlmfd_sphere_re300.toml"),
    ),
    (
        500.0,
        "cases/dlmfd_sphere_re500.toml",
        include_str!("../../../cases/dlmfd_sphere_re500.toml"),
    ),
    (
        1000.0,
        "cases/dlmfd_sphere_re1000.toml",
        include_str!("../../../cases/dlmfd_sphere_re1000.toml"),
    ),
];

/// One fixed-sphere run.
#[derive(Clone)]
pub struct SphereRun {
    /// the case file's setup, at the asked resolution and box
    pub setup: Setup,
    pub domain: SphereBox,
    pub re: Real,
    pub cells_per_d: u32,
    /// cells across the boundary layer (`dlmfd.refine.boundary_layer_cells`; 0: off)
    pub boundary_layer_cells: u32,
    /// the stream U and the sphere diameter D of the setup
    pub u: Real,
    pub d: Real,
    pub t_end: Real,
    /// stop once t ≥ t_min and C_D moved less than this over one time unit
    pub steady: Real,
    pub t_min: Real,
    /// mean over this many final time units (0: the last value)
    pub average: Real,
    /// the wake's cells per D when capped below the surface's (0: not capped)
    pub wake_cells_per_d: u32,
    /// the start-up spin that breaks the wake's symmetry (Re ≥ 210)
    pub kick: Option<Kick>,
    /// a run started from another resolution's checkpoint (`--from`) first gets
    /// this many D/U to adjust to its mesh (10: a convective time over the near
    /// wake), then its own stop rule counted from its start t_s: the steady stop
    /// from t_s + adjust, or the unsteady mean over the `average` D/U after that
    pub adjust: Real,
}

impl SphereRun {
    /// The case file of `re` (see the file header) at `cells_per_d` in `domain`.
    pub fn new(re: Real, cells_per_d: u32, domain: SphereBox) -> Result<SphereRun, crate::Error> {
        SphereRun::with_layer(re, cells_per_d, 0, domain)
    }

    /// `new`, with `dlmfd.refine.boundary_layer_cells = layer` (0: off): the
    /// surface at `layer` cells across d Re^(-1/2) (`dlmfd::BoundaryLayer`),
    /// `cells_per_d` its floor and the wake's level.
    pub fn with_layer(
        re: Real,
        cells_per_d: u32,
        layer: u32,
        domain: SphereBox,
    ) -> Result<SphereRun, crate::Error> {
        if !(re > 0.0 && re <= 1500.0) {
            return Err(DlmfdError::Param {
                what: "Reynolds number",
                value: re,
                allowed: "(0, 1500] (the range of the Clift correlation)",
            }
            .into());
        }
        let own = CASE_FILES.iter().find(|c| c.0 == re);
        let (file_re, file, text) = own.copied().unwrap_or(CASE_FILES[0]);
        let (roots, origin, centre) = domain.layout();
        let setup = from_text(text, file, |case| {
            if let (Some(f), true) = (case.flow.as_mut(), layer > 0 && own.is_none()) {
                // the boundary layer of this Re: ν = U d / Re before the mesh is set
                f.nu *= file_re / re;
            }
            if let Some(d) = case.dlmfd.as_mut() {
                d.refine.cells_per_diameter = cells_per_d;
                d.refine.boundary_layer_cells = layer;
                if let Some(p) = d.particles.first_mut() {
                    p.centre = centre;
                }
            }
            case.domain.roots = roots;
            case.domain.origin = origin;
        })?;
        let u = match setup.bc.sides[0] {
            Wall::Inlet { velocity } => velocity[0],
            _ => 0.0,
        };
        let d = 2.0 * setup.particles.first().map_or(0.0, |p| p.radius);
        let mut setup = setup;
        if own.is_none() {
            setup.flow.nu = u * d / re;
        }
        if let Some(cells) = cv_cells_from_env()? {
            setup.params.control_volume_cells = cells;
        }
        // the file and the validation's name must describe the same flow
        let file_re = u * d / setup.flow.nu;
        if setup.particles.len() != 1 || !((file_re - re).abs() <= 1e-9 * re) {
            return Err(DlmfdError::Param {
                what: "U D / nu of the sphere case file (one sphere, an inlet at x_lo)",
                value: file_re,
                allowed: "the Reynolds number of the validation it serves",
            }
            .into());
        }
        Ok(SphereRun {
            t_end: setup.end_time,
            setup,
            domain,
            re,
            cells_per_d,
            boundary_layer_cells: layer,
            u,
            d,
            steady: 2e-4,
            t_min: 5.0,
            average: 0.0,
            wake_cells_per_d: 0,
            // Johnson & Patel's first bifurcation is at Re 210 (`wake.rs`)
            kick: (re >= 210.0).then_some(Kick {
                omega: 0.2,
                until: 2.0,
            }),
            adjust: 10.0,
        })
    }
}

/// What a run measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SphereResult {
    pub cd: Real,
    pub reference: Real,
    pub cells: usize,
    pub cells_max: usize,
    pub steps: u64,
    pub t: Real,
    pub wall_s: Real,
    pub us_per_cell_step: Real,
    pub uzawa_per_step: Real,
    pub dlmfd_share: Real,
    pub boundary_points: usize,
    /// cells of a uniform mesh at the surface cell size over the whole box
    pub uniform_cells: Real,
    /// (t, C_D) every step
    pub history: Vec<(Real, Real)>,
    /// (t, C_y, C_z) every step: the force across the stream
    pub lift: Vec<(Real, Real, Real)>,
    /// the mean C_L over the window C_D is taken on
    pub cl: Real,
    /// St = f D / U of the lift over that window, when it oscillates
    pub st: Option<Real>,
    /// the control volumes' margins (surface cells, `dlmfd::control_volume`)
    pub cv_cells: Vec<Real>,
    /// (t, then for each control volume its C_D and the same with the step's own
    /// momentum fluxes, `CvForce::force_fluxes`) every step
    pub history_cv: Vec<Vec<Real>>,
    /// the mean of each of those over the window C_D is taken on: per box,
    /// (quadrature's fluxes, the step's own)
    pub cd_cv: Vec<(Real, Real)>,
    /// the record it was reported from (None: run, or reported from its checkpoint)
    #[serde(skip)]
    pub from_record: Option<FromRecord>,
}

impl Recorded for SphereResult {
    const STUDY: &'static str = "sphere";

    fn write(&self, s: &mut Scalars, h: &mut Histories) {
        s.real("cd", self.cd);
        s.real("reference", self.reference);
        s.count("cells", self.cells as u64);
        s.count("cells_max", self.cells_max as u64);
        s.count("steps", self.steps);
        s.real("t", self.t);
        s.real("wall_s", self.wall_s);
        s.real("us_per_cell_step", self.us_per_cell_step);
        s.real("uzawa_per_step", self.uzawa_per_step);
        s.real("dlmfd_share", self.dlmfd_share);
        s.count("boundary_points", self.boundary_points as u64);
        s.real("uniform_cells", self.uniform_cells);
        s.real("cl", self.cl);
        s.real("st", self.st.unwrap_or(Real::NAN));
        let history: Vec<[Real; 2]> = self.history.iter().map(|&(t, c)| [t, c]).collect();
        let lift: Vec<[Real; 3]> = self.lift.iter().map(|&(t, y, z)| [t, y, z]).collect();
        h.put("history", ["t", "C_D"], &history);
        h.put("lift", ["t", "C_y", "C_z"], &lift);
        // the first box only (absent from the records made before the check)
        if let Some(&cells) = self.cv_cells.first() {
            s.real("cv_cells", cells);
            let cv: Vec<[Real; 3]> = self.history_cv.iter().map(|r| [r[0], r[1], r[2]]).collect();
            let columns = [
                "t",
                "C_D (control volume)",
                "C_D (control volume, own fluxes)",
            ];
            h.put("history_cv", columns, &cv);
        }
    }

    fn read(s: &Scalars, h: &Histories) -> Result<SphereResult, String> {
        let st = s.get_real("st")?;
        Ok(SphereResult {
            cd: s.get_real("cd")?,
            reference: s.get_real("reference")?,
            cells: s.get_count("cells")? as usize,
            cells_max: s.get_count("cells_max")? as usize,
            steps: s.get_count("steps")?,
            t: s.get_real("t")?,
            wall_s: s.get_real("wall_s")?,
            us_per_cell_step: s.get_real("us_per_cell_step")?,
            uzawa_per_step: s.get_real("uzawa_per_step")?,
            dlmfd_share: s.get_real("dlmfd_share")?,
            boundary_points: s.get_count("boundary_points")? as usize,
            uniform_cells: s.get_real("uniform_cells")?,
            history: h
                .get::<2>("history")?
                .into_iter()
                .map(|[t, c]| (t, c))
                .collect(),
            lift: h
                .get::<3>("lift")?
                .into_iter()
                .map(|[t, y, z]| (t, y, z))
                .collect(),
            cl: s.get_real("cl")?,
            st: (!st.is_nan()).then_some(st),
            // a record made before the control-volume check has none
            cv_cells: s.get_real("cv_cells").map_or(Vec::new(), |c| vec![c]),
            history_cv: h.get::<3>("history_cv").map_or(Vec::new(), |rows| {
                rows.into_iter().map(|r| r.to_vec()).collect()
            }),
            cd_cv: Vec::new(),
            from_record: None,
        })
    }
}

/// Run the fixed sphere; C_D from the multiplier force (seed eq. 18).
pub fn run(comm: &Comm, case: &SphereRun) -> Result<SphereResult, crate::Error> {
    run_checkpointed(comm, case, None, "")
}

impl SphereRun {
    /// C_D, C_L and St of the histories up to `t`: the means over the averaging
    /// window (an unsteady run's) or the last D/U, St only in an unsteady run (a
    /// steady one's adapt jumps are noise).
    pub fn figures(
        &self,
        history: &[(Real, Real)],
        lift: &[(Real, Real, Real)],
        t: Real,
    ) -> (Real, Real, Option<Real>) {
        let window = if self.average > 0.0 {
            self.average
        } else {
            1.0
        };
        let t_from = t - window;
        let cd =
            window_mean(history, t_from, t).unwrap_or(history.last().map_or(Real::NAN, |h| h.1));
        let cl = mean_lift(lift, t_from, t).map_or(0.0, |m| m[0].hypot(m[1]));
        let st = (self.average > 0.0)
            .then(|| strouhal(lift, t_from, t).map(|f| f * self.d / self.u))
            .flatten();
        (cd, cl, st)
    }

    /// The mean control-volume C_D of each box over the window of `figures`,
    /// with the quadrature's fluxes and with the step's own (NaN where the
    /// history does not reach back over it).
    pub fn cv_figures(&self, history_cv: &[Vec<Real>], boxes: usize, t: Real) -> Vec<(Real, Real)> {
        let window = if self.average > 0.0 {
            self.average
        } else {
            1.0
        };
        let mean = |col: usize| {
            let h: Vec<(Real, Real)> = history_cv
                .iter()
                .filter(|r| r.len() > col)
                .map(|r| (r[0], r[col]))
                .collect();
            window_mean(&h, t - window, t).unwrap_or(Real::NAN)
        };
        (0..boxes)
            .map(|b| (mean(1 + 2 * b), mean(2 + 2 * b)))
            .collect()
    }

    /// What a checkpoint of this run must match (`session`).
    pub fn describe(&self) -> String {
        let d = format!(
            "{}, {} cells/D, t_end {}, t_min {}, steady {}, average {}, kick {:?}",
            self.flow_key(),
            self.cells_per_d,
            self.t_end,
            self.t_min,
            self.steady,
            self.average,
            self.kick
        );
        let d = match self.wake_cells_per_d {
            0 => d,
            m => format!("{d}, wake {m} cells/D"),
        };
        let d = match self.boundary_layer_cells {
            0 => d,
            n => format!("{d}, boundary layer {n} cells"),
        };
        // absent when off, so the records of runs before the option still match
        if self.setup.params.rigid_faces {
            format!("{d}, rigid faces")
        } else {
            d
        }
    }

    /// Let the wavelet criterion refine the wake only to `cells` per D, a power
    /// of two below the surface's `cells_per_d` (the surface shell and its grading
    /// keep their levels): at 32–64 cells/D most cells would otherwise be wake
    /// cells at the surface level (Re 300, 32 cells/D: 62 % of 408k).
    pub fn cap_wake(&mut self, cells: u32) -> Result<(), crate::Error> {
        if self.boundary_layer_cells > 0 {
            return Err(DlmfdError::Param {
                what: "wake cells per diameter (-wakeM) with a boundary-layer surface (-blN)",
                value: cells as Real,
                allowed: "none: the boundary-layer rule keeps the wake at the cells per diameter",
            }
            .into());
        }
        if !(cells.is_power_of_two() && cells < self.cells_per_d) {
            return Err(DlmfdError::Param {
                what: "wake cells per diameter (-wakeM)",
                value: cells as Real,
                allowed: "a power of two below the surface's cells per diameter",
            }
            .into());
        }
        self.setup.adapt.cap_wavelet(self.cells_per_d / cells);
        self.wake_cells_per_d = cells;
        Ok(())
    }
}

impl SphereRun {
    /// The flow, whatever the resolution and stop rule (`Session::start_from`).
    pub fn flow_key(&self) -> String {
        format!("fixed sphere Re {} in the {:?} box", self.re, self.domain)
    }
}

/// `run`, with its checkpoints in `plan`'s folder as `STEM.dlmfd.ckpt.h5`
/// (`session`: written on its schedule, resumed from when present). The C_D
/// history, which the steady stop and the mean read, is stored with it.
pub fn run_checkpointed(
    comm: &Comm,
    case: &SphereRun,
    plan: Option<&Checkpointing>,
    stem: &str,
) -> Result<SphereResult, crate::Error> {
    let t0 = Instant::now();
    let s = &case.setup;
    let (d, u0) = (case.d, case.u);
    let (domain, refine, adapt) = (&s.domain, &s.refine, &s.adapt);
    let from = plan.and_then(|p| p.from.as_ref());
    let describe = match from {
        Some(f) => format!(
            "{}, adjust {}, from {}",
            case.describe(),
            case.adjust,
            f.display()
        ),
        None => case.describe(),
    };
    let mut session = Session::new(plan, stem, describe);
    // a finished run whose checkpoint is gone: its record (`record.rs`)
    if let Some((mut r, from)) = session.recorded::<SphereResult>(comm)? {
        // the figures from the recorded histories, as from a finished checkpoint
        (r.cd, r.cl, r.st) = case.figures(&r.history, &r.lift, r.t);
        r.cd_cv = case.cv_figures(&r.history_cv, r.cv_cells.len(), r.t);
        r.from_record = Some(from);
        return Ok(r);
    }
    // the start time and step (not 0 when started from another resolution)
    let (mut t_start, mut step0) = (0.0, 0u64);
    let norm = 0.5 * u0 * u0 * PI * d * d / 4.0 * s.params.rho_f;
    let mut history: Vec<(Real, Real)> = Vec::new();
    let mut lift: Vec<(Real, Real, Real)> = Vec::new();
    let cv_cells = s.params.control_volume_cells.clone();
    let mut history_cv: Vec<Vec<Real>> = Vec::new();
    let mut boundary_points = 0;
    let (mut step_wall, mut wall_before, mut finished) = (0.0, 0.0, false);
    let (mut flow, mut dl, mut cell_steps, mut cells_max) = match session.resume(comm, s)? {
        Some(r) => {
            let v = &r.driver;
            let h = session.driver_words::<2>(v, "history")?;
            history = h.into_iter().map(|[t, c]| (t, c)).collect();
            let l = session.driver_words::<3>(v, "lift")?;
            lift = l.into_iter().map(|[t, y, z]| (t, y, z)).collect();
            // absent from the checkpoints made before the control-volume check,
            // or of other boxes: then from this step on
            let width = 2 * cv_cells.len() + 1;
            history_cv = v["history_cv"]
                .as_str()
                .and_then(dlmfd::checkpoint::unhex)
                .filter(|w| v["cv_width"].as_u64() == Some(width as u64) && w.len() % width == 0)
                .map_or(Vec::new(), |w| {
                    w.chunks(width).map(<[Real]>::to_vec).collect()
                });
            let [[cs, sw, wb]] = session.driver_words(v, "figures")?[..] else {
                return Err(session.corrupt("figures").into());
            };
            (step_wall, wall_before) = (sw, wb);
            if from.is_some() {
                let [[ts, s0]] = session.driver_words(v, "start")?[..] else {
                    return Err(session.corrupt("start").into());
                };
                (t_start, step0) = (ts, s0 as u64);
            }
            boundary_points = v["boundary_points"].as_u64().unwrap_or(0) as usize;
            finished = v["finished"].as_bool() == Some(true);
            let cm = v["cells_max"].as_u64().unwrap_or(0) as usize;
            (r.flow, r.dl, cs, cm)
        }
        None => match session.start_from(comm, s, &case.flow_key())? {
            Some(r) => {
                let (mut flow, mut dl) = (r.flow, r.dl);
                (t_start, step0) = (flow.t, dl.steps);
                // this run's own counters
                (dl.uzawa_iterations, dl.dlmfd_s, dl.flow_s) = (0, 0.0, 0.0);
                dl.adapt(comm, &mut flow, adapt, refine)?;
                let n = flow.tree.len();
                (flow, dl, 0.0, n)
            }
            None => {
                let (flow, dl) = s.start(comm)?;
                let n = flow.tree.len();
                (flow, dl, 0.0, n)
            }
        },
    };
    // the stop rule, counted from the start of a run from another resolution
    let (t_end, t_min) = match from {
        None => (case.t_end, case.t_min),
        Some(_) if case.average > 0.0 => {
            let t = t_start + case.adjust + case.average;
            (t, t)
        }
        Some(_) => (t_start + case.t_end - case.t_min, t_start + case.adjust),
    };
    let figures = |history: &[(Real, Real)],
                   lift: &[(Real, Real, Real)],
                   history_cv: &[Vec<Real>],
                   cell_steps: Real,
                   step_wall: Real,
                   cells_max: usize,
                   boundary_points: usize| {
        let flat: Vec<Real> = history.iter().flat_map(|&(t, c)| [t, c]).collect();
        let lift: Vec<Real> = lift.iter().flat_map(|&(t, y, z)| [t, y, z]).collect();
        let cv: Vec<Real> = history_cv.iter().flatten().copied().collect();
        json!({
            "history": hex(&flat),
            "lift": hex(&lift),
            "history_cv": hex(&cv),
            "cv_width": 2 * cv_cells.len() + 1,
            "figures": hex(&[cell_steps, step_wall, wall_before + t0.elapsed().as_secs_f64()]),
            "cells_max": cells_max,
            "boundary_points": boundary_points,
            "start": hex(&[t_start, step0 as Real]),
        })
    };
    loop {
        if finished {
            // a finished run's checkpoint: report it
            break;
        }
        if s.adapt_every > 0 && dl.steps > 0 && dl.steps % s.adapt_every == 0 {
            dl.adapt(comm, &mut flow, adapt, refine)?;
        }
        if let Some(k) = case.kick {
            // spin while t < until, then hold still (`wake.rs`)
            let w = if flow.t < k.until {
                k.omega * u0 / d
            } else {
                0.0
            };
            dl.particles[0].omega = [0.0, 0.0, w];
        }
        let ts = Instant::now();
        let st = dl.step(comm, &mut flow)?;
        step_wall += ts.elapsed().as_secs_f64();
        cell_steps += flow.tree.len() as Real;
        cells_max = cells_max.max(flow.tree.len());
        boundary_points = st.boundary_points;
        let rec = dl.series.last().expect("one record per step");
        let f = rec.force;
        history.push((flow.t, f[0] / norm));
        lift.push((flow.t, f[1] / norm, f[2] / norm));
        let mut row = vec![flow.t];
        row.extend(
            rec.control_volume
                .iter()
                .flat_map(|c| [c.force[0] / norm, c.force_fluxes[0] / norm]),
        );
        row.resize(2 * cv_cells.len() + 1, Real::NAN);
        history_cv.push(row);
        if std::env::var_os("OCTOGRAIN_PROGRESS").is_some() && comm.is_root() && dl.steps % 10 == 0
        {
            eprintln!(
                "step {} t {:.3} dt {:.4} C_D {:.5} C_y {:.5} C_z {:.5} cells {} uzawa {} res {:.2e} pts {} int {} flow {:.3}s dlm {:.4}s mg {}/{}/{}",
                dl.steps, flow.t, st.flow.dt, f[0] / norm, f[1] / norm, f[2] / norm, flow.tree.len(), st.uzawa.iterations,
                st.uzawa.residual_final, st.boundary_points, st.interior_points, st.flow_s, st.dlmfd_s,
                st.flow.mac_cycles, st.flow.viscous_cycles, st.flow.projection_cycles
            );
        }
        if flow.t >= t_end {
            break;
        }
        if flow.t >= t_min && case.average == 0.0 {
            // the mean over the last time unit against the one before it
            let (now, before) = (
                window_mean(&history, flow.t - 1.0, flow.t),
                window_mean(&history, flow.t - 2.0, flow.t - 1.0),
            );
            // with a kick, the lift must have settled too (its magnitude, against C_D)
            let lift_change = match case.kick {
                None => Some(0.0),
                Some(_) => match (
                    mean_lift(&lift, flow.t - 1.0, flow.t),
                    mean_lift(&lift, flow.t - 2.0, flow.t - 1.0),
                ) {
                    (Some(a), Some(b)) => Some(a[0].hypot(a[1]) - b[0].hypot(b[1])),
                    _ => None,
                },
            };
            if let (Some(now), Some(before), Some(dl_)) = (now, before, lift_change) {
                if ((now - before) / now).abs() < case.steady && (dl_ / now).abs() < case.steady {
                    break;
                }
            }
        }
        session.after_step(comm, &flow, &dl, || {
            figures(
                &history,
                &lift,
                &history_cv,
                cell_steps,
                step_wall,
                cells_max,
                boundary_points,
            )
        })?;
    }
    if !finished {
        let f = figures(
            &history,
            &lift,
            &history_cv,
            cell_steps,
            step_wall,
            cells_max,
            boundary_points,
        );
        session.finish(comm, &flow, &dl, f)?;
    }
    let (cd, cl, st) = case.figures(&history, &lift, flow.t);
    let cd_cv = case.cv_figures(&history_cv, cv_cells.len(), flow.t);
    let result = SphereResult {
        cd,
        reference: clift(case.re),
        cells: flow.tree.len(),
        cells_max,
        steps: dl.steps - step0,
        t: flow.t,
        // a finished checkpoint's wall time is the run's, not this reading of it
        wall_s: wall_before
            + if finished {
                0.0
            } else {
                t0.elapsed().as_secs_f64()
            },
        us_per_cell_step: 1e6 * step_wall / cell_steps,
        uzawa_per_step: dl.uzawa_iterations as Real / (dl.steps - step0).max(1) as Real,
        dlmfd_share: dl.dlmfd_s / (dl.dlmfd_s + dl.flow_s),
        boundary_points,
        uniform_cells: domain.volume() / domain.cell_size(refine.max_level).powi(3),
        history,
        lift,
        cl,
        st,
        cv_cells,
        history_cv,
        cd_cv,
        from_record: None,
    };
    // written when the run finishes, or when a finished checkpoint has none yet
    if plan.is_some() && (!finished || !session.record_path().is_file()) {
        session.save_record(comm, &result)?;
    }
    Ok(result)
}

/// `OCTOGRAIN_CV_CELLS=2,3,5`: the control volumes' margins (surface cells) of a
/// fixed-sphere run in place of the default's, to see the estimate converge in
/// the box size (a diagnostic: the flow is the same bits whatever they are).
fn cv_cells_from_env() -> Result<Option<Vec<Real>>, crate::Error> {
    let Ok(text) = std::env::var("OCTOGRAIN_CV_CELLS") else {
        return Ok(None);
    };
    let cells: Option<Vec<Real>> = text
        .split(',')
        .map(|c| {
            c.trim()
                .parse::<Real>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
        })
        .collect();
    cells.map(Some).ok_or_else(|| {
        DlmfdError::Param {
            what: "OCTOGRAIN_CV_CELLS (control-volume margins, surface cells)",
            value: Real::NAN,
            allowed: "comma-separated numbers > 0, e.g. 2,3,5",
        }
        .into()
    })
}

/// The time mean of the samples (t, C_D) over (t0, t1], each weighted by its step
/// (C_D jumps at each adapt, so a single sample is a poor steady value); None when
/// the history does not reach back to t0.
fn window_mean(history: &[(Real, Real)], t0: Real, t1: Real) -> Option<Real> {
    if history.first().is_none_or(|h| h.0 > t0) {
        return None;
    }
    let (mut sum, mut span) = (0.0, 0.0);
    for w in history.windows(2) {
        let ((ta, _), (tb, cd)) = (w[0], w[1]);
        if tb > t0 && tb <= t1 {
            sum += cd * (tb - ta);
            span += tb - ta;
        }
    }
    (span > 0.0).then(|| sum / span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_mean_weights_each_sample_by_its_step() {
        // reference: exact (a step mean of a piecewise-constant signal)
        let h = [(0.0, 9.0), (0.5, 1.0), (1.0, 3.0), (2.0, 5.0)];
        assert_eq!(
            window_mean(&h, 0.0, 1.0),
            Some((1.0 * 0.5 + 3.0 * 0.5) / 1.0)
        );
        assert_eq!(window_mean(&h, 1.0, 2.0), Some(5.0));
        assert_eq!(window_mean(&h, -1.0, 1.0), None);
    }

    #[test]
    fn clift_matches_the_table() {
        // reference: docs/validation.md §1, the [D] column computed from the formulas
        for (re, cd) in [
            (20.0, 2.715),
            (100.0, 1.087),
            (300.0, 0.653),
            (1000.0, 0.471),
        ] {
            assert!((clift(re) - cd).abs() < 1.5e-3, "Re {re}: {}", clift(re));
        }
    }
}
