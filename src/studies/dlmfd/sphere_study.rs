//! The fixed-sphere validations (`sphere-reRE…`, `sphere-drag-curve`; see
//! `super` for the names and the plan): the name parsed (`SphereStudy`), each
//! resolution's run set up as the study runs it (`SphereStudy::case`), run or
//! reported from its checkpoint or record (`sphere::run_checkpointed`), and its
//! figures (`run_figures`, `extrapolated`).

use super::figures::{extrapolated, figure, output_error, reported, Point};
use super::record;
use super::session::{self, Checkpointing};
use super::sphere::{self, run_checkpointed as run_sphere, SphereBox, SphereResult, SphereRun};
use crate::studies::report::{Figure, Report};
use dlmfd::DlmfdError;
use math::Real;
use parallel::Comm;
use std::io::Write;
use std::path::Path;

const ST_SOURCE: &str = "docs/validation.md §1: St at Re 300, Johnson & Patel 1999";

/// A fixed-sphere validation name: `sphere-reRE` (the convergence study),
/// `sphere-reRE-N` (one run at N cells/D in the Gerris box, for the side-by-side
/// bench) or `sphere-reRE-wide-N` (one run of the study), `-wakeM` after N, any
/// of them ending in `-faces`.
#[derive(Clone, Debug)]
pub struct SphereStudy {
    pub name: String,
    /// the name without `-faces`
    pub base: String,
    /// the MAC faces inside the sphere held rigid (`DlmfdParams::rigid_faces`),
    /// its runs' files and records their own
    pub faces: bool,
    pub re: Real,
    /// one resolution only (cells/D), or the study's
    pub single: Option<u32>,
    /// the study's wide box, or the Gerris deck's
    pub wide: bool,
    /// the wake cap of a one-resolution name (0: none)
    pub wake: u32,
    /// `-blK` after N: K cells across the boundary layer, N the floor (0: off)
    pub layer: u32,
    pub quick: bool,
}

fn bad_name() -> DlmfdError {
    DlmfdError::Param {
        what: "validation case",
        value: Real::NAN,
        allowed: "sphere-re20, sphere-re100, sphere-re250, sphere-re300, sphere-re500, sphere-re1000, or one resolution as sphere-reRE-N (Gerris box) or sphere-reRE-wide-N (the study's box), N cells per diameter, optionally -wakeM (the wake at M cells per diameter) or -blK (K cells across the boundary layer d Re^-1/2, N the floor); sphere-re200-wide-N one run at the drag curve's Re 200; any of these may end in -faces (the MAC faces inside the sphere held rigid)",
    }
}

impl SphereStudy {
    /// The study a name asks for (`quick`: the `--quick` variant).
    pub fn parse(name: &str, quick: bool) -> Result<SphereStudy, crate::Error> {
        let bad = bad_name;
        let (base, faces) = match name.strip_suffix("-faces") {
            Some(b) => (b, true),
            None => (name, false),
        };
        let rest = base.strip_prefix("sphere-re").ok_or_else(bad)?;
        // `-blK` last (one resolution only, no wake cap: the rule sets the wake)
        let (rest, layer) = match rest.rsplit_once("-bl") {
            Some((r, k)) => match k.parse::<u32>() {
                Ok(k) if k > 0 && !r.contains("-wake") && r.contains('-') => (r, k),
                _ => return Err(bad().into()),
            },
            None => (rest, 0),
        };
        // the study runs in the wide box (Clift is unbounded flow), `-N` in the
        // Gerris deck's box (the side-by-side), `-wide-N` one resolution of the
        // study and `-wakeM` after N caps the wake at M cells/D (`SphereRun::cap_wake`)
        let resolution = |s: &str| -> Result<(u32, u32), crate::Error> {
            let (n, m) = match s.split_once("-wake") {
                Some((n, m)) => (n, m.parse::<u32>().map_err(|_| bad())?),
                None => (s, 0),
            };
            Ok((n.parse::<u32>().map_err(|_| bad())?, m))
        };
        let (re_s, single, wide, wake) = match rest.split_once('-') {
            Some((a, b)) => match b.strip_prefix("wide-") {
                Some(n) => (a, Some(resolution(n)?.0), true, resolution(n)?.1),
                None => (a, Some(resolution(b)?.0), false, resolution(b)?.1),
            },
            None => (rest, None, !quick, 0),
        };
        let re: Real = match re_s {
            "20" => 20.0,
            "100" => 100.0,
            "250" => 250.0,
            "300" => 300.0,
            "500" => 500.0,
            "1000" => 1000.0,
            // the drag curve's Re 200 (the Re 20 file, ν = U D / 200), one
            // run only (`sphere-re200-wide-32`, `-wide-16-bl2`)
            "200" if single.is_some() => 200.0,
            _ => return Err(bad().into()),
        };
        Ok(SphereStudy {
            name: name.into(),
            base: base.into(),
            faces,
            re,
            single,
            wide,
            wake,
            layer,
            quick,
        })
    }

