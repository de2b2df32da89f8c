//! `octograin validate sphere-reNN`: the fixed sphere of `sphere` at three surface
//! resolutions (8, 16, 32 cells per diameter; the unsteady Re 300–1000 also 64, their
//! wake followed at half the surface resolution from 32 on; `--quick`: 4 and 8 on
//! a shorter run),
//! one figure per run (C_D against Clift, docs/validation.md §1) with its cells, steps
//! and wall time, plus the Uzawa iterations per step, the DLM/FD share of the step
//! time and µs per cell per step, and beside C_D its control-volume estimates
//! (`C_D (control volume)`, `… own fluxes`; `dlmfd::control_volume`, not gated,
//! against the multipliers' C_D of the same run). The gate (2 % at Re 20 and 100, on the finest
//! run; 2 % of the mean 0.656 at Re 300; docs/validation.md §1); the `--quick` gate of 10 %
//! on 8 cells/D only checks that the coupling works on a mesh too coarse to be
//! accurate. The study runs in the wide box (`SphereBox::Wide`: Clift's drag is for
//! unbounded flow); `--quick` keeps the Gerris deck's smaller box. `sphere-reRE-N`
//! runs one resolution in the Gerris box (the side-by-side uses N = 16 and 32; gate
//! 3 % below 32 cells/D, 2 % from 32), `sphere-reRE-wide-N` one in the wide box;
//! `-wakeM` after N caps the wake at M cells/D (`SphereRun::cap_wake`),
//! `-blK` after N puts the surface at K cells across the boundary layer
//! d Re^(-1/2) over a floor of N cells/D that the wake keeps
//! (`dlmfd.refine.boundary_layer_cells`, `dlmfd::BoundaryLayer`; gated as a run
//! at its surface's cells/D), and
//! `-faces` at the end of any sphere name holds the MAC faces inside the sphere
//! at its rigid velocity (`DlmfdParams::rigid_faces`; off in the other names, so
//! their records stay those of the runs made before the option).
//!
//! Every validation starts from its case file in `cases/` (`dlmfd_sphere_reRE`,
//! `dlmfd_ten_cate_eN`, `dlmfd_cubic_array`, built in), changed only in its
//! resolution (and, for the Gerris box, the box; for the cubic array, the sphere's
//! size): `octograin run` on the file runs the same setup.
//!
//! `--checkpoint DIR` (the fixed-sphere, ten Cate and cubic-array runs): each run keeps its
//! checkpoint in DIR (`session`: `DIR/sphere-re500-wide-16.dlmfd.ckpt.h5`, ...; a
//! study's run that of its one-resolution name), written
//! every `--checkpoint-minutes` of wall time or `--checkpoint-steps` steps, and
//! the same command resumes from it, with the same bits as an uninterrupted run.
//! The studies from Re 250 up then chain their resolutions: the 16 cells/D run
//! starts from the 8's final checkpoint and the 32 from the 16's (`--from`: 10 D/U
//! to adjust, then the run's own stop rule), the Re 300–1000 studies taking
//! 120 + 2 × 50 D/U instead of 3 × 120.

pub mod bed;
pub mod bed_plots;
pub mod bouncing;
pub mod convergence;
pub mod cubic;
pub mod dkt;
pub mod figures;
pub mod hindered;
pub mod oscillating;
pub mod pair_approach;
pub mod record;
pub mod session;
pub mod settling;
pub mod settling_cube;
pub mod sphere;
pub mod sphere_study;
pub mod spheroid;
pub mod wake;
pub mod wall_approach;

use crate::studies::report::Report;
use dlmfd::DlmfdError;
use figures::{extrapolated, figure, output_error, reported, Point};
use math::Real;
use parallel::Comm;
use session::Checkpointing;
use std::path::Path;

