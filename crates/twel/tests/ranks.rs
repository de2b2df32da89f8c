//! Rank-count invariance of the projection (reference: exact — the partition
//! must not change what is deposited or read, only who computes it): every rank
//! computes the one-rank answer with `Comm::Serial` and all grains, then the
//! distributed one with the world and its share of the grains (grain i on rank
//! i mod n, held in reverse order); the owned leaves' solid fraction and force
//! density, each grain's velocity and solid fraction read back, and the global
//! sums of solid volume and force must have the same bits (`to_bits`): a leaf
//! adds its grains' contributions in global-id order and the global sums are
//! the order-independent ones of `parallel::reduce`. The sums must also conserve
//! the solid volume and the force to 1e-12. `cargo test` runs it on one rank,
//! tests/mpi/twel_ranks.sh on two and three.

use octograin_twel::projection::{
    DiffusionStats, Kernel, Mesh, Particles, Projection, ProjectionParams,
};
use octree::{Domain, Tree};
use parallel::{reduce, Comm, Partition};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type Vec3 = [f64; 3];

fn tree() -> Tree {
    let dom = Domain::new([2, 1, 1], [0.0; 3], 1.0, [true, false, false]).unwrap();
    let mut t = Tree::uniform(dom.clone(), 2);
    t.refine_where(5, move |k| {
        let c = dom.cell_centre(k);
        (c[0] - 0.15).powi(2) + (c[1] - 0.5).powi(2) + (c[2] - 0.1).powi(2) < 0.09
    });
    t
}

fn field(x: Vec3) -> Vec3 {
    [(3.0 * x[0]).sin() + x[2], x[1] * x[1], (x[0] * x[2]).cos()]
}

fn same(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "{what} [{i}]: {x:e} vs {y:e}");
    }
}

fn main() {
    let (world, _guard) = Comm::init();
    let (rank, size) = (world.rank(), world.size());
    let tree = tree();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let n = 120;
    let x: Vec<Vec3> = (0..n)
        .map(|_| [2.0 * rng.random::<f64>() - 0.05, rng.random(), rng.random()])
        .collect();
    let d: Vec<f64> = (0..n).map(|_| 0.04 + 0.16 * rng.random::<f64>()).collect();
    let f: Vec<Vec3> = (0..n)
        .map(|_| std::array::from_fn(|_| rng.random::<f64>() - 0.5))
        .collect();
    let ids: Vec<u64> = (0..n as u64).collect();
    // another order than the one-rank call's, so the test sees the order of arrival
    let mine: Vec<usize> = (0..n).rev().filter(|i| i % size == rank).collect();
    let (xm, dm, fm, idm): (Vec<Vec3>, Vec<f64>, Vec<Vec3>, Vec<u64>) = (
        mine.iter().map(|&i| x[i]).collect(),
        mine.iter().map(|&i| d[i]).collect(),
        mine.iter().map(|&i| f[i]).collect(),
        mine.iter().map(|&i| ids[i]).collect(),
    );
    let serial = Comm::Serial;
    let part1 = Partition::uniform(&tree, 1);
    let part = Partition::by_work(&tree, size, |_| 0.0);
    let (lo, hi) = part.range(tree.leaves(), rank);
    let one = Mesh {
        comm: &serial,
        tree: &tree,
        part: &part1,
    };
    let many = Mesh {
        comm: &world,
        tree: &tree,
        part: &part,
    };
    let all = Particles {
        position: &x,
        diameter: &d,
        id: &ids,
    };
    let own = Particles {
        position: &xm,
        diameter: &dm,
        id: &idm,
    };
    let u_all: Vec<Vec3> = (0..tree.len()).map(|i| field(tree.centre(i))).collect();
    for kernel in [
        Kernel::BoundingCube,
        Kernel::Gaussian {
            sigma: 1.5,
            steps: 3,
        },
        Kernel::GaussianExplicit { sigma: 1.5 },
    ] {
        let params = ProjectionParams {
            kernel,
            diameter: 0.1,
            tolerance: 1e-13,
        };
        let mut st = DiffusionStats::default();
        let mut p1 = Projection::new(one, params).unwrap();
        let s1 = p1.shares(&tree, &all).unwrap();
        let phi1 = p1.solid_fraction(one, &all, &s1, &mut st).unwrap();
        let f1 = p1.force_density(one, &s1, &f, &mut st).unwrap();
        let u1 = p1.interpolate(one, &s1, &u_all, &mut st).unwrap();
        let r1 = p1.read(one, &s1, &phi1, 1, &mut st).unwrap();

        let mut pn = Projection::new(many, params).unwrap();
        let sn = pn.shares(&tree, &own).unwrap();
        let phin = pn.solid_fraction(many, &own, &sn, &mut st).unwrap();
        let fnn = pn.force_density(many, &sn, &fm, &mut st).unwrap();
        let un = pn.interpolate(many, &sn, &u_all[lo..hi], &mut st).unwrap();
        let rn = pn.read(many, &sn, &phin, 1, &mut st).unwrap();

        same(&phin, &phi1[lo..hi], &format!("{kernel:?} solid fraction"));
        let flat = |v: &[Vec3]| v.iter().flatten().copied().collect::<Vec<f64>>();
        same(
            &flat(&fnn),
            &flat(&f1[lo..hi]),
            &format!("{kernel:?} force density"),
        );
        let u1m: Vec<Vec3> = mine.iter().map(|&i| u1[i]).collect();
        same(&flat(&un), &flat(&u1m), &format!("{kernel:?} velocity"));
        let r1m: Vec<f64> = mine.iter().map(|&i| r1[i]).collect();
        same(&rn, &r1m, &format!("{kernel:?} solid fraction read"));

        let vp: f64 = d
            .iter()
            .map(|d| std::f64::consts::PI * d.powi(3) / 6.0)
            .sum();
        let vs = reduce::sum_by(&world, hi - lo, |l| phin[l] * tree.cell_volume(lo + l));
        let vs1 = reduce::sum_by(&serial, tree.len(), |l| phi1[l] * tree.cell_volume(l));
        same(&[vs], &[vs1], &format!("{kernel:?} solid volume"));
        assert!(
            (vs - vp).abs() <= 1e-12 * vp,
            "{kernel:?}: solid volume {vs} vs {vp}"
        );
        for a in 0..3 {
            let fp: f64 = f.iter().map(|v| v[a]).sum();
            let fc = reduce::sum_by(&world, hi - lo, |l| fnn[l][a] * tree.cell_volume(lo + l));
            let fc1 = reduce::sum_by(&serial, tree.len(), |l| f1[l][a] * tree.cell_volume(l));
            same(&[fc], &[fc1], &format!("{kernel:?} force sum {a}"));
            assert!(
                (fp - fc).abs() <= 1e-12 * n as f64,
                "{kernel:?} axis {a}: {fp} vs {fc}"
            );
        }
    }
    if world.is_root() {
        println!("twel ranks: projection on {size} rank(s) has the bits of one rank");
    }
}
