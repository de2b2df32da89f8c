//! Multigrid against exact solutions (tolerances from the discretisation order, not
//! from this code's output):
//! - manufactured φ = cos 2πx cos 2πy cos 2πz, ∇²φ = −12π²φ with zero-flux walls
//!   (the Gerris `poisson.gfs` problem): second order, so halving h divides the L2
//!   error by ≈ 4 (order ≥ 1.9) on uniform meshes and on an adapted shell band;
//! - conservation: Σᵢ Vᵢ (Aφ)ᵢ telescopes to the boundary flux, zero with Neumann
//!   walls, for any φ, at round-off, across level jumps;
//! - a V-cycle divides the residual by at least 10 (the solver's documented rate).

use octograin::bench::poisson::{measure, refined_once, shell_mesh};
use octograin::multigrid::{Multigrid, Params, Problem, Side};
use octograin::octree::{Domain, Tree};
use octograin::parallel::partition::hierarchy_cells;
use octograin::parallel::{Comm, Partition};

/// The problem of coefficient β and shift λ, with every side of kind `side` and
/// zero boundary values.
fn problem(beta: &(dyn Fn([f64; 3]) -> f64 + Sync), lambda: f64, side: Side) -> Problem<'_> {
    Problem {
        beta,
        lambda,
        sides: [side; 6],
        boundary_value: None,
    }
}

fn params() -> Params {
    Params {
        tolerance: 1e-11,
        ..Params::default()
    }
}

#[test]
fn uniform_meshes_converge_at_second_order() {
    let c = Comm::Serial;
    let a = measure(&c, "16", &Tree::uniform(Domain::unit_cube(), 4), &params()).unwrap();
    let b = measure(&c, "32", &Tree::uniform(Domain::unit_cube(), 5), &params()).unwrap();
    let order = (a.l2_error / b.l2_error).log2();
    let order_inf = (a.linf_error / b.linf_error).log2();
    assert!(order >= 1.9, "L2 order {order}");
    assert!(order_inf >= 1.7, "max order {order_inf}");
    assert!(
        b.residual_factor >= 10.0,
        "residual factor per cycle {}",
        b.residual_factor
    );
    assert!((a.v_cycles as i64 - b.v_cycles as i64).abs() <= 1);
}

#[test]
fn adapted_shell_band_converges_at_second_order() {
    let c = Comm::Serial;
    let t0 = shell_mesh(3);
    let levels = t0.cells_per_level().iter().filter(|&&n| n > 0).count();
    assert!(levels >= 5, "at least four level jumps");
    let t1 = refined_once(&t0);
    let a = measure(&c, "a", &t0, &params()).unwrap();
    let b = measure(&c, "b", &t1, &params()).unwrap();
    let order = (a.l2_error / b.l2_error).log2();
    assert!(order >= 1.9, "L2 order {order}");
    assert!(
        b.residual_factor >= 10.0,
        "residual factor {}",
        b.residual_factor
    );
    assert!(
        b.flux_sum_relative < 1e-12,
        "flux sum {}",
        b.flux_sum_relative
    );
}

/// The partition's work model counts the hierarchy's cells from the tree alone; on
/// an adapted band with four level jumps the count is exact (a cell of a coarse level
/// is owned by the leaf at its lower corner, so the counts partition the cells).
#[test]
fn hierarchy_cells_count_the_levels_exactly() {
    let c = Comm::Serial;
    let tree = shell_mesh(2);
    let part = Partition::uniform(&tree, 1);
    let beta = |_: [f64; 3]| 1.0;
    let problem = problem(&beta, 0.0, Side::Neumann);
    let mg = Multigrid::new(&c, &tree, &part, &problem, Params::default());
    let depth = tree.max_level();
    let predicted: u64 = tree
        .leaves()
        .iter()
        .map(|&k| hierarchy_cells(k, depth) as u64)
        .sum();
    assert_eq!(predicted, mg.owned_cells() as u64);
    assert!(mg.owned_cells() > tree.len() + tree.len() / 8);
}