    /// The resolutions run (cells/D, coarse to fine) and the C_D gate of the
    /// finest.
    pub fn plan(&self) -> (Vec<u32>, Real) {
        let (resolutions, gate): (Vec<u32>, Real) = match (self.single, self.quick) {
            (Some(n), _) => (vec![n], if n >= 32 { 0.02 } else { 0.03 }),
            (None, true) => (vec![4, 8], 0.10),
            // the unsteady studies' boundary layers (δ ≈ D/√Re, 0.03–0.06 D) need
            // 64 cells/D: Re 300 is +15.5 % at 16 and +4.5 % at 32
            (None, false) if self.re >= 300.0 => (vec![8, 16, 32, 64], 0.02),
            (None, false) => (vec![8, 16, 32], 0.02),
        };
        // the high-Re gate: 5 % of the [~] values (docs/validation.md §1)
        let gate = if self.re >= 500.0 {
            gate.max(0.05)
        } else {
            gate
        };
        // Re 250: the lift is the figure; C_D is reported against Clift
        let gate = if self.re == 250.0 {
            Real::INFINITY
        } else {
            gate
        };
        (resolutions, gate)
    }

    /// The wake cap at resolution n: the name's, or the study's.
    pub fn wake_of(&self, n: u32) -> u32 {
        match self.single {
            Some(_) => self.wake,
            None if !self.quick => study_wake(self.re, n),
            None => 0,
        }
    }

    /// The stem of the run at n cells/D: a study's run keeps the checkpoint of its
    /// one-resolution name (`sphere-re300-wide-32-wake16`), so the two share it and
    /// a study can be assembled from runs made one at a time; one file per run:
    /// the name, the resolution, quick or not.
    pub fn file_of(&self, n: u32) -> String {
        let name = match self.single {
            Some(_) => self.name.clone(),
            None => {
                let one = one_resolution_name(&self.base, self.wide, n, self.wake_of(n));
                if self.faces {
                    format!("{one}-faces")
                } else {
                    one
                }
            }
        };
        format!("{name}{}", if self.quick { "-quick" } else { "" })
    }

    /// The run at n cells/D, as the study runs it.
    pub fn case(&self, n: u32) -> Result<SphereRun, crate::Error> {
        let (re, quick) = (self.re, self.quick);
        let sphere_box = if self.wide {
            SphereBox::Wide
        } else {
            SphereBox::Gerris
        };
        let mut case = SphereRun::with_layer(re, n, self.layer, sphere_box)?;
        if self.wake_of(n) > 0 {
            case.cap_wake(self.wake_of(n))?;
        }
        case.setup.params.rigid_faces = self.faces;
        if quick {
            case.t_end = 6.0;
            case.t_min = 3.0;
            case.steady = 2e-3;
        }
        if re == 250.0 {
            // steady but oblique: the lift grows from the kick for tens of D/U
            // before it settles (`wake.rs`)
            case.t_end = if quick { 10.0 } else { 200.0 };
            case.t_min = if quick { 3.0 } else { 40.0 };
        }
        if re >= 300.0 {
            // the files of the unsteady cases run to 120 D/U
            if quick {
                case.t_end = 10.0;
            }
            case.t_min = case.t_end;
            case.average = if quick { 2.0 } else { 40.0 };
        }
        Ok(case)
    }

