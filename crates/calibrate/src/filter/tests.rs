use super::*;
use octree::Domain;
use twel::projection::Kernel;

fn unit_tree(level: u8) -> Tree {
    let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true; 3]).unwrap();
    Tree::uniform(d, level)
}

fn params(level: u8, d: Real) -> FilterParams {
    FilterParams {
        level,
        projection: ProjectionParams {
            kernel: Kernel::BoundingCube,
            diameter: d,
            tolerance: 1e-10,
        },
        samples: 4,
    }
}

/// Exact (the kernel's conservation and its read of a uniform field,
/// `twel::projection`): with the whole periodic box one meso cell, ε_p is
/// 1 − Σ V_q / V, and a uniform u is read as itself at every particle.
#[test]
fn one_meso_cell_gives_the_box_fraction_and_a_uniform_velocity() {
    let tree = unit_tree(4);
    let comm = Comm::Serial;
    let part = Partition::uniform(&tree, 1);
    let n = tree.len();
    let (ux, uy, uz) = (vec![0.3; n], vec![-0.1; n], vec![0.0; n]);
    let centre = [[0.3, 0.4, 0.5], [0.8, 0.1, 0.9]];
    let diameter = [0.3, 0.25];
    let s = Spheres {
        centre: &centre,
        diameter: &diameter,
    };
    let m = Micro {
        comm: &comm,
        tree: &tree,
        part: &part,
        u: [&ux, &uy, &uz],
    };
    let f = filter(&m, &s, &params(0, 0.3)).unwrap();
    let exact = 1.0 - (sphere_volume(0.3) + sphere_volume(0.25));
    for p in 0..2 {
        assert!((f.eps[p] - exact).abs() < 1e-12, "{} {exact}", f.eps[p]);
        assert!((f.u[p][0] - 0.3).abs() < 1e-12 && (f.u[p][1] + 0.1).abs() < 1e-12);
    }
}

/// The geometric ε_C of the sub-samples against the exact 1 − π d³/6 of a
/// sphere inside one cell: 16³ leaves × 4³ samples is a lattice of spacing
/// 1/64, whose count of points in a ball of radius R = 16 spacings is off by
/// O(R^{3/2}) ≈ 64 of 17,157 (the lattice-point problem): 1 % of the sphere.
#[test]
fn the_sub_samples_measure_the_sphere() {
    let tree = unit_tree(4);
    let comm = Comm::Serial;
    let part = Partition::uniform(&tree, 1);
    let n = tree.len();
    let z = vec![0.0; n];
    let centre = [[0.51, 0.47, 0.5]];
    let diameter = [0.5];
    let s = Spheres {
        centre: &centre,
        diameter: &diameter,
    };
    let m = Micro {
        comm: &comm,
        tree: &tree,
        part: &part,
        u: [&z, &z, &z],
    };
    let f = filter(&m, &s, &params(0, 0.5)).unwrap();
    let solid = 1.0 - f.eps_cells[0];
    let exact = sphere_volume(0.5);
    assert!(((solid - exact) / exact).abs() < 0.01, "{solid} {exact}");
}

/// A width the tree cannot carry is refused, naming the widths it can.
#[test]
fn widths_the_tree_cannot_carry_are_refused() {
    let tree = unit_tree(3);
    assert_eq!(level_of(&tree, 0.25).unwrap(), 2);
    assert_eq!(level_of(&tree, 1.0).unwrap(), 0);
    for w in [0.3, 1.0 / 16.0, 2.0, -1.0, Real::NAN] {
        let e = level_of(&tree, w).unwrap_err();
        assert!(e.to_string().contains("1, 0.5, 0.25, 0.125"), "{e}");
    }
}