#[test]
fn fluxes_telescope_across_level_jumps() {
    let c = Comm::Serial;
    let tree = shell_mesh(2);
    let part = Partition::uniform(&tree, 1);
    let beta = |x: [f64; 3]| 1.0 + x[0] * x[1] + 0.5 * x[2];
    let problem = problem(&beta, 0.0, Side::Neumann);
    let mut mg = Multigrid::new(&c, &tree, &part, &problem, Params::default());
    let phi: Vec<f64> = (0..tree.len())
        .map(|i| {
            let x = tree.centre(i);
            (7.0 * x[0]).sin() + x[1] * x[2] * x[2]
        })
        .collect();
    let a = mg.apply(&c, &phi);
    let net: f64 = (0..tree.len()).map(|i| tree.cell_volume(i) * a[i]).sum();
    let scale: f64 = (0..tree.len())
        .map(|i| (tree.cell_volume(i) * a[i]).abs())
        .sum();
    assert!(net.abs() <= 1e-13 * scale, "net flux {net} of {scale}");
}

#[test]
fn dirichlet_solution_matches_exact() {
    // φ = sin πx sin πy sin πz vanishes on the walls; ∇²φ = −3π²φ
    use std::f64::consts::PI;
    let c = Comm::Serial;
    let mut errs = Vec::new();
    for l in [4u8, 5] {
        let tree = Tree::uniform(Domain::unit_cube(), l);
        let part = Partition::uniform(&tree, 1);
        let beta = |_x: [f64; 3]| 1.0;
        let problem = problem(&beta, 0.0, Side::Dirichlet);
        let mut mg = Multigrid::new(&c, &tree, &part, &problem, params());
        let ex = |x: [f64; 3]| (PI * x[0]).sin() * (PI * x[1]).sin() * (PI * x[2]).sin();
        let f: Vec<f64> = (0..tree.len())
            .map(|i| -3.0 * PI * PI * ex(tree.centre(i)))
            .collect();
        let mut x = vec![0.0; tree.len()];
        mg.solve(&c, &f, &mut x).unwrap();
        let e = (0..tree.len())
            .map(|i| (x[i] - ex(tree.centre(i))).abs())
            .fold(0.0, f64::max);
        errs.push(e);
    }
    let order = (errs[0] / errs[1]).log2();
    assert!(order >= 1.8, "Dirichlet max-norm order {order}");
}

#[test]
fn non_convergence_is_an_error_with_numbers() {
    let c = Comm::Serial;
    let tree = Tree::uniform(Domain::unit_cube(), 4);
    let part = Partition::uniform(&tree, 1);
    let beta = |_x: [f64; 3]| 1.0;
    let problem = problem(&beta, 0.0, Side::Dirichlet);
    let mut mg = Multigrid::new(
        &c,
        &tree,
        &part,
        &problem,
        Params {
            tolerance: 1e-14,
            max_cycles: 1,
            ..Params::default()
        },
    );
    let f = vec![1.0; tree.len()];
    let mut x = vec![0.0; tree.len()];
    let err = mg.solve(&c, &f, &mut x).unwrap_err().to_string();
    assert!(
        err.contains("did not converge") && err.contains("1 cycles"),
        "{err}"
    );
}