    /// The plan of the run at resolution index i: the long studies (Re ≥ 250,
    /// 120–200 D/U from rest) chain their resolutions when checkpointed, each
    /// finer run starting from the coarser one's final checkpoint (`--from`), so
    /// that only the first pays for the start-up.
    fn chained(
        &self,
        ck: Option<&Checkpointing>,
        resolutions: &[u32],
        i: usize,
    ) -> Option<Checkpointing> {
        let coarser = (self.single.is_none() && self.re >= 250.0 && i > 0)
            .then(|| self.file_of(resolutions[i - 1]));
        chain(ck, coarser.as_deref())
    }
}

/// `sphere-reRE…`: each resolution of the study run (or reported from its
/// checkpoint or record), its figures, and the convergence figures of the series.
pub fn validate(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&Path>,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    let study = SphereStudy::parse(name, quick)?;
    let re = study.re;
    let (resolutions, gate) = study.plan();
    let (reference, source) = sphere_reference(re);
    let mut figures = Vec::new();
    let (mut cds, mut sts) = (Vec::new(), Vec::new());
    let last = resolutions.len() - 1;
    for (i, &n) in resolutions.iter().enumerate() {
        let case = study.case(n)?;
        // a boundary-layer run: the gate of its surface's cells per D
        let surface = (case.d / case.setup.domain.cell_size(case.setup.refine.max_level)).round();
        let gate = match study.layer {
            0 => gate,
            _ if surface >= 32.0 => gate.min(0.02),
            _ => gate,
        };
        let chained = study.chained(ck, &resolutions, i);
        let r = run_sphere(comm, &case, chained.as_ref().or(ck), &study.file_of(n))?;
        let point = |value: Real| Point {
            value,
            cells: r.cells,
            steps: r.steps,
            wall_s: r.wall_s,
            from: r.from_record.clone(),
        };
        cds.push(point(r.cd));
        sts.push(point(r.st.unwrap_or(Real::NAN)));
        let gates = RunGates {
            cd: if i == last { gate } else { Real::INFINITY },
            st: if i == last && !quick {
                0.03
            } else {
                Real::INFINITY
            },
            st_reported: i == last,
        };
        let tag = match study.layer {
            0 => format!("{name} {n} cells/D"),
            k => format!("{name} {n} cells/D, surface {surface} ({k} across d Re^-1/2)"),
        };
        figures.extend(run_figures(&tag, re, &r, &gates));
        if let (Some(dir), true) = (out, comm.is_root()) {
            write_csv(&dir.join(format!("{name}-{n}.csv")), &r)?;
        }
    }
    figures.extend(extrapolated(name, "C_D", &cds, reference, source));
    if re == 300.0 {
        figures.extend(extrapolated(name, "St", &sts, 0.137, ST_SOURCE));
    }
    Ok(Report::of(name, figures))
}

/// The gates of one run's figures.
struct RunGates {
    cd: Real,
    st: Real,
    /// St is reported at Re 300 when there is one, and on the finest run always
    st_reported: bool,
}