pub const CASES: &[(&str, &str)] = &[
    ("sphere-re20", "DLM/FD fixed sphere, Re 20, 8/16/32 cells per D: C_D within 2 % of Clift (2.715) on the finest"),
    ("sphere-re100", "DLM/FD fixed sphere, Re 100, 8/16/32 cells per D: C_D within 2 % of Clift (1.087) on the finest"),
    ("sphere-re250", "DLM/FD fixed sphere, Re 250 (steady, oblique wake), 8/16/32 cells per D: C_D against Clift on the finest, the steady lift C_L reported"),
    ("sphere-re300", "DLM/FD fixed sphere, Re 300 (unsteady), 8/16/32/64 cells per D (the wake at half the surface's from 32): mean C_D within 2 % of 0.656 and St within 3 % of 0.137 (Johnson & Patel); mean C_L reported"),
    ("sphere-re500", "DLM/FD fixed sphere, Re 500 (unsteady), 8/16/32/64 cells per D (the wake at half the surface's from 32), wide box: mean C_D within 5 % of 0.55; cells against a uniform mesh of the surface resolution"),
    ("sphere-re1000", "DLM/FD fixed sphere, Re 1000 (unsteady), 8/16/32/64 cells per D (the wake at half the surface's from 32), wide box: mean C_D within 5 % of 0.47; cells against a uniform mesh of the surface resolution"),
    ("sphere-re20-8", "DLM/FD fixed sphere, Re 20, 8 cells per D only, Gerris box: C_D within 3 % of Clift (reported; the floor is for 16 cells/D)"),
    ("sphere-re20-16", "DLM/FD fixed sphere, Re 20, 16 cells per D only, Gerris box: C_D within 3 % of Clift"),
    ("sphere-re20-32", "DLM/FD fixed sphere, Re 20, 32 cells per D only, Gerris box: C_D within 2 % of Clift"),
    ("sphere-re100-8", "DLM/FD fixed sphere, Re 100, 8 cells per D only, Gerris box: C_D within 3 % of Clift (reported; the floor is for 16 cells/D)"),
    ("sphere-re100-16", "DLM/FD fixed sphere, Re 100, 16 cells per D only (the Gerris side-by-side): C_D within 3 % of Clift"),
    ("sphere-re100-32", "DLM/FD fixed sphere, Re 100, 32 cells per D only (the Gerris side-by-side): C_D within 2 % of Clift"),
    ("sphere-re20-wide-8", "DLM/FD fixed sphere, Re 20, 8 cells per D, the study's wide box: C_D within 3 % of Clift (2.715)"),
    ("sphere-re20-wide-16", "DLM/FD fixed sphere, Re 20, 16 cells per D, the study's wide box: C_D within 3 % of Clift (2.715)"),
    ("sphere-re20-wide-32", "DLM/FD fixed sphere, Re 20, 32 cells per D, the study's wide box: C_D within 2 % of Clift (2.715)"),
    ("sphere-re100-wide-8", "DLM/FD fixed sphere, Re 100, 8 cells per D, the study's wide box: C_D within 3 % of Clift (1.087)"),
    ("sphere-re100-wide-16", "DLM/FD fixed sphere, Re 100, 16 cells per D, the study's wide box: C_D within 3 % of Clift (1.087)"),
    ("sphere-re100-wide-16-bl2", "DLM/FD fixed sphere, Re 100, the study's wide box, the surface by the boundary-layer rule (dlmfd.refine.boundary_layer_cells = 2: 2 cells across d Re^-1/2, i.e. 32 cells per D, the shell 2 d Re^-1/2 wide) over a 16 cells per D floor that the wake keeps: C_D within 2 % of Clift (1.087), the gate of a 32 cells per D surface"),
    ("sphere-re200-wide-16-bl2", "DLM/FD fixed sphere, Re 200 (the drag curve's: the Re 20 file, nu = U D / 200), the study's wide box, the boundary-layer rule (2 cells across d Re^-1/2, i.e. 32 cells per D, the shell 2 d Re^-1/2 wide) over a 16 cells per D floor that the wake keeps: C_D within 2 % of Clift (0.776), the gate of a 32 cells per D surface"),
    ("sphere-re200-wide-32", "DLM/FD fixed sphere, Re 200 (the drag curve's: the Re 20 file, nu = U D / 200), 32 cells per D, the study's wide box: C_D within 2 % of Clift (0.776)"),
    ("sphere-re100-wide-32", "DLM/FD fixed sphere, Re 100, 32 cells per D, the study's wide box: C_D within 2 % of Clift (1.087)"),
    ("sphere-re250-wide-8", "DLM/FD fixed sphere, Re 250, 8 cells per D, the study's wide box (steady oblique wake: C_D against Clift and the lift C_L, reported; reported)"),
    ("sphere-re250-wide-16", "DLM/FD fixed sphere, Re 250, 16 cells per D, the study's wide box (steady oblique wake: C_D against Clift and the lift C_L, reported; reported)"),
    ("sphere-re250-wide-32", "DLM/FD fixed sphere, Re 250, 32 cells per D, the study's wide box (steady oblique wake: C_D against Clift and the lift C_L, reported)"),
    ("sphere-re300-wide-8", "DLM/FD fixed sphere, Re 300, 8 cells per D, the study's wide box (unsteady: mean C_D against 0.656, St against 0.137, mean C_L; C_D gate 3 % below 32 cells/D)"),
    ("sphere-re300-wide-16", "DLM/FD fixed sphere, Re 300, 16 cells per D, the study's wide box (unsteady: mean C_D against 0.656, St against 0.137, mean C_L; C_D gate 3 % below 32 cells/D)"),
    ("sphere-re300-wide-32", "DLM/FD fixed sphere, Re 300, 32 cells per D, the study's wide box (unsteady: mean C_D against 0.656, St against 0.137, mean C_L)"),
    ("sphere-re500-wide-8", "DLM/FD fixed sphere, Re 500, 8 cells per D, the study's wide box (unsteady: mean C_D against 0.55 (5 %), cells against the uniform mesh)"),
    ("sphere-re500-wide-16", "DLM/FD fixed sphere, Re 500, 16 cells per D, the study's wide box (unsteady: mean C_D against 0.55 (5 %), cells against the uniform mesh)"),
    ("sphere-re500-wide-32", "DLM/FD fixed sphere, Re 500, 32 cells per D, the study's wide box (unsteady: mean C_D against 0.55 (5 %), cells against the uniform mesh)"),
    ("sphere-re1000-wide-8", "DLM/FD fixed sphere, Re 1000, 8 cells per D, the study's wide box (unsteady: mean C_D against 0.47 (5 %), cells against the uniform mesh)"),
    ("sphere-re1000-wide-16", "DLM/FD fixed sphere, Re 1000, 16 cells per D, the study's wide box (unsteady: mean C_D against 0.47 (5 %), cells against the uniform mesh)"),
    ("sphere-re1000-wide-32", "DLM/FD fixed sphere, Re 1000, 32 cells per D, the study's wide box (unsteady: mean C_D against 0.47 (5 %), cells against the uniform mesh)"),
    ("sphere-drag-curve", "DLM/FD fixed sphere in the wide box at Re 10, 20, 50, 100, 200, 16 cells per D (--quick: 8): C_D against Clift at each, reported, with the finished runs of the Re 250-1000 studies in the --checkpoint folder (their records); --out DIR writes the PNG of C_D against Re, log-log, one curve per resolution, with the Clift curve"),
    ("cubic-array", "DLM/FD Stokes flow through a simple cubic array (one sphere, periodic cell), c = 0.027, 0.064, 0.125, surface levels 4/5/6: K within 3 % of Zick & Homsy 1982 on the finest"),
    ("cubic-array-4", "the cubic array on surface level 4 only (6-10 cells per D)"),
    ("cubic-array-5", "the cubic array on surface level 5 only (12-20 cells per D)"),
    ("cubic-array-6", "the cubic array on surface level 6 only (24-40 cells per D)"),
    ("cubic-array-dense-4", "denser cubic arrays, c = 0.216, 0.343, 0.45, surface level 4: K against Zick & Homsy's Table 2 (reported)"),
    ("cubic-array-dense-5", "denser cubic arrays, c = 0.216, 0.343, 0.45, surface level 5 (reported)"),
    ("cubic-array-dense-6", "denser cubic arrays, c = 0.216, 0.343, 0.45, surface level 6 (reported)"),
    ("spheroid-stokes", "DLM/FD Stokes drag of a fixed 2:1 prolate spheroid, along the flow and broadside, in periodic boxes L = 1 and 2 (Hasimoto term out), h = 1/16, 1/24, 1/32: Oberbeck's K of the unbounded spheroid, along and across the axis, and its ratio to the equal-volume sphere on the same mesh, within 3 % on the finest"),
    ("spheroid-stokes-16", "the spheroid Stokes drag at h = 1/16 only (4.7 cells per minor axis)"),
    ("spheroid-stokes-24", "the spheroid Stokes drag at h = 1/24 only (7.1 cells per minor axis)"),
    ("spheroid-stokes-32", "the spheroid Stokes drag at h = 1/32 only (9.5 cells per minor axis; gated)"),
    ("oscillating-sphere", "DLM/FD sphere oscillating in fluid at rest (imposed, A/a = 0.05, a/delta = 1.5, closed 8 D box), 8 and 16 cells per D: the fitted in-phase and out-of-phase force coefficients against the exact unsteady Stokes force (Landau & Lifshitz §24 problem 5), also without the added-inertia term (reported)"),
    ("oscillating-sphere-8", "the oscillating sphere at 8 cells per D only"),
    ("oscillating-sphere-16", "the oscillating sphere at 16 cells per D only"),
    ("settling-cube", "DLM/FD cube (volume of ten Cate's sphere) settling in ten Cate's box, oil E4, 6 and 12 cells per d_v, free rotation: u_max, Re and orientation, against Hölzer & Sommerfeld 2008 (reported, not gated)"),
    ("settling-cube-6", "the settling cube at 6 cells per d_v only"),
    ("settling-cube-12", "the settling cube at 12 cells per d_v only"),
    ("settling-cube-24", "the settling cube at 24 cells per d_v only"),
    ("bouncing-sphere", "DLM/FD steel sphere bouncing on a wall in oil (Gondret et al. 2002), St 27, 100, 152, 192, 742 at 16 cells per d, contacts through the DEM: e = U_out/U_in within 0.05 of e_dry exp(-35/St) (Legendre et al. 2005); --quick: St 152 at 8 cells per d, a rebound"),
    ("bouncing-sphere-st27", "the bouncing sphere at St 27 only (Gondret's 6 mm sphere in 0.100 Pa s oil), 16 cells per d (-st27-8, -32: other resolutions; a last -neither, -corrected or -resolved: that film only)"),
    ("bouncing-sphere-st100", "the bouncing sphere at St 100 only, 16 cells per d"),
    ("bouncing-sphere-st152", "the bouncing sphere at St 152 only (Gondret's 3 mm sphere in 0.010 Pa s oil), 16 cells per d"),
    ("bouncing-sphere-st192", "the bouncing sphere at St 192 only, 16 cells per d"),
    ("bouncing-sphere-st742", "the bouncing sphere at St 742 only, 16 cells per d"),
    ("wall-approach", "DLM/FD sphere driven towards a no-slip wall in Stokes flow (Re 0.05), with and without gap refinement: lambda = F/(6 pi mu a U) against Brenner's 1961 exact series, 8 cells per D down to delta/a = 0.02 (reported, with the cells in the gaps), 16 cells per D at delta/a = 1, 0.5, 0.25, 0.1 (within 3 % with the gap resolved), the box effect at delta/a = 1; --out DIR: PNG of lambda against delta/a with the series and Cox & Brenner's asymptote"),
    ("pair-approach", "DLM/FD: two equal spheres driven towards each other in Stokes flow (Re 0.05), with and without gap refinement: lambda = F/(6 pi mu a U) against Brenner's 1961 exact free-surface series (the symmetry plane), 8 cells per D down to g/a = 0.02 (reported), 16 cells per D at g/a = 1, 0.5, 0.25, 0.1 (within 3 % with the gap resolved)"),
    ("pair-approach-8", "the pair approach at 8 cells per D only, both variants, every gap down to g/a = 0.02 (reported)"),
    ("pair-approach-16", "the pair approach at 16 cells per D only, both variants, the gated gaps g/a = 1 to 0.1"),
    ("wall-approach-8", "the wall approach at 8 cells per D only, both variants, every gap down to delta/a = 0.02 (reported)"),
    ("wall-approach-16", "the wall approach at 16 cells per D only, both variants, the gated gaps delta/a = 1 to 0.1"),
    ("wall-approach-16-resolved", "the wall approach at 16 cells per D, the gap refinement on only (also -8-resolved, -16-neither, -8-neither)"),
    ("wall-approach-box", "the wall approach at 8 cells per D without gap refinement in a box twice as wide and tall, to delta/a = 1: the effect of the other sides"),
    ("fluidized-bed", "DLM/FD: the fluidized bed of Esteghamatian et al. 2017 resolved, 2000 spheres, rho_p/rho_f = 10, Re_in = 6, 10 x 10 x 36 d, 8 cells per d, colliding through the DEM: -dp A against the buoyant weight within 1 % (time mean over the second half), bed height, eps, theta_x and theta_z, the stage shares reported; --out DIR: PNGs of theta, dp, H against t and the mean eps(z); a long run (about 6,000 steps): --checkpoint DIR keeps and resumes it"),
    ("fluidized-bed-cubes", "DLM/FD: the same bed with each sphere replaced by the cube of its volume (edge 0.806 d, aligned on a lattice of pitch d at the start), colliding through the DEM's convex-hull contacts: -dp A against the buoyant weight within 1 %, the rest reported as for the spheres; a long run: --checkpoint DIR keeps and resumes it"),
    ("hindered-settling", "DLM/FD free spheres settling in a periodic box of 6 d (glass in a viscous liquid, the isolated sphere's Re_t = 0.99), phi = 0.05, 0.1, 0.2, 0.3 at 8 cells per d, colliding through the DEM: U/u_t in the zero-volume-flux frame, box-corrected by one sphere alone in the same box, within 10 % of Richardson & Zaki's eps^n (n = 4.35 Re_t^-0.03); as run and the single sphere against Hasimoto reported; --checkpoint DIR keeps the runs (about 2,300 steps each)"),
    ("dkt", "DLM/FD: two spheres drafting, kissing and tumbling (Glowinski et al. 2001 §8.5: d = 1/6 cm, rho_p/rho_f = 1.14, a closed 1 x 1 x 4 cm box), 10.7 cells per d, colliding through the DEM: v_z of both against the runs of Apte et al. 2009 and Nie & Lin 2020 (RMS over the drafting), the upper sphere's peak speed and its time, when it passes below the lower, all reported; --out DIR: CSV and PNGs of v_z and heights against t; --quick: to t = 0.1 s"),
    ("dkt-21", "the two spheres with their surfaces one level finer, 21.3 cells per d (the contact scaled with the cell)"),
    ("ten-cate-e1", "DLM/FD settling sphere in a closed box, ten Cate et al. 2002 E1 (Re 1.5), 6/12/24 cells per D: u_max within 3 % on the finest; trajectory to rest (CSV + PNG with --out)"),
    ("ten-cate-e2", "DLM/FD settling sphere, ten Cate E2 (Re 4.1), 6/12/24 cells per D: u_max within 3 % on the finest"),
    ("ten-cate-e3", "DLM/FD settling sphere, ten Cate E3 (Re 11.6), 6/12/24 cells per D: u_max within 3 % on the finest"),
    ("ten-cate-e4", "DLM/FD settling sphere, ten Cate E4 (Re 31.9), 6/12/24 cells per D: u_max within 3 % on the finest"),
    ("ten-cate-e1-12", "ten Cate E1 at 12 cells per D only (also -6, -24)"),
    ("ten-cate-e2-12", "ten Cate E2 at 12 cells per D only (also -6, -24)"),
    ("ten-cate-e3-12", "ten Cate E3 at 12 cells per D only (also -6, -24)"),
    ("ten-cate-e4-12", "ten Cate E4 at 12 cells per D only (also -6, -24)"),
    ("ten-cate-e1-24", "ten Cate E1 at 24 cells per D only"),
    ("ten-cate-e2-24", "ten Cate E2 at 24 cells per D only"),
    ("ten-cate-e3-24", "ten Cate E3 at 24 cells per D only"),
    ("ten-cate-e4-24", "ten Cate E4 at 24 cells per D only"),
    ("ten-cate-e1-6", "ten Cate E1 at 6 cells per D only"),
    ("ten-cate-e2-6", "ten Cate E2 at 6 cells per D only"),
    ("ten-cate-e3-6", "ten Cate E3 at 6 cells per D only"),
    ("ten-cate-e4-6", "ten Cate E4 at 6 cells per D only"),
];

