//! Property tests of the linear octree (exact invariants, no tolerances but round-off):
//! random refine/coarsen sequences keep the strict Morton order, an exact cover of
//! the domain (total volume in integer units), 2:1 balance across faces, edges,
//! corners and periodic sides, symmetric neighbour relations, and a conserved field
//! integral through every adapt.

use octograin::octree::refine::LevelBounds;
use octograin::octree::{Domain, Fields, Mark, Neighbour, Tree};
use proptest::prelude::*;

fn domain(kind: u8) -> Domain {
    match kind % 3 {
        0 => Domain::new([1, 1, 1], [0.0; 3], 1.0, [false; 3]).unwrap(),
        1 => Domain::new([2, 1, 1], [-1.0, 0.0, 0.0], 0.5, [true, false, true]).unwrap(),
        _ => Domain::new([1, 1, 3], [0.0; 3], 1.0, [true, true, true]).unwrap(),
    }
}

fn integral(tree: &Tree, v: &[f64]) -> f64 {
    (0..tree.len()).map(|i| v[i] * tree.cell_volume(i)).sum()
}

/// Marks from a seed: a hashed decision per leaf key, so sequences are reproducible.
fn marks(tree: &Tree, seed: u64, p_refine: u64, p_coarsen: u64) -> Vec<Mark> {
    tree.leaves()
        .iter()
        .map(|k| {
            let h = (k.0 ^ seed).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
            let r = h % 100;
            if r < p_refine {
                Mark::Refine
            } else if r < p_refine + p_coarsen {
                Mark::Coarsen
            } else {
                Mark::Keep
            }
        })
        .collect()
}

fn check_neighbour_symmetry(tree: &Tree) {
    for i in 0..tree.len() {
        for f in 0..6 {
            let back = f ^ 1;
            match tree.face_neighbour(i, f) {
                Neighbour::Boundary => {}
                Neighbour::Leaf(j) => {
                    // j sees i (same level) or sees i among four finer cells
                    match tree.face_neighbour(j, back) {
                        Neighbour::Leaf(k) => assert_eq!(k, i, "leaf {i} face {f}"),
                        Neighbour::Finer(ks) => assert!(ks.contains(&i), "leaf {i} face {f}"),
                        Neighbour::Boundary => panic!("asymmetric boundary at {i} face {f}"),
                    }
                }
                Neighbour::Finer(js) => {
                    for j in js {
                        assert_eq!(tree.face_neighbour(j, back), Neighbour::Leaf(i));
                        assert_eq!(tree.level(j), tree.level(i) + 1);
                    }
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn adapt_sequences_keep_invariants(kind in 0u8..3, seeds in proptest::collection::vec(any::<u64>(), 1..5), p in 5u64..30, q in 10u64..60) {
        let mut tree = Tree::uniform(domain(kind), 1);
        let mut fields = Fields::new();
        let v: Vec<f64> = (0..tree.len()).map(|i| { let c = tree.centre(i); (3.0 * c[0]).sin() + c[1] * c[2] + 2.0 }).collect();
        let total = integral(&tree, &v);
        fields.insert("phi", v);
        for (n, s) in seeds.iter().enumerate() {
            let m = marks(&tree, *s, p, if n == 0 { 0 } else { q });
            let old = tree.clone();
            let remap = tree.adapt(&m, LevelBounds { min: 0, max: 5 });
            fields = fields.remap(&old, &tree, &remap);
            prop_assert!(tree.validate().is_ok(), "{:?}", tree.validate());
            let now = integral(&tree, fields.get("phi").unwrap());
            prop_assert!((now - total).abs() <= 1e-13 * total.abs() * (n as f64 + 1.0), "integral {now} vs {total}");
        }
        check_neighbour_symmetry(&tree);
        check_search_from_any_leaf(&tree, seeds[0]);
    }
}

/// Exact: the outward search from any starting leaf finds the leaf the binary
/// search over all leaves finds (the leaves are sorted and cover the domain).
fn check_search_from_any_leaf(tree: &Tree, seed: u64) {
    let n = tree.len();
    for i in 0..n {
        let p = tree.key(i).child(7).position();
        let mut h = seed ^ (i as u64);
        for _ in 0..4 {
            h = h.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
            let near = (h >> 33) as usize % n;
            assert_eq!(tree.leaf_containing_from(p, near), tree.leaf_containing(p));
        }
        assert_eq!(tree.leaf_containing_from(p, 0), i);
        assert_eq!(tree.leaf_containing_from(p, n - 1), i);
    }
}

/// Expected: coarsening everything that may be coarsened returns the uniform tree.
#[test]
fn refine_then_coarsen_returns_to_uniform() {
    let mut tree = Tree::uniform(Domain::unit_cube(), 2);
    tree.refine_where(6, |k| {
        let d = Domain::unit_cube();
        let c = d.cell_centre(k);
        let r = ((c[0] - 0.5).powi(2) + (c[1] - 0.5).powi(2) + (c[2] - 0.5).powi(2)).sqrt();
        (r - 0.3).abs() < d.cell_size(k.level())
    });
    tree.validate().unwrap();
    assert!(tree.max_level() == 6 && tree.len() > 64);
    for _ in 0..6 {
        let m = vec![Mark::Coarsen; tree.len()];
        tree.adapt(&m, LevelBounds { min: 2, max: 6 });
        tree.validate().unwrap();
    }
    assert_eq!(tree.len(), 64);
}

/// Expected: across a periodic side the 2:1 rule holds as if the domain wrapped.
#[test]
fn balance_holds_through_periodic_sides() {
    let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true; 3]).unwrap();
    let mut tree = Tree::uniform(d.clone(), 2);
    // refine deeply at the corner (0,0,0): its periodic images are the other 7 corners
    tree.refine_where(7, |k| k.anchor() == [0, 0, 0]);
    tree.validate().unwrap();
    let far = tree.leaf_at([d.units(0) - 1, d.units(1) - 1, d.units(2) - 1]);
    assert!(
        tree.level(far) >= 6,
        "the opposite corner touches the refined corner through the periodic wrap"
    );
}