/// The figures of one fixed-sphere run at `re` (`tag`: the study's name and the
/// resolution): C_D against the study's reference, St at Re 300, the mean C_L
/// from Re 250 on, and the mesh and cost figures; marked when from a record.
fn run_figures(tag: &str, re: Real, r: &SphereResult, gates: &RunGates) -> Vec<Figure> {
    let (reference, source) = sphere_reference(re);
    let mut figures = vec![figure(
        tag.into(),
        "C_D",
        r.cd,
        reference,
        gates.cd,
        source,
        r.cells,
        r.steps,
        r.wall_s,
    )];
    if re == 300.0 && (r.st.is_some() || gates.st_reported) {
        figures.push(figure(
            tag.into(),
            "St",
            r.st.unwrap_or(Real::NAN),
            0.137,
            gates.st,
            ST_SOURCE,
            r.cells,
            r.steps,
            r.wall_s,
        ));
    }
    // the control-volume estimate beside the multipliers' (not gated; a record
    // made before the check has none)
    for (k, (&cells, &(cd, own))) in r.cv_cells.iter().zip(&r.cd_cv).enumerate() {
        let boxed = if k == 0 {
            String::new()
        } else {
            format!(", {cells} cells")
        };
        let source = "the multipliers' C_D of the same run (dlmfd::control_volume)";
        for (metric, value) in [
            (format!("C_D (control volume{boxed})"), cd),
            (format!("C_D (control volume{boxed}, own fluxes)"), own),
        ] {
            if value.is_finite() {
                figures.push(figure(
                    tag.into(),
                    &metric,
                    value,
                    r.cd,
                    Real::INFINITY,
                    source,
                    r.cells,
                    r.steps,
                    r.wall_s,
                ));
            }
        }
    }
    let info = |metric: &str, v: Real| reported(tag, metric, v, r.cells, r.steps, r.wall_s);
    if re >= 250.0 {
        figures.push(info(
            "mean C_L (Johnson & Patel: 0.069 at Re 300 [~])",
            r.cl,
        ));
    }
    figures.push(info("max cells", r.cells_max as Real));
    figures.push(info(
        "uniform-mesh cells at the surface resolution / max cells",
        r.uniform_cells / r.cells_max as Real,
    ));
    figures.push(info("uzawa iterations per step", r.uzawa_per_step));
    figures.push(info("DLM/FD share of step time", r.dlmfd_share));
    figures.push(info("us per cell per step", r.us_per_cell_step));
    figures.push(info("boundary points", r.boundary_points as Real));
    figures
        .into_iter()
        .map(|f| f.from(r.from_record.as_ref()))
        .collect()
}

/// The run's C_D and lift histories as CSV (`t,cd,cy,cz`, then the control
/// volumes' C_D, `cd_cv_N` and `cd_cv_own_N` for the box of N surface cells).
fn write_csv(path: &Path, r: &SphereResult) -> Result<(), crate::Error> {
    let mut f = std::fs::File::create(path).map_err(|e| output_error(path, e))?;
    let cv: String = r
        .cv_cells
        .iter()
        .map(|c| format!(",cd_cv_{c},cd_cv_own_{c}"))
        .collect();
    let _ = writeln!(f, "t,cd,cy,cz{cv}");
    for (k, ((t, cd), (_, cy, cz))) in r.history.iter().zip(&r.lift).enumerate() {
        let row = r.history_cv.get(k).filter(|row| row.first() == Some(t));
        let cv: String = (1..1 + 2 * r.cv_cells.len())
            .map(|b| format!(",{}", row.and_then(|row| row.get(b)).unwrap_or(&Real::NAN)))
            .collect();
        let _ = writeln!(f, "{t},{cd},{cy},{cz}{cv}");
    }
    Ok(())
}

/// The reference C_D of the fixed-sphere study at `re`, and its source.
pub fn sphere_reference(re: Real) -> (Real, &'static str) {
    if re == 300.0 {
        (
            0.656,
            "docs/validation.md §1: mean C_D at Re 300, Johnson & Patel 1999",
        )
    } else if re >= 500.0 {
        (
            if re == 500.0 { 0.55 } else { 0.47 },
            "docs/validation.md §1: C_D(500) ≈ 0.55, C_D(1000) ≈ 0.47 [~]",
        )
    } else {
        (
            sphere::clift(re),
            "docs/validation.md §1: Clift, Grace & Weber 1978",
        )
    }
}

/// The wake cap of a fixed-sphere study's run at n cells/D (0: none): in the
/// unsteady studies (Re ≥ 300) half the surface resolution from 32 on (Re 300,
/// 32 cells/D: C_D +0.43 % against the full wake with 46 % of the cells).
pub fn study_wake(re: Real, n: u32) -> u32 {
    if re >= 300.0 && n >= 32 {
        n / 2
    } else {
        0
    }
}

/// For each resolution (cells/D), the (Re, result) of the study runs made at it.
type StudyRuns = Vec<(u32, Vec<(Real, SphereResult)>)>;