/// Whether `name` is a DLM/FD validation: one of `CASES`, or one resolution of a
/// fixed-sphere study of `CASES` at any N, `sphere-reRE[-wide]-N[-wakeM]` (N and M
/// checked by the run: `SurfaceRefine::for_diameter`, `SphereRun::cap_wake`), or
/// a listed one-resolution name with `-wakeM` or `-blK` after it.
pub fn is_case(name: &str) -> bool {
    let number = |s: &str| !s.is_empty() && s.bytes().all(|c| c.is_ascii_digit());
    let listed = |n: &str| CASES.iter().any(|c| c.0 == n);
    if listed(name) || name.strip_suffix("-faces").is_some_and(listed) {
        return true;
    }
    let name = match name.strip_suffix("-faces") {
        Some(b) if b.starts_with("sphere-re") => b,
        _ => name,
    };
    let name = match name.rsplit_once("-bl") {
        Some((b, k)) if b.starts_with("sphere-re") && number(k) => b,
        _ => name,
    };
    let base = match name.rsplit_once("-wake") {
        Some((b, m)) if number(m) => b,
        _ => name,
    };
    let study = base
        .rsplit_once('-')
        .and_then(|(s, n)| number(n).then(|| s.strip_suffix("-wide").unwrap_or(s)));
    let is_study = |s: &str| s.starts_with("sphere-re") && CASES.iter().any(|c| c.0 == s);
    // the wall approach at one resolution, of one variant or both
    let wall = name.strip_prefix("wall-approach-").is_some_and(|r| {
        let r = r
            .strip_suffix("-resolved")
            .or_else(|| r.strip_suffix("-neither"))
            .unwrap_or(r);
        ["8", "16", "32"].contains(&r)
    });
    CASES.iter().any(|c| c.0 == name)
        || (listed(base) && base.rsplit_once('-').is_some_and(|(_, n)| number(n)))
        || study.is_some_and(is_study)
        || name.starts_with("bouncing-sphere-st")
        || wall
}

