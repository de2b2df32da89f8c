//! The projection's identities on one rank: conservation of the solid volume
//! (Σ φ V = Σ V_p) and of the force (Σ F_p = Σ f V) to round-off on uniform and
//! adapted trees, across a periodic side and against walls, for both kernels;
//! exact reads of a uniform field; the read as the deposit's adjoint; the
//! Gaussian's second moment (exact identities, and σ² to the cube's quadrature).

use super::*;
use octree::Domain;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// 2 × 1 × 1 roots of side 1, periodic along x, walls on y and z.
fn domain() -> Domain {
    Domain::new([2, 1, 1], [0.0; 3], 1.0, [true, false, false]).unwrap()
}

fn uniform() -> Tree {
    Tree::uniform(domain(), 3)
}

/// Levels 2 to 5 around a ball near the wall z = 0 and the periodic side x = 0.
fn adapted() -> Tree {
    let mut t = Tree::uniform(domain(), 2);
    let dom = domain();
    t.refine_where(5, move |k| {
        let c = dom.cell_centre(k);
        let r2 = (c[0] - 0.15).powi(2) + (c[1] - 0.5).powi(2) + (c[2] - 0.1).powi(2);
        r2 < 0.3f64.powi(2)
    });
    assert!(t.cells_per_level().iter().filter(|&&n| n > 0).count() >= 4);
    t
}

/// Random grains plus grains across the periodic side, on and near walls, in a corner.
fn grains() -> (Vec<Vec3>, Vec<Real>) {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut x: Vec<Vec3> = (0..60)
        .map(|_| [2.0 * rng.random::<Real>(), rng.random(), rng.random()])
        .collect();
    let mut d: Vec<Real> = (0..60)
        .map(|_| 0.04 + 0.16 * rng.random::<Real>())
        .collect();
    for (p, dp) in [
        ([0.01, 0.5, 0.5], 0.15),
        ([1.995, 0.3, 0.6], 0.2),
        ([0.3, 0.5, 0.02], 0.18),
        ([0.5, 0.0, 0.5], 0.1),
        ([0.0, 0.99, 0.995], 0.2),
        ([-0.03, 0.04, 0.03], 0.12),
        ([2.2, 0.5, 1.0], 0.1),
    ] {
        x.push(p);
        d.push(dp);
    }
    (x, d)
}

/// Global ids 0..n.
fn ids(n: usize) -> Vec<u64> {
    (0..n as u64).collect()
}

fn params(kernel: Kernel) -> ProjectionParams {
    ProjectionParams {
        kernel,
        diameter: 0.1,
        tolerance: 1e-12,
    }
}

const KERNELS: [Kernel; 3] = [
    Kernel::BoundingCube,
    Kernel::Gaussian {
        sigma: 1.5,
        steps: 3,
    },
    Kernel::GaussianExplicit { sigma: 1.5 },
];

/// Exact identity: Σ_cells (1−ε) V = Σ_p V_p, i.e. Σ ε V + Σ V_p = V_domain, to
/// 1e-12 relative, on a uniform and an adapted tree, with grains across the
/// periodic side and folded at walls, for the bounding cube and the Gaussian.
#[test]
fn solid_volume_is_conserved() {
    let c = Comm::Serial;
    let (x, d) = grains();
    let g = Particles {
        position: &x,
        diameter: &d,
        id: &ids(x.len()),
    };
    let vp: Real = (0..g.len()).map(|i| g.volume(i)).sum();
    for tree in [uniform(), adapted()] {
        let part = Partition::uniform(&tree, 1);
        let mesh = Mesh {
            comm: &c,
            tree: &tree,
            part: &part,
        };
        for k in KERNELS {
            let mut p = Projection::new(mesh, params(k)).unwrap();
            let s = p.shares(&tree, &g).unwrap();
            for i in 0..g.len() {
                let w: Real = s.of(i).map(|e| e.1).sum();
                assert!((w - 1.0).abs() < 1e-14, "grain {i}: shares sum to {w}");
            }
            let mut st = DiffusionStats::default();
            let phi = p.solid_fraction(mesh, &g, &s, &mut st).unwrap();
            let sum: Real = (0..tree.len()).map(|i| phi[i] * tree.cell_volume(i)).sum();
            let eps_v: Real = (0..tree.len())
                .map(|i| (1.0 - phi[i]) * tree.cell_volume(i))
                .sum();
            assert!(
                (sum - vp).abs() <= 1e-12 * vp,
                "{k:?}, {} leaves: {sum} vs {vp}",
                tree.len()
            );
            assert!((eps_v + vp - tree.domain().volume()).abs() <= 1e-12 * tree.domain().volume());
            assert!(
                phi.iter().all(|&f| f > -1e-12),
                "{k:?}: a negative solid fraction"
            );
        }
    }
}