/// The finished runs of the fixed-sphere studies above Re 200 in the folder of `ck`
/// (their records, `record.rs`; nothing is run), by resolution: for each n with
/// any, the (Re, result) of each study that has its run at n cells/D, its
/// figures computed again from its histories as the study computes them.
fn study_records(ck: Option<&Checkpointing>) -> Result<StudyRuns, crate::Error> {
    let Some(c) = ck else {
        return Ok(Vec::new());
    };
    let mut by_n = Vec::new();
    for n in [8, 16, 32, 64] {
        let mut runs = Vec::new();
        for re in [250.0, 300.0, 500.0, 1000.0] {
            let study = SphereStudy::parse(&format!("sphere-re{re}"), false)?;
            let path = c
                .dir
                .join(format!("{}{}", study.file_of(n), record::SUFFIX));
            if let Some(rec) = record::read::<SphereResult>(&path)? {
                let from = rec.from_record();
                let mut r = rec.result;
                let case = study.case(n)?;
                (r.cd, r.cl, r.st) = case.figures(&r.history, &r.lift, r.t);
                r.cd_cv = case.cv_figures(&r.history_cv, r.cv_cells.len(), r.t);
                r.from_record = Some(from);
                runs.push((re, r));
            }
        }
        if !runs.is_empty() {
            by_n.push((n, runs));
        }
    }
    Ok(by_n)
}

/// The one-resolution name of a fixed-sphere study's run at n cells/D with the wake
/// at `wake` (0: not capped): `sphere-re300-wide-32-wake16`.
pub fn one_resolution_name(study: &str, wide: bool, n: u32, wake: u32) -> String {
    let cap = if wake > 0 {
        format!("-wake{wake}")
    } else {
        String::new()
    };
    format!("{study}{}-{n}{cap}", if wide { "-wide" } else { "" })
}

/// The plan of a chained study's finer run: `ck` starting from the final
/// checkpoint of the `coarser` run (its stem) in the same folder; None (no
/// chain) without a plan, without a coarser run, or when `--from` already names
/// the start.
pub fn chain(ck: Option<&Checkpointing>, coarser: Option<&str>) -> Option<Checkpointing> {
    let c = ck.filter(|c| c.from.is_none())?;
    let from = session::Session::new(Some(c), coarser?, String::new());
    Some(Checkpointing {
        from: Some(from.path().to_path_buf()),
        ..c.clone()
    })
}

/// `sphere-drag-curve`: C_D at Re 10..200 beside Clift's curve (reported, no gate:
/// the gated figures are the studies'), with the finished runs of the Re 250–1000
/// studies that the `--checkpoint` folder holds (`study_records`), one curve per
/// resolution; the PNG, log–log, with `--out`.
pub fn drag_curve(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&Path>,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    let n = if quick { 8 } else { 16 };
    // C_D against the study's reference, reported
    let cd_figure = |tag: String, re: Real, r: &SphereResult| {
        let (reference, source) = sphere_reference(re);
        let inf = Real::INFINITY;
        figure(
            tag, "C_D", r.cd, reference, inf, source, r.cells, r.steps, r.wall_s,
        )
        .from(r.from_record.as_ref())
    };
    let mut figures = Vec::new();
    let mut points = Vec::new();
    for re in [10.0, 20.0, 50.0, 100.0, 200.0] {
        let case = SphereRun::new(re, n, SphereBox::Wide)?;
        let file = format!("{name}-re{re}-{n}");
        let r = run_sphere(comm, &case, ck, &file)?;
        figures.push(cd_figure(format!("{name} Re {re} {n} cells/D"), re, &r));
        points.push((re, r.cd));
    }
    let studies = study_records(ck)?;
    let mut curves_of: Vec<(String, Vec<(Real, Real)>)> = Vec::new();
    let mut merged = false;
    for (m, runs) in &studies {
        for (re, r) in runs {
            let tag = format!("{name} study Re {re} {m} cells/D (record)");
            figures.push(cd_figure(tag, *re, r));
        }
        let mut pts: Vec<(Real, Real)> = runs.iter().map(|(re, r)| (*re, r.cd)).collect();
        if *m == n {
            // the resolution of the curve's own runs: one line from Re 10
            pts.splice(0..0, points.iter().copied());
            merged = true;
        }
        curves_of.push((format!("octograin DLM/FD, {m} cells/D"), pts));
    }
    if !merged {
        curves_of.insert(0, (format!("octograin DLM/FD, {n} cells/D"), points));
    }
    if let (Some(dir), true) = (out, comm.is_root()) {
        plot_drag_curve(&dir.join("sphere-drag-curve.png"), &curves_of)?;
    }
    Ok(Report::of(name, figures))
}