pub fn checkpoints(name: &str) -> bool {
    name.starts_with("sphere-re")
        || name.starts_with("ten-cate-")
        || name.starts_with("cubic-array")
        || name == "sphere-drag-curve"
        || name == "hindered-settling"
        || name.starts_with("fluidized-bed")
        || name.starts_with("wall-approach")
        || name.starts_with("pair-approach")
}

/// The validation `name`; with `ck`, the runs of `checkpoints(name)` write
/// checkpoints to its folder and resume from them (`session`), one file per run.
pub fn run(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&Path>,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    parallel::pool::on_this_thread(0, || run_here(comm, name, quick, out, ck))
}

/// The validation `name`, handed to its study.
fn run_here(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&Path>,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    if let Some(c) = ck {
        c.check()?;
    }
    if name == "sphere-drag-curve" {
        return sphere_study::drag_curve(comm, name, quick, out, ck);
    }
    if let Some(rest) = name.strip_prefix("settling-cube") {
        return settling_cube::validate(comm, name, rest, quick, out);
    }
    if let Some(rest) = name.strip_prefix("bouncing-sphere") {
        return bouncing::validate(comm, name, rest, quick, out);
    }
    if let Some(rest) = name.strip_prefix("oscillating-sphere") {
        return oscillating::validate(comm, name, rest, quick);
    }
    if let Some(rest) = name.strip_prefix("fluidized-bed") {
        return bed::validate(comm, name, rest, quick, out, ck);
    }
    if let Some(rest) = name.strip_prefix("hindered-settling") {
        return hindered::validate(comm, name, rest, quick, ck);
    }
    if let Some(rest) = name.strip_prefix("dkt") {
        return dkt::validate(comm, name, rest, quick, out);
    }
    if let Some(rest) = name.strip_prefix("pair-approach") {
        return pair_approach::validate(comm, name, rest, quick, ck);
    }
    if let Some(rest) = name.strip_prefix("wall-approach") {
        return wall_approach::validate(comm, name, rest, quick, out, ck);
    }
    if let Some(rest) = name.strip_prefix("spheroid-stokes") {
        return spheroid::validate(comm, name, rest, quick);
    }
    if let Some(rest) = name.strip_prefix("cubic-array") {
        return cubic_array(comm, name, rest, quick, ck);
    }
    if let Some(rest) = name.strip_prefix("ten-cate-") {
        return ten_cate(comm, name, rest, quick, out, ck);
    }
    // "sphere-reRE" (the convergence study) or "sphere-reRE-N" (one run at N
    // cells/D, for the side-by-side bench)
    sphere_study::validate(comm, name, quick, out, ck)
}