/// Exact identity: Σ_p F_p − Σ_cells f V = 0 (the fluid receives what the grains
/// lose) to 1e-12 of Σ|F_p|, both kernels, both trees.
#[test]
fn force_is_conserved() {
    let c = Comm::Serial;
    let (x, d) = grains();
    let g = Particles {
        position: &x,
        diameter: &d,
        id: &ids(x.len()),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let f: Vec<Vec3> = (0..g.len())
        .map(|_| std::array::from_fn(|_| rng.random::<Real>() - 0.5))
        .collect();
    let scale: Real = f.iter().flatten().map(|v| v.abs()).sum();
    for tree in [uniform(), adapted()] {
        let part = Partition::uniform(&tree, 1);
        let mesh = Mesh {
            comm: &c,
            tree: &tree,
            part: &part,
        };
        for k in KERNELS {
            let mut p = Projection::new(mesh, params(k)).unwrap();
            let s = p.shares(&tree, &g).unwrap();
            let fc = p
                .force_density(mesh, &s, &f, &mut DiffusionStats::default())
                .unwrap();
            for a in 0..3 {
                let grains: Real = f.iter().map(|v| v[a]).sum();
                let cells: Real = (0..tree.len())
                    .map(|i| fc[i][a] * tree.cell_volume(i))
                    .sum();
                assert!(
                    (grains - cells).abs() <= 1e-12 * scale,
                    "{k:?} axis {a}: {grains} vs {cells}"
                );
            }
        }
    }
}

/// Exact identity: a uniform field is read exactly at every grain (the shares sum
/// to one; the diffusion keeps constants), on the adapted tree.
#[test]
fn uniform_field_is_read_exactly() {
    let c = Comm::Serial;
    let (x, d) = grains();
    let g = Particles {
        position: &x,
        diameter: &d,
        id: &ids(x.len()),
    };
    let tree = adapted();
    let part = Partition::uniform(&tree, 1);
    let mesh = Mesh {
        comm: &c,
        tree: &tree,
        part: &part,
    };
    let u0 = [1.5, -0.25, 3.0];
    for k in KERNELS {
        let mut p = Projection::new(mesh, params(k)).unwrap();
        let s = p.shares(&tree, &g).unwrap();
        let u = p
            .interpolate(
                mesh,
                &s,
                &vec![u0; tree.len()],
                &mut DiffusionStats::default(),
            )
            .unwrap();
        for (i, ui) in u.iter().enumerate() {
            for a in 0..3 {
                assert!(
                    (ui[a] - u0[a]).abs() <= 1e-13 * u0[a].abs(),
                    "{k:?} grain {i}: {ui:?}"
                );
            }
        }
    }
}

/// The read is the deposit's adjoint: Σ_p F_p·u_p = Σ_cells V f·u, exactly for
/// the bounding cube on any tree; for the Gaussian on a uniform mesh (symmetric
/// fluxes) to the solves' tolerance.
#[test]
fn read_is_the_adjoint_of_the_deposit() {
    let c = Comm::Serial;
    let (x, d) = grains();
    let g = Particles {
        position: &x,
        diameter: &d,
        id: &ids(x.len()),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let f: Vec<Vec3> = (0..g.len())
        .map(|_| std::array::from_fn(|_| rng.random::<Real>() - 0.5))
        .collect();
    for (tree, kernels) in [(adapted(), &KERNELS[..1]), (uniform(), &KERNELS[..])] {
        let part = Partition::uniform(&tree, 1);
        let mesh = Mesh {
            comm: &c,
            tree: &tree,
            part: &part,
        };
        let u: Vec<Vec3> = (0..tree.len())
            .map(|i| {
                let x = tree.centre(i);
                [(3.0 * x[0]).sin() + x[2], x[1] * x[1], (x[0] * x[2]).cos()]
            })
            .collect();
        for &k in kernels {
            let mut p = Projection::new(mesh, params(k)).unwrap();
            let s = p.shares(&tree, &g).unwrap();
            let mut st = DiffusionStats::default();
            let fc = p.force_density(mesh, &s, &f, &mut st).unwrap();
            let up = p.interpolate(mesh, &s, &u, &mut st).unwrap();
            let grains: Real = (0..g.len()).map(|i| math::vec3::dot(f[i], up[i])).sum();
            let cells: Real = (0..tree.len())
                .map(|i| tree.cell_volume(i) * math::vec3::dot(fc[i], u[i]))
                .sum();
            let tol = if k == Kernel::BoundingCube {
                1e-13
            } else {
                1e-9
            };
            assert!(
                (grains - cells).abs() <= tol * grains.abs(),
                "{k:?}: {grains} vs {cells}"
            );
        }
    }
}

/// Second moment of the Gaussian of one grain in a closed box 12σ wide (h = d/2,
/// 48³ cells): per axis, exactly the starting cube's on the cell centres plus
/// 2τ = σ² − d²/12 (implicit steps on a uniform mesh: Σ V x² Lφ = Σ V φ L x²,
/// L x² = 2; the walls, 6σ away, reflect 8e-5 of it: the implicit steps'
/// kernel has tails ∝ e^(−r/√Δτ), heavier than the Gaussian's); and σ²
/// to within h²/4 (the cube's quadrature on the cell centres: the kernel width's
/// discretisation error).
#[test]
fn gaussian_second_moment_is_sigma_squared() {
    let c = Comm::Serial;
    let dom = Domain::new([3, 3, 3], [0.0; 3], 0.8, [false; 3]).unwrap();
    let tree = Tree::uniform(dom, 4);
    let h = tree.cell_size(0);
    let part = Partition::uniform(&tree, 1);
    let mesh = Mesh {
        comm: &c,
        tree: &tree,
        part: &part,
    };
    let (d, sigma) = (0.1, 2.0);
    let s2 = (sigma * d) * (sigma * d);
    for x0 in [[1.2, 1.2, 1.2], [1.2137, 1.19, 1.205]] {
        let x = [x0];
        let dd = [d];
        let g = Particles {
            position: &x,
            diameter: &dd,
            id: &ids(x.len()),
        };
        let moments = |phi: &[Real]| -> [Real; 3] {
            let m0: Real = (0..tree.len()).map(|i| phi[i] * tree.cell_volume(i)).sum();
            std::array::from_fn(|a| {
                (0..tree.len())
                    .map(|i| phi[i] * tree.cell_volume(i) * (tree.centre(i)[a] - x0[a]).powi(2))
                    .sum::<Real>()
                    / m0
            })
        };
        let mut bc = Projection::new(mesh, params(Kernel::BoundingCube)).unwrap();
        let s = bc.shares(&tree, &g).unwrap();
        let mut st = DiffusionStats::default();
        let m_bc = moments(&bc.solid_fraction(mesh, &g, &s, &mut st).unwrap());
        // the implicit kernel's tails reach the walls (8e-5 of the moment); the
        // explicit one's fall as a Gaussian's (a sum of n = 94 independent
        // steps): beyond 6σ lies erfc(6/√2)/2 = 1e-9 of the mass, which the
        // walls fold back at some 36σ², a few 1e-8 of the moment
        let schemes = [
            (Kernel::Gaussian { sigma, steps: 4 }, 2e-4),
            (Kernel::GaussianExplicit { sigma }, 1e-7),
        ];
        for (kernel, tol) in schemes {
            let mut gk = Projection::new(
                mesh,
                ProjectionParams {
                    kernel,
                    diameter: d,
                    tolerance: 1e-12,
                },
            )
            .unwrap();
            let mut st = DiffusionStats::default();
            let phi = gk.solid_fraction(mesh, &g, &s, &mut st).unwrap();
            let m_gk = moments(&phi);
            for a in 0..3 {
                let exact = m_bc[a] + s2 - d * d / 12.0;
                assert!(
                    (m_gk[a] - exact).abs() < tol * s2,
                    "{kernel:?} axis {a}: {} vs {exact}",
                    m_gk[a]
                );
                assert!(
                    (m_gk[a] - s2).abs() <= 0.25 * h * h,
                    "{kernel:?} axis {a}: {} vs σ² {s2}",
                    m_gk[a]
                );
            }
            match kernel {
                Kernel::Gaussian { .. } => {
                    assert!(st.solves == 4 && st.residual < 1e-11, "{st:?}")
                }
                _ => {
                    // n = ⌈2τ · 6/h²⌉ forward steps, each keeping a cell's own half:
                    // every weight positive, so no cell below zero
                    let tau = 0.5 * (s2 - d * d / 12.0);
                    let n = (2.0 * tau * 6.0 / (h * h)).ceil() as usize;
                    assert!(st.solves == 0 && st.steps == n, "{st:?}, n = {n}");
                    let low = phi.iter().fold(Real::INFINITY, |m, &v| m.min(v));
                    assert!(low >= 0.0, "smallest φ {low}");
                }
            }
        }
    }
}

/// Bad input is refused with its key, value and range.
#[test]
fn bad_input_is_refused() {
    let c = Comm::Serial;
    let tree = uniform();
    let part = Partition::uniform(&tree, 1);
    let mesh = Mesh {
        comm: &c,
        tree: &tree,
        part: &part,
    };
    let e = Projection::new(
        mesh,
        params(Kernel::Gaussian {
            sigma: 0.2,
            steps: 2,
        }),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("sigma = 0.2") && e.contains("0.2887"), "{e}");
    let p = Projection::new(mesh, params(Kernel::BoundingCube)).unwrap();
    let x = [[0.5, 1.2, 0.5]];
    let e = p
        .shares(
            &tree,
            &Particles {
                position: &x,
                diameter: &[0.1],
                id: &ids(x.len()),
            },
        )
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("particle 0") && e.contains("outside"), "{e}");
    let nan = [[Real::NAN, 0.5, 0.5]];
    let e = p.shares(
        &tree,
        &Particles {
            position: &nan,
            diameter: &[0.1],
            id: &ids(nan.len()),
        },
    );
    assert!(matches!(e, Err(ProjectionError::Outside { index: 0, .. })));
    let x = [[0.5, 0.5, 0.5]];
    let e = p
        .shares(
            &tree,
            &Particles {
                position: &x,
                diameter: &[1.5],
                id: &ids(x.len()),
            },
        )
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("diameter 1.5") && e.contains("shortest side 1"),
        "{e}"
    );
    let mut t2 = uniform();
    t2.refine_where(4, |k| {
        k.level() < 4 && k.root() == 0 && k.anchor() == [0, 0, 0]
    });
    let e = p
        .shares(
            &t2,
            &Particles {
                position: &x,
                diameter: &[0.1],
                id: &ids(x.len()),
            },
        )
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("tree changed"), "{e}");
}