/// The PNG of C_D against Re, log–log: one curve per resolution, and Clift's.
fn plot_drag_curve(
    path: &Path,
    curves_of: &[(String, Vec<(Real, Real)>)],
) -> Result<(), crate::Error> {
    use io::plot::{write_png, Curve, Plot};
    let re_max = curves_of
        .iter()
        .flat_map(|(_, p)| p.iter().map(|q| q.0))
        .fold(200.0, Real::max);
    // Clift's curve at 200 points evenly spaced in log Re
    let clift: Vec<(Real, Real)> = (0..=200)
        .map(|i| {
            let re = 10.0 * (re_max / 10.0).powf(i as Real / 200.0);
            (re, sphere::clift(re))
        })
        .collect();
    let mut curves: Vec<Curve> = curves_of
        .iter()
        .map(|(label, pts)| Curve {
            label,
            points: pts,
            reference: false,
        })
        .collect();
    curves.push(Curve {
        label: "Clift, Grace & Weber 1978",
        points: &clift,
        reference: true,
    });
    write_png(
        path,
        &Plot {
            title: "fixed sphere: drag coefficient against Reynolds number",
            x_label: "Re = U d / nu",
            y_label: "C_D",
            curves: &curves,
            log_x: true,
            log_y: true,
        },
    )
    .map_err(|e| output_error(path, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chained_run_starts_from_the_file_its_coarser_run_writes() {
        // reference: exact (the file `Session` writes for the coarser stem)
        let ck = Checkpointing {
            dir: "ck".into(),
            minutes: 8.0,
            steps: 0,
            stop_after: 0,
            from: None,
            rerun_stale: false,
        };
        let c = chain(Some(&ck), Some("sphere-re500-wide-8")).unwrap();
        let written = session::Session::new(Some(&ck), "sphere-re500-wide-8", String::new());
        assert_eq!(c.from.as_deref(), Some(written.path()));
        assert_eq!((c.dir.clone(), c.minutes), (ck.dir.clone(), ck.minutes));
        assert!(chain(Some(&ck), None).is_none() && chain(None, Some("x")).is_none());
        let given = Checkpointing {
            from: Some("other.h5".into()),
            ..ck
        };
        assert!(chain(Some(&given), Some("sphere-re500-wide-8")).is_none());
    }

    #[test]
    fn a_study_names_its_runs_and_chains_them() {
        // reference: the study plan (wake at n/2 from 32 cells/D, the finer runs of
        // Re >= 250 from the coarser one's checkpoint)
        let s = SphereStudy::parse("sphere-re300", false).unwrap();
        let (res, gate) = s.plan();
        assert_eq!((res.clone(), gate), (vec![8, 16, 32, 64], 0.02));
        assert_eq!(s.file_of(64), "sphere-re300-wide-64-wake32");
        let f = SphereStudy::parse("sphere-re100-faces", false).unwrap();
        assert_eq!(f.file_of(16), "sphere-re100-wide-16-faces");
        assert!(f.case(16).unwrap().setup.params.rigid_faces);
        let one = SphereStudy::parse("sphere-re20-8", true).unwrap();
        assert_eq!(one.file_of(8), "sphere-re20-8-quick");
        let ck = Checkpointing {
            dir: "ck".into(),
            minutes: 8.0,
            steps: 0,
            stop_after: 0,
            from: None,
            rerun_stale: false,
        };
        let c = s.chained(Some(&ck), &res, 2).unwrap();
        assert!(c
            .from
            .unwrap()
            .ends_with("sphere-re300-wide-16.dlmfd.ckpt.h5"));
        assert!(s.chained(Some(&ck), &res, 0).is_none());
        assert!(SphereStudy::parse("sphere-re55", false).is_err());
    }
}