/// `ten-cate-eN` (levels 3, 4, 5: 6, 12, 24 cells per D) or `ten-cate-eN-C` (C cells
/// per D); `--quick`: 6 cells per D for 0.25 s, the start of the fall only (the
/// rank test), no gate.
fn ten_cate(
    comm: &Comm,
    name: &str,
    rest: &str,
    quick: bool,
    out: Option<&Path>,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    use settling::{run_checkpointed as settle, SettlingRun, TEN_CATE};
    let bad = || {
        DlmfdError::Param {
        what: "ten Cate case",
        value: Real::NAN,
        allowed: "ten-cate-e1 .. ten-cate-e4, or ten-cate-eN-C with C = 6, 12, 24 or 48 cells per diameter",
    }
    };
    let (e, cells) = match rest.split_once('-') {
        Some((e, c)) => (e, Some(c.parse::<u32>().map_err(|_| bad())?)),
        None => (rest, None),
    };
    let case = match e {
        "e1" => 0,
        "e2" => 1,
        "e3" => 2,
        "e4" => 3,
        _ => return Err(bad().into()),
    };
    let levels: Vec<u8> = match (cells, quick) {
        (Some(6), _) => vec![3],
        (Some(12), _) => vec![4],
        (Some(24), _) => vec![5],
        (Some(48), _) => vec![6],
        (Some(_), _) => return Err(bad().into()),
        (None, true) => vec![3],
        (None, false) => vec![3, 4, 5],
    };
    let source = "docs/validation.md §2: ten Cate et al. 2002, u_max in the box";
    let mut figures = Vec::new();
    let last = levels.len() - 1;
    let mut curves: Vec<(String, Vec<(Real, Real)>)> = Vec::new();
    let mut u_maxes = Vec::new();
    for (i, &level) in levels.iter().enumerate() {
        let mut run = SettlingRun::new(case, level)?;
        if quick {
            run.t_end = 0.25;
        }
        let file = match cells {
            Some(_) => name.to_string(),
            None => format!("{name}-{:.0}", run.cells_per_d()),
        };
        let file = format!("{file}{}", if quick { "-quick" } else { "" });
        let r = settle(comm, &run, ck, &file)?;
        let tag = format!("{name} {:.0} cells/D", run.cells_per_d());
        let gate = if i == last && !quick {
            0.03
        } else {
            Real::INFINITY
        };
        let from = r.from_record.as_ref();
        u_maxes.push(Point {
            value: r.u_max,
            cells: r.cells,
            steps: r.steps,
            wall_s: r.wall_s,
            from: from.cloned(),
        });
        figures.push(
            figure(
                tag.clone(),
                "u_max",
                r.u_max,
                TEN_CATE[case].3,
                gate,
                source,
                r.cells,
                r.steps,
                r.wall_s,
            )
            .from(from),
        );
        let info = |metric: &str, v: Real| {
            reported(&tag, metric, v, r.cells, r.steps, r.wall_s).from(from)
        };
        figures.push(info("time of u_max (s)", r.t_u_max));
        figures.push(info("end time (s)", r.t));
        figures.push(info("final gap to the floor (m)", r.gap));
        figures.push(info("max cells", r.cells_max as Real));
        figures.push(info("uzawa iterations per step", r.uzawa_per_step));
        figures.push(info("DLM/FD share of step time", r.dlmfd_share));
        figures.push(info("us per cell per step", r.us_per_cell_step));
        figures.push(info("ranks holding the sphere", r.ranks_holding as Real));
        if let (Some(dir), true) = (out, comm.is_root()) {
            let path = dir.join(format!("{name}-{level}.csv"));
            let text: String = std::iter::once("t,z,w\n".to_string())
                .chain(r.history.iter().map(|(t, z, w)| format!("{t},{z},{w}\n")))
                .collect();
            std::fs::write(&path, text).map_err(|e| output_error(&path, e))?;
        }
        curves.push((
            format!("{:.0} cells/D", run.cells_per_d()),
            r.history.iter().map(|h| (h.0, -h.2)).collect(),
        ));
    }
    figures.extend(extrapolated(
        name,
        "u_max",
        &u_maxes,
        TEN_CATE[case].3,
        source,
    ));
    if let (Some(dir), true) = (out, comm.is_root()) {
        use io::plot::{write_png, Curve, Plot};
        let t_max = curves
            .iter()
            .flat_map(|c| c.1.last().map(|p| p.0))
            .fold(0.0, Real::max);
        let reference = [(0.0, TEN_CATE[case].3), (t_max, TEN_CATE[case].3)];
        let mut cs: Vec<Curve> = curves
            .iter()
            .map(|(l, p)| Curve {
                label: l,
                points: p,
                reference: false,
            })
            .collect();
        cs.push(Curve {
            label: "ten Cate et al. 2002: u_max",
            points: &reference,
            reference: true,
        });
        let title = format!("settling sphere, ten Cate {}", TEN_CATE[case].0);
        let path = dir.join(format!("{name}.png"));
        write_png(
            &path,
            &Plot {
                title: &title,
                x_label: "t (s)",
                y_label: "settling speed (m/s)",
                curves: &cs,
                log_x: false,
                log_y: false,
            },
        )
        .map_err(|e| output_error(&path, e))?;
    }
    Ok(Report::of(name, figures))
}