/// A Helmholtz problem whose shift dominates (λ = −6/(0.3 h²) on the finest cells,
/// as in the viscous Crank–Nicolson solve of a flow at Re ≳ 100) on the adapted
/// shell band with its level jumps: the smoothing-only solve (`Params::smooth_only`)
/// and the V-cycles solve the same discrete system, so they must agree to the
/// tolerance; the sweeps get there in a few passes.
#[test]
fn a_dominant_shift_is_solved_by_sweeps_to_the_v_cycles_answer() {
    use std::f64::consts::PI;
    let c = Comm::Serial;
    let tree = shell_mesh(2);
    let part = Partition::uniform(&tree, 1);
    let finest = tree.cells_per_level().iter().rposition(|&n| n > 0).unwrap();
    let h = 1.0 / (1u64 << finest) as f64;
    let lambda = -6.0 / (0.3 * h * h);
    let beta = |_x: [f64; 3]| 1.0;
    let problem = problem(&beta, lambda, Side::Neumann);
    let ex =
        |x: [f64; 3]| (2.0 * PI * x[0]).cos() * (2.0 * PI * x[1]).cos() * (2.0 * PI * x[2]).cos();
    let f: Vec<f64> = (0..tree.len())
        .map(|i| (lambda - 12.0 * PI * PI) * ex(tree.centre(i)))
        .collect();
    let solve = |smooth_only: f64| {
        let p = Params {
            tolerance: 1e-10,
            smooth_only,
            ..Params::default()
        };
        let mut mg = Multigrid::new(&c, &tree, &part, &problem, p);
        let mut x = vec![0.0; tree.len()];
        let st = mg.solve(&c, &f, &mut x).unwrap();
        (x, st)
    };
    let (sweeps, st_s) = solve(1.0);
    let (vcycles, st_v) = solve(0.0);
    let scale = vcycles.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    let diff = sweeps
        .iter()
        .zip(&vcycles)
        .fold(0.0, |m: f64, (a, b)| m.max((a - b).abs()));
    assert!(
        diff <= 1e-8 * scale,
        "sweeps against V-cycles: {diff} of {scale}"
    );
    assert!(st_s.cycles <= 10, "{} passes of sweeps", st_s.cycles);
    assert!(st_v.cycles >= 1);
}

/// A domain of 5 × 5 × 18 roots (the fluidized beds'): its root level (450
/// cells) is solved by LU factors, not sweeps (`multigrid::coarse`). Against
/// exact solutions: φ = cos(2πx/5) cos(2πy/5) sin(πz/18) with periodic x, y,
/// Dirichlet at z = 0 and 18, ∇²φ = −π²(8/25 + 1/324)φ, second order between
/// two meshes; and the same φ's x, y part with zero-flux z walls (singular,
/// λ = 0: the solution of zero mean), second order too; V-cycles divide the
/// residual by at least 10 each on average in both, as with the sweeps.
#[test]
fn many_roots_are_solved_directly_at_second_order() {
    use std::f64::consts::PI;
    let c = Comm::Serial;
    for dirichlet in [true, false] {
        let mut errs = Vec::new();
        for l in [1u8, 2] {
            let dom = Domain::new([5, 5, 18], [0.0; 3], 1.0, [true, true, false]).unwrap();
            let tree = Tree::uniform(dom, l);
            let part = Partition::uniform(&tree, 1);
            let beta = |_x: [f64; 3]| 1.0;
            let side = if dirichlet {
                Side::Dirichlet
            } else {
                Side::Neumann
            };
            let problem = problem(&beta, 0.0, side);
            let mut mg = Multigrid::new(&c, &tree, &part, &problem, params());
            let k2 = 8.0 * PI * PI / 25.0;
            let ex = |x: [f64; 3]| {
                let xy = (2.0 * PI * x[0] / 5.0).cos() * (2.0 * PI * x[1] / 5.0).cos();
                if dirichlet {
                    xy * (PI * x[2] / 18.0).sin()
                } else {
                    xy * (PI * x[2] / 18.0).cos()
                }
            };
            let lap = k2 + PI * PI / 324.0;
            let f: Vec<f64> = (0..tree.len()).map(|i| -lap * ex(tree.centre(i))).collect();
            let mut x = vec![0.0; tree.len()];
            let st = mg.solve(&c, &f, &mut x).unwrap();
            assert!(
                st.mean_reduction() >= 10.0,
                "dirichlet {dirichlet}, level {l}: factors {:?}",
                st.factors
            );
            let e = (0..tree.len())
                .map(|i| (x[i] - ex(tree.centre(i))).abs())
                .fold(0.0, f64::max);
            errs.push(e);
        }
        let order = (errs[0] / errs[1]).log2();
        assert!(
            order >= 1.8,
            "dirichlet {dirichlet}: max-norm order {order} ({errs:?})"
        );
    }
}
