//! `dlmfd.refine.boundary_layer_cells` (`dlmfd::BoundaryLayer`): the surface
//! level is the coarsest L with root size / 2^L ≤ δ/N, δ = d Re^(−1/2) (the
//! laminar boundary-layer thickness, Schlichting & Gersten 2000, ch. 2; the
//! constant 1 from Homann's 1936 stagnation-point layer, in the file's
//! header), never coarser than `cells_per_diameter`'s; the shell is 2δ wide;
//! the wake keeps `cells_per_diameter`'s level. Reference: that rule in closed
//! form, L = max(floor, ⌈log2(root N √Re / d)⌉), on values away from a tie;
//! and, for the option off, the case without the key.

use octograin::setup::from_text;

/// A fixed sphere of diameter `d` in a stream U = 1 through a box of one root
/// of side `root` (level 2 far away), ν = U d / `re`, the surface at
/// `cells_per_d` and `extra` appended to `[dlmfd.refine]`.
fn case(root: f64, d: f64, re: f64, cells_per_d: u32, extra: &str) -> String {
    let nu = d / re;
    let c = 0.5 * root;
    format!(
        r#"version = 1
[domain]
roots = [1, 1, 1]
root_size = {root:?}
[mesh]
level = 2
[flow]
nu = {nu:?}
end_time = 1.0
initial = "uniform"
velocity = [1.0, 0.0, 0.0]
[flow.sides]
x_lo = {{ type = "inlet", velocity = [1.0, 0.0, 0.0] }}
x_hi = {{ type = "outflow" }}
y_lo = {{ type = "free_slip" }}
y_hi = {{ type = "free_slip" }}
z_lo = {{ type = "free_slip" }}
z_hi = {{ type = "free_slip" }}
[dlmfd]
fluid_density = 1.0
[dlmfd.refine]
cells_per_diameter = {cells_per_d}
{extra}
[[dlmfd.particles]]
shape = "sphere"
diameter = {d:?}
density = 1.0
centre = [{c:?}, {c:?}, {c:?}]
motion = "fixed"
"#
    )
}

#[test]
fn the_surface_level_is_the_coarsest_with_n_cells_across_d_over_root_re() {
    // (root, d, Re, cells per d, N): root N √Re / d = 35.8, 160, 138.6, 506,
    // 45.3, 113.1 — none a power of two, so the ceiling is not a tie
    for (root, d, re, cpd, n) in [
        (8.0, 1.0, 20.0, 16, 1),
        (8.0, 1.0, 100.0, 16, 2),
        (8.0, 1.0, 300.0, 16, 1),
        (8.0, 1.0, 1000.0, 16, 2),
        (1.0, 0.25, 8.0, 8, 4),
        (1.0, 0.125, 200.0, 8, 1),
    ] {
        let text = case(root, d, re, cpd, &format!("boundary_layer_cells = {n}"));
        let s = from_text(&text, "bl.toml", |_| {}).unwrap();
        let floor = (root * cpd as f64 / d).log2().round() as u8;
        let closed = (root * n as f64 * f64::sqrt(re) / d).log2().ceil() as u8;
        let want = floor.max(closed);
        let at = format!("root {root}, d {d}, Re {re}, {cpd} cells/d, N {n}");
        assert_eq!(s.refine.max_level, want, "{at}");
        // the smallest: h at the level is within δ/N, one level coarser is not
        let (h, delta) = (root / f64::powi(2.0, want as i32), d / re.sqrt());
        assert!(h <= delta / n as f64, "{at}");
        assert!(want == floor || 2.0 * h > delta / n as f64, "{at}");
        // the shell: 2δ, never below the default 3 surface cells
        assert_eq!(s.refine.shell, f64::max(3.0, 2.0 * delta / h), "{at}");
        // the wake at cells_per_diameter's level
        assert_eq!(s.adapt.wavelet_max_level, floor, "{at}");
        assert_eq!(s.adapt.max_level, want, "{at}");
    }
}

#[test]
fn the_option_off_leaves_the_mesh_unchanged() {
    // the default (the key left out) against the key written as 0, and a rule
    // that asks for no more than cells_per_diameter gives (Re 200, N 1,
    // 16 cells/d: h = d/16 ≤ δ = d/14.1, and 2δ = 2.26 h below the shell of 3)
    let without = case(8.0, 1.0, 200.0, 16, "");
    let base = from_text(&without, "bl.toml", |_| {}).unwrap();
    let tree = |s: &octograin::dlmfd::Setup| {
        s.refine
            .initial_tree(&s.domain, &s.particles)
            .leaves()
            .to_vec()
    };
    let leaves = tree(&base);
    for extra in ["boundary_layer_cells = 0", "boundary_layer_cells = 1"] {
        let s = from_text(&case(8.0, 1.0, 200.0, 16, extra), "bl.toml", |_| {}).unwrap();
        assert_eq!(s.refine.max_level, base.refine.max_level, "{extra}");
        assert_eq!(s.refine.shell, base.refine.shell, "{extra}");
        assert_eq!(s.refine.grading, base.refine.grading, "{extra}");
        assert_eq!(s.adapt.max_level, base.adapt.max_level, "{extra}");
        assert_eq!(
            s.adapt.wavelet_max_level, base.adapt.wavelet_max_level,
            "{extra}"
        );
        assert!(tree(&s) == leaves, "{extra}: another starting mesh");
    }
}

#[test]
fn a_case_without_a_speed_names_the_key() {
    // reference: the key's rule (keys.rs): a speed U > 0 is needed for Re
    let text = case(8.0, 1.0, 100.0, 16, "boundary_layer_cells = 2")
        .replace(
            "type = \"inlet\", velocity = [1.0, 0.0, 0.0]",
            "type = \"no_slip\"",
        )
        .replace("type = \"outflow\"", "type = \"no_slip\"");
    let Err(e) = from_text(&text, "bl.toml", |_| {}) else {
        panic!("a case without a speed was accepted");
    };
    let e = e.to_string();
    assert!(e.contains("dlmfd.refine.boundary_layer_cells"), "{e}");
    assert!(e.contains("U = 0"), "{e}");
}