/// `cubic-array` (surface levels 4, 5, 6) or `cubic-array-L`; `--quick`: c = 0.064
/// on level 4, no gate.
fn cubic_array(
    comm: &Comm,
    name: &str,
    rest: &str,
    quick: bool,
    ck: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    use cubic::{run_checkpointed as cubic, CubicRun, ZICK_HOMSY, ZICK_HOMSY_DENSE};
    // `-dense-L`: the denser arrays at surface level L, reported
    let (dense, rest) = match rest.strip_prefix("-dense") {
        Some(r) => (true, r),
        None => (false, rest),
    };
    let levels: Vec<u8> = match (rest, quick) {
        ("", true) => vec![4],
        ("", false) => vec![4, 5, 6],
        (l, _) => vec![l
            .strip_prefix('-')
            .and_then(|l| l.parse::<u8>().ok())
            .filter(|l| (4..=7).contains(l))
            .ok_or(DlmfdError::Param {
                what: "cubic-array level",
                value: Real::NAN,
                allowed: "cubic-array, cubic-array-L or cubic-array-dense-L with L = 4..=7",
            })?],
    };
    let fractions: Vec<(Real, Real)> = match (dense, quick) {
        (true, _) => ZICK_HOMSY_DENSE.to_vec(),
        (false, true) => vec![ZICK_HOMSY[1]],
        (false, false) => ZICK_HOMSY.to_vec(),
    };
    let source = if dense {
        "Zick & Homsy 1982, Table 2 (denser entries, as tabulated in Basilisk's src/test/spheres.c; reported)"
    } else {
        "docs/validation.md §3: Zick & Homsy 1982, Table 2"
    };
    let mut figures = Vec::new();
    let mut ks: Vec<Vec<Point>> = vec![Vec::new(); fractions.len()];
    for (i, &level) in levels.iter().enumerate() {
        for (j, &(c, k_ref)) in fractions.iter().enumerate() {
            // one checkpoint per run, shared by the study and the one-level names
            let q = if quick { "-quick" } else { "" };
            let stem = format!("cubic-array-c{c}-level{level}{q}");
            let r = cubic(comm, &CubicRun::new(c, level)?, ck, &stem)?;
            let tag = format!("{name} c {c} {:.1} cells/D", r.cells_per_d);
            let from = r.from_record.as_ref();
            ks[j].push(Point {
                value: r.k,
                cells: r.cells,
                steps: r.steps,
                wall_s: r.wall_s,
                from: from.cloned(),
            });
            let gate = if i == levels.len() - 1 && !quick && rest.is_empty() && !dense {
                0.03
            } else {
                Real::INFINITY
            };
            figures.push(
                figure(
                    tag.clone(),
                    "K",
                    r.k,
                    k_ref,
                    gate,
                    source,
                    r.cells,
                    r.steps,
                    r.wall_s,
                )
                .from(from),
            );
            let info = |metric: &str, v: Real| {
                reported(&tag, metric, v, r.cells, r.steps, r.wall_s).from(from)
            };
            figures.push(info(
                "multiplier force / driving force",
                r.force / r.driving,
            ));
            figures.push(info("Reynolds number U 2a/nu", r.reynolds));
            figures.push(info("uzawa iterations per step", r.uzawa_per_step));
        }
    }
    for (k, &(c, k_ref)) in ks.iter().zip(&fractions) {
        figures.extend(extrapolated(
            &format!("{name} c {c}"),
            "K",
            k,
            k_ref,
            source,
        ));
    }
    Ok(Report::of(name, figures))
}

#[cfg(test)]
mod tests {
    use super::sphere_study::one_resolution_name;
    use super::*;

    #[test]
    fn a_study_run_is_named_as_its_one_resolution_run() {
        // reference: the name grammar of `is_case` and the study plan (wake at n/2
        // from 32 cells/D); the two names share one checkpoint file
        assert_eq!(
            one_resolution_name("sphere-re300", true, 32, 16),
            "sphere-re300-wide-32-wake16"
        );
        assert_eq!(
            one_resolution_name("sphere-re300", true, 16, 0),
            "sphere-re300-wide-16"
        );
        assert_eq!(
            one_resolution_name("sphere-re20", false, 4, 0),
            "sphere-re20-4"
        );
        for n in [8, 16, 32, 64] {
            let w = if n >= 32 { n / 2 } else { 0 };
            assert!(is_case(&one_resolution_name("sphere-re1000", true, n, w)));
        }
    }

    #[test]
    fn sphere_names_take_any_resolution_and_a_wake_cap() {
        // reference: the name grammar of `is_case`
        for ok in [
            "sphere-re300-wide-64",
            "sphere-re300-wide-64-wake16",
            "sphere-re1000-wide-128-wake32",
            "sphere-re100-16-wake8",
            "sphere-re300",
            "sphere-re100-wide-16-bl2",
            "sphere-re200-wide-16-bl2",
            "sphere-re200-wide-32-wake16",
            "ten-cate-e1-24",
        ] {
            assert!(is_case(ok), "{ok}");
        }
        for bad in [
            "sphere-re300-wake16",
            "sphere-re300-wide-",
            "sphere-re300-wide-64-wake",
            "sphere-re400-wide-32",
            "sphere-re200-wide-16",
            "sphere-re200-wake16",
            "sphere-drag-curve-32",
            "ten-cate-e1-48",
        ] {
            assert!(!is_case(bad), "{bad}");
        }
    }
}
