//! Unit tests of the case reader: defaults, every error kind, and that each error
//! points at the right file, line and key.

use super::*;

const MINIMAL: &str = "\
version = 1
[domain]
roots = [1, 1, 1]
root_size = 1.0
[mesh]
level = 3
";

/// Every key of the schema written out, with non-default values.
const FULL: &str = r#"
version = 1

[domain]
roots = [2, 1, 1]
root_size = 0.5
origin = [-1.0, 0.0, 0.0]
periodic = [true, true, true]

[mesh]
level = 2
max_level = 6

[[mesh.refine]]
shape = "sphere_shell"
centre = [0.5, 0.25, 0.25]
radius = 0.125
width = 0.03
velocity = [0.05, 0.0, 0.0]
level = 6

[[mesh.refine]]
shape = "sphere"
centre = [0.1, 0.1, 0.1]
radius = 0.05
level = 4

[[mesh.refine]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.2, 0.5, 0.5]
level = 3

[poisson]
problem = "manufactured"
boundary = "periodic"
beta = "variable"
lambda = -2.0
tolerance = 1e-6
max_cycles = 20
pre_smooth = 1
post_smooth = 0

[run]
steps = 10
dt = 0.5
adapt_every = 2

[output]
dir = "results"
every = 5
checkpoint_every = 10
name = "full_case"

[parallel]
ghost_depth = 2
threads = 2
"#;

/// A flow case with every `[flow]` key set.
/// Every `[flow]` key written out (also a good case of `tests/cases/good`).
const FULL_FLOW: &str = include_str!("../../../tests/cases/good/flow_every_key.toml");

fn err(text: &str) -> CaseError {
    match parse(text, "cases/t.toml") {
        Ok(case) => panic!("expected an error, parsed {case:?}"),
        Err(e) => e,
    }
}

/// MINIMAL with `line` appended to `section` (inserted after that section's header).
fn with(section: &str, line: &str) -> String {
    let header = format!("[{section}]\n");
    if MINIMAL.contains(&header) {
        MINIMAL.replacen(&header, &format!("{header}{line}\n"), 1)
    } else {
        format!("{MINIMAL}{header}{line}\n")
    }
}

fn assert_err(e: &CaseError, line: usize, key: &str, fragments: &[&str]) {
    let msg = e.to_string();
    assert_eq!(e.line(), Some(line), "line of: {msg}");
    assert_eq!(e.key(), Some(key), "key of: {msg}");
    assert!(
        msg.starts_with(&format!("cases/t.toml:{line}: ")),
        "file:line prefix of: {msg}"
    );
    for f in fragments {
        assert!(msg.contains(f), "{msg:?} should contain {f:?}");
    }
}

#[test]
fn minimal_case_gets_the_documented_defaults() {
    let c = parse(MINIMAL, "cases/demo.toml").unwrap();
    assert_eq!(c.version, 1);
    assert_eq!(c.domain.roots, [1, 1, 1]);
    assert_eq!(c.domain.origin, [0.0; 3]);
    assert_eq!(c.domain.periodic, [false; 3]);
    assert_eq!(
        (c.mesh.level, c.mesh.max_level),
        (3, 3),
        "max_level defaults to level"
    );
    assert!(c.mesh.refine.is_empty());
    assert_eq!(c.poisson, PoissonSpec::default());
    assert_eq!(c.poisson.boundary, Boundary::Neumann);
    assert_eq!(c.poisson.tolerance, 1e-9);
    assert_eq!(
        (
            c.poisson.max_cycles,
            c.poisson.pre_smooth,
            c.poisson.post_smooth
        ),
        (50, 2, 3)
    );
    assert_eq!((c.run.steps, c.run.dt, c.run.adapt_every), (1, 0.1, 1));
    assert_eq!(
        (
            c.output.dir.as_str(),
            c.output.every,
            c.output.checkpoint_every
        ),
        ("out", 1, 0)
    );
    assert_eq!(
        c.output.name, "demo",
        "output.name defaults to the file stem"
    );
    assert_eq!((c.parallel.ghost_depth, c.parallel.threads), (1, 0));
}

#[test]
fn full_case_reads_every_key() {
    let c = parse(FULL, "full.toml").unwrap();
    assert_eq!(c.domain.roots, [2, 1, 1]);
    assert_eq!(c.domain.origin, [-1.0, 0.0, 0.0]);
    assert_eq!(c.mesh.max_level, 6);
    assert_eq!(c.mesh.refine.len(), 3);
    assert_eq!(
        c.mesh.refine[0].region,
        Region::SphereShell {
            centre: [0.5, 0.25, 0.25],
            radius: 0.125,
            width: 0.03
        }
    );
    assert_eq!(c.mesh.refine[0].velocity, [0.05, 0.0, 0.0]);
    assert_eq!(
        c.mesh.refine[1].region,
        Region::Sphere {
            centre: [0.1; 3],
            radius: 0.05
        }
    );
    assert_eq!(
        c.mesh.refine[1].velocity, [0.0; 3],
        "velocity defaults to rest"
    );
    assert_eq!(
        c.mesh.refine[2].region,
        Region::Box {
            lo: [0.0; 3],
            hi: [0.2, 0.5, 0.5]
        }
    );
    assert_eq!(c.mesh.refine[2].region.shape_name(), "box");
    assert_eq!(c.poisson.boundary, Boundary::Periodic);
    assert_eq!(c.poisson.beta, Beta::Variable);
    assert_eq!(c.poisson.lambda, -2.0);
    assert_eq!((c.run.steps, c.run.adapt_every), (10, 2));
    assert_eq!(
        c.output.name, "full_case",
        "an explicit name beats the file stem"
    );
    assert_eq!(c.parallel.threads, 2);
}

#[test]
fn a_case_survives_serialisation() {
    let c = parse(FULL, "full.toml").unwrap();
    let text = toml::to_string(&c).unwrap();
    let back = parse(&text, "again.toml").unwrap();
    assert_eq!(back, c);
}

/// A DEM case of spheres with every sphere and law key written.
const FULL_DEM_SPHERES: &str = r#"
version = 1
[domain]
roots = [1, 1, 1]
root_size = 0.1
[dem]
end_time = 0.01
dt = 1e-6
gravity = [0.0, 0.0, -9.81]
skin = 1e-4
max_overlap = 0.05
seed = 3
monitor_every = 10
[dem.contact]
model = "hooke/history"
contact_time = 1e-4
kt_ratio = 0.3
restitution = 0.8
friction = 0.4
rolling = 0.01
tangential_damping = 10.0
[dem.wall_contact]
model = "mindlin"
young = 1e7
shear_modulus = 4e6
restitution = 0.7
friction = 0.3
[[dem.walls]]
type = "domain"
top = true
[[dem.walls]]
type = "cylinder"
point = [0.05, 0.05, 0.0]
axis = [0.0, 0.0, 1.0]
radius = 0.05
span = [0.0, 0.1]
[[dem.insert]]
shape = "sphere"
count = 20
density = 2000.0
radius = 1e-3
radius_distribution = "normal"
radius_sigma = 1e-4
radius_min = 8e-4
radius_max = 1.2e-3
lo = [0.03, 0.03, 0.01]
hi = [0.07, 0.07, 0.05]
method = "random"
velocity = [0.0, 0.0, -0.1]
velocity_jitter = 0.01
[run]
steps = 100
[output]
every = 10
"#;

/// A DEM case of non-spherical grains: every shape and wall key.
const FULL_DEM_SHAPES: &str = r#"
version = 1
[domain]
roots = [1, 1, 1]
root_size = 0.1
[dem]
end_time = 0.01
[dem.contact]
model = "hooke"
kn = 1000.0
[[dem.walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[dem.walls]]
type = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.1, 0.1]
[[dem.insert]]
shape = "cube"
edge = 0.005
count = 4
lo = [0.01, 0.01, 0.01]
hi = [0.09, 0.09, 0.02]
method = "lattice"
spacing = 0.01
orientation = "fixed"
[[dem.insert]]
shape = "polyhedron"
vertices = [[0.0, 0.0, 0.0], [0.004, 0.0, 0.0], [0.0, 0.004, 0.0], [0.0, 0.0, 0.004]]
count = 2
lo = [0.01, 0.01, 0.04]
hi = [0.09, 0.09, 0.05]
[[dem.insert]]
shape = "composite"
parts = [[[0.0, 0.0, 0.0], [0.002, 0.0, 0.0], [0.0, 0.002, 0.0], [0.0, 0.0, 0.002]], [[0.002, 0.0, 0.0], [0.004, 0.0, 0.0], [0.002, 0.002, 0.0], [0.002, 0.0, 0.002]]]
count = 2
lo = [0.01, 0.01, 0.06]
hi = [0.09, 0.09, 0.07]
[[dem.insert]]
shape = "tetrahedron"
edge = 0.004
count = 2
lo = [0.01, 0.01, 0.08]
hi = [0.09, 0.09, 0.09]
"#;

/// A DLM/FD case with every `[dlmfd]` key set, one particle of each shape.
/// Every `[dlmfd]` key written out (also a good case of `tests/cases/good`).
const FULL_DLMFD: &str = include_str!("../../../tests/cases/good/dlmfd_every_key.toml");
/// Every `[dlmfd.contacts]` key written out (a good case too).
const FULL_CONTACTS: &str = include_str!("../../../tests/cases/good/dlmfd_contacts_every_key.toml");
/// Every `[[dlmfd.insert]]` key written out (a good case too).
const FULL_INSERT: &str = include_str!("../../../tests/cases/good/dlmfd_insert_every_key.toml");
/// Every `[twel]` key written out (a good case too).
const FULL_TWEL: &str = include_str!("../../../tests/cases/good/twel_every_key.toml");
/// Every `[calibrate]` key written out (a good case too).
const FULL_CALIBRATE: &str = include_str!("../../../tests/cases/good/calibrate_every_key.toml");

#[test]
fn every_schema_key_is_documented_and_every_documented_key_exists() {
    let mut paths = Vec::new();
    for (text, file) in [
        (FULL, "full.toml"),
        (FULL_FLOW, "flow.toml"),
        (FULL_DEM_SPHERES, "dem_spheres.toml"),
        (FULL_DEM_SHAPES, "dem_shapes.toml"),
        (FULL_DLMFD, "dlmfd.toml"),
        (FULL_CONTACTS, "contacts.toml"),
        (FULL_INSERT, "insert.toml"),
        (FULL_TWEL, "twel.toml"),
        (FULL_CALIBRATE, "calibrate.toml"),
    ] {
        let value = toml::Value::try_from(parse(text, file).unwrap()).unwrap();
        collect_paths("", &value, &mut paths);
    }
    for p in &paths {
        assert!(keys::doc(p).is_some(), "key {p} has no entry in keys::KEYS");
    }
    for d in keys::KEYS {
        assert!(
            paths.iter().any(|p| {
                let g = keys::generic_path(p);
                g == d.key || g.starts_with(&format!("{}.", d.key))
            }),
            "keys::KEYS documents {} which the schema lacks",
            d.key
        );
    }
}

fn collect_paths(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, child) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                if !child.is_table() {
                    out.push(p.clone());
                }
                collect_paths(&p, child, out);
            }
        }
        toml::Value::Array(items) if items.iter().all(|x| x.is_table()) => {
            for (i, child) in items.iter().enumerate() {
                collect_paths(&format!("{prefix}[{i}]"), child, out);
            }
        }
        _ => {}
    }
}

#[test]
fn documented_ranges_match_the_tree_limits() {
    // The Morton key decides these limits; the documentation must quote them.
    let max = octree::MAX_LEVEL;
    assert_eq!(keys::allowed("mesh.level"), format!("0..={max}"));
    assert!(keys::allowed("mesh.max_level").starts_with(&format!("0..={max} ")));
    let roots = octree::key::MAX_ROOTS;
    assert!(
        keys::allowed("domain.roots").contains(&format!("each 1..={roots}, product <= {roots}"))
    );
}

#[test]
fn the_case_reference_carries_the_current_key_table() {
    // Regenerate with `octograin keys` when a key changes.
    let reference =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/cases.md"))
            .unwrap();
    assert!(
        reference.contains(&keys::markdown_table()),
        "docs/cases.md's case-file table differs from `octograin keys`"
    );
}

#[test]
fn syntax_error_gives_the_line() {
    let e = err("version = 1\n[domain\nroots = [1, 1, 1]\n");
    assert!(matches!(e, CaseError::Syntax { .. }), "{e}");
    assert_eq!(e.line(), Some(2));
    assert!(
        e.to_string()
            .starts_with("cases/t.toml:2: TOML syntax error"),
        "{e}"
    );
}

#[test]
fn duplicate_key_is_a_syntax_error() {
    let e = err(&with("mesh", "level = 4"));
    assert!(matches!(e, CaseError::Syntax { .. }), "{e}");
    assert!(e.to_string().contains("level"), "{e}");
}

#[test]
fn missing_version_is_refused() {
    let e = err(&MINIMAL.replace("version = 1\n", ""));
    assert!(matches!(e, CaseError::MissingKey { .. }), "{e}");
    assert_err(&e, 1, "version", &["missing key 'version'", "version = 1"]);
}

#[test]
fn other_versions_are_refused_before_the_schema() {
    // A version-2 file may have keys this build does not know: the version must be
    // what the error talks about, not the keys.
    let e = err(&format!(
        "{}\n[future]\nx = 1\n",
        MINIMAL.replace("version = 1", "version = 2")
    ));
    assert_err(
        &e,
        1,
        "version",
        &["key 'version' = 2 is out of range: allowed 1"],
    );
    let e = err(&MINIMAL.replace("version = 1", "version = \"1\""));
    assert!(matches!(e, CaseError::WrongType { .. }), "{e}");
    assert_err(&e, 1, "version", &["string"]);
}

#[test]
fn unknown_keys_are_named_with_their_path() {
    let e = err(&with("mesh", "max_levle = 5"));
    assert!(matches!(e, CaseError::UnknownKey { .. }), "{e}");
    assert_err(
        &e,
        6,
        "mesh.max_levle",
        &["unknown key 'mesh.max_levle'", "max_level"],
    );

    let e = err(&format!("{MINIMAL}solver = 3\n"));
    assert!(matches!(e, CaseError::UnknownKey { .. }), "{e}");
    assert_err(&e, 7, "mesh.solver", &[]);

    let e = err(&format!(
        "{MINIMAL}[[mesh.refine]]\nshape = \"sphere\"\ncentre = [0.5, 0.5, 0.5]\nradius = 0.1\nlevel = 3\ncolour = 1\n"
    ));
    assert_err(&e, 12, "mesh.refine[0].colour", &["unknown key"]);

    let e = err(&format!("{MINIMAL}[poison]\nboundary = \"neumann\"\n"));
    assert_err(&e, 7, "poison", &["unknown key 'poison'", "poisson"]);
}

#[test]
fn missing_required_keys_are_named() {
    let e = err(&MINIMAL.replace("root_size = 1.0\n", ""));
    assert!(matches!(e, CaseError::MissingKey { .. }), "{e}");
    assert_err(
        &e,
        2,
        "domain.root_size",
        &["missing key 'domain.root_size'", "> 0"],
    );

    let e = err("version = 1\n[domain]\nroots = [1, 1, 1]\nroot_size = 1.0\n");
    assert!(matches!(e, CaseError::MissingKey { .. }), "{e}");
    assert_eq!(e.key(), Some("mesh"));
}

#[test]
fn wrong_types_are_named() {
    let e = err(&MINIMAL.replace("level = 3", "level = \"three\""));
    assert!(matches!(e, CaseError::WrongType { .. }), "{e}");
    assert_err(
        &e,
        6,
        "mesh.level",
        &["wrong type", "string", "allowed 0..=16"],
    );

    let e = err(&MINIMAL.replace("roots = [1, 1, 1]", "roots = [1, 1]"));
    assert_err(
        &e,
        3,
        "domain.roots",
        &["wrong type", "2 values", "3 integers"],
    );

    let e = err(&MINIMAL.replace("roots = [1, 1, 1]", "roots = [1, 1.5, 1]"));
    assert_err(&e, 3, "domain.roots[1]", &["wrong type", "1..=2048"]);

    let e = err(&with("poisson", "boundary = \"robin\""));
    assert!(matches!(e, CaseError::OutOfRange { .. }), "{e}");
    assert_err(
        &e,
        8,
        "poisson.boundary",
        &["\"robin\"", "\"neumann\", \"dirichlet\" or \"periodic\""],
    );
}

#[test]
fn integers_beyond_their_type_are_out_of_range() {
    let e = err(&MINIMAL.replace("level = 3", "level = 300"));
    assert_err(
        &e,
        6,
        "mesh.level",
        &["key 'mesh.level' = 300 is out of range: allowed 0..=16"],
    );
    let e = err(&with("run", "steps = -1"));
    assert_err(
        &e,
        8,
        "run.steps",
        &["= -1 is out of range: allowed 1..=1000000"],
    );
}

#[test]
fn levels_are_checked() {
    let e = err(&MINIMAL.replace("level = 3", "level = 17"));
    assert_err(
        &e,
        6,
        "mesh.level",
        &["= 17 is out of range: allowed 0..=16"],
    );
    let e = err(&with("mesh", "max_level = 20"));
    assert_err(
        &e,
        6,
        "mesh.max_level",
        &["key 'mesh.max_level' = 20 is out of range: allowed 0..=16 (and >= mesh.level)"],
    );
    let e = err(&with("mesh", "max_level = 2"));
    assert_err(
        &e,
        6,
        "mesh.max_level",
        &["= 2 is out of range", "mesh.level = 3"],
    );
}

#[test]
fn domain_is_checked() {
    let e = err(&MINIMAL.replace("root_size = 1.0", "root_size = -1.0"));
    assert_err(
        &e,
        4,
        "domain.root_size",
        &["= -1.0 is out of range: allowed finite, > 0"],
    );
    let e = err(&MINIMAL.replace("roots = [1, 1, 1]", "roots = [16, 16, 16]"));
    assert_err(
        &e,
        3,
        "domain.roots",
        &["[16, 16, 16]", "product <= 2048", "product is 4096"],
    );
    let e = err(&MINIMAL.replace("roots = [1, 1, 1]", "roots = [0, 1, 1]"));
    assert_err(&e, 3, "domain.roots", &["each 1..=2048"]);
    let e = err(&with("domain", "origin = [0.0, inf, 0.0]"));
    assert_err(&e, 3, "domain.origin", &["inf", "finite"]);
}

#[test]
fn non_finite_numbers_are_refused_by_name() {
    let e = err(&MINIMAL.replace("root_size = 1.0", "root_size = nan"));
    assert_err(&e, 4, "domain.root_size", &["= NaN is out of range"]);
    let e = err(&with("poisson", "tolerance = nan"));
    assert_err(&e, 8, "poisson.tolerance", &["NaN", "0 < tolerance < 1"]);
    let e = err(&with("poisson", "lambda = -inf"));
    assert_err(&e, 8, "poisson.lambda", &["-inf", "finite, <= 0"]);
}

#[test]
fn periodic_boundary_and_periodic_domain_go_together() {
    let e = err(&with("poisson", "boundary = \"periodic\""));
    assert_err(
        &e,
        8,
        "poisson.boundary",
        &["= \"periodic\" is out of range: allowed \"neumann\" or \"dirichlet\""],
    );
    // The boundary key is absent here: the error points at the periodic flags.
    let e = err(&with("domain", "periodic = [true, true, true]"));
    assert_err(
        &e,
        3,
        "poisson.boundary",
        &["= \"neumann\" is out of range: allowed \"periodic\" (domain.periodic = [true, true, true])"],
    );
    let mixed = with("domain", "periodic = [true, false, true]");
    assert!(
        parse(&mixed, "t.toml").is_ok(),
        "mixed periodicity keeps a wall boundary"
    );
}

#[test]
fn solver_parameters_are_checked() {
    let e = err(&with("poisson", "tolerance = 1.0"));
    assert_err(&e, 8, "poisson.tolerance", &["= 1.0 is out of range"]);
    let e = err(&with("poisson", "lambda = 0.5"));
    assert_err(&e, 8, "poisson.lambda", &["<= 0"]);
    let e = err(&with("poisson", "max_cycles = 0"));
    assert_err(&e, 8, "poisson.max_cycles", &["1..=1000"]);
    let e = err(&with("poisson", "pre_smooth = 0\npost_smooth = 0"));
    assert_err(
        &e,
        8,
        "poisson.pre_smooth",
        &["pre_smooth + post_smooth = 0"],
    );
    let e = err(&with("poisson", "post_smooth = 11"));
    assert_err(&e, 8, "poisson.post_smooth", &["0..=10"]);
}

#[test]
fn refine_regions_are_checked() {
    let region = |body: &str| format!("{}[[mesh.refine]]\n{body}\n", with("mesh", "max_level = 5"));
    // MINIMAL + max_level puts [[mesh.refine]] on line 8.
    let e = err(&region(
        "shape = \"sphere\"\ncentre = [0.5, 0.5, 0.5]\nradius = 0.1\nlevel = 6",
    ));
    assert_err(
        &e,
        12,
        "mesh.refine[0].level",
        &["= 6 is out of range: allowed mesh.level..=mesh.max_level (here 3..=5)"],
    );
    let e = err(&region(
        "shape = \"sphere\"\ncentre = [0.5, 0.5, 0.5]\nradius = 0.1\nlevel = 2",
    ));
    assert_err(&e, 12, "mesh.refine[0].level", &["= 2 is out of range"]);
    let e = err(&region(
        "shape = \"sphere_shell\"\ncentre = [0.5, 0.5, 0.5]\nradius = 0.1\nlevel = 4",
    ));
    assert!(matches!(e, CaseError::MissingKey { .. }), "{e}");
    assert_err(
        &e,
        8,
        "mesh.refine[0].width",
        &["needs centre, radius, width"],
    );
    let e = err(&region(
        "shape = \"box\"\nlo = [0.0, 0.0, 0.0]\nhi = [1.0, 1.0, 1.0]\nradius = 0.1\nlevel = 4",
    ));
    assert!(matches!(e, CaseError::UnknownKey { .. }), "{e}");
    assert_err(
        &e,
        12,
        "mesh.refine[0].radius",
        &["shape \"box\" takes lo, hi"],
    );
    let e = err(&region(
        "shape = \"box\"\nlo = [0.0, 0.0, 0.0]\nhi = [1.0, 0.0, 1.0]\nlevel = 4",
    ));
    assert_err(&e, 11, "mesh.refine[0].hi", &["> lo componentwise"]);
    let e = err(&region(
        "shape = \"sphere\"\ncentre = [0.5, 0.5, 0.5]\nradius = 0.0\nlevel = 4",
    ));
    assert_err(
        &e,
        11,
        "mesh.refine[0].radius",
        &["= 0.0 is out of range: allowed finite, > 0"],
    );
    let e = err(&region("shape = \"cube\"\nlevel = 4"));
    assert_err(
        &e,
        9,
        "mesh.refine[0].shape",
        &[
            "\"cube\"",
            "\"sphere\", \"sphere_shell\", \"box\" or \"walls\"",
        ],
    );
    let e = err(&region(
        "shape = \"sphere\"\ncentre = [0.5, 0.5, 0.5]\nradius = 0.1\nvelocity = [nan, 0.0, 0.0]\nlevel = 4",
    ));
    assert_err(&e, 12, "mesh.refine[0].velocity", &["NaN"]);
}

#[test]
fn run_output_and_parallel_are_checked() {
    let e = err(&with("run", "steps = 4\nadapt_every = 5"));
    assert_err(&e, 9, "run.adapt_every", &["1..=run.steps (run.steps = 4)"]);
    let e = err(&with("run", "dt = 0.0"));
    assert_err(&e, 8, "run.dt", &["finite, > 0"]);
    let e = err(&with("output", "name = \"a/b\""));
    assert_err(&e, 8, "output.name", &["\"a/b\"", "no '/'"]);
    let e = err(&with("output", "dir = \"\""));
    assert_err(&e, 8, "output.dir", &["non-empty"]);
    let e = err(&with("parallel", "ghost_depth = 5"));
    assert_err(&e, 8, "parallel.ghost_depth", &["1..=4"]);
}

#[test]
fn load_names_a_missing_file() {
    let e = load(std::path::Path::new("/nonexistent/case.toml")).unwrap_err();
    assert!(matches!(e, CaseError::Read { .. }));
    assert!(
        e.to_string()
            .starts_with("/nonexistent/case.toml: cannot read"),
        "{e}"
    );
}

#[test]
fn a_flow_case_gets_its_keys_and_survives_serialisation() {
    use crate::Side as Wall;
    let c = parse(FULL_FLOW, "flow.toml").unwrap();
    let f = c.flow.as_ref().expect("[flow]");
    assert_eq!((f.nu, f.cfl, f.end_time), (0.01, 0.5, 2.0));
    assert_eq!(
        f.sides.x_lo,
        Some(Wall::Inlet {
            velocity: [1.0, 0.0, 0.0]
        })
    );
    assert_eq!(f.sides.x_hi, Some(Wall::Outflow));
    assert_eq!(f.adapt.every, 5);
    assert_eq!(c.mesh.refine[0].region, Region::Walls { width: 0.1 });
    // the sides as tables under an explicit [flow.sides] header read the same
    let tables = FULL_FLOW
        .replace(
            "x_lo = { type = \"inlet\", velocity = [1.0, 0.0, 0.0] }",
            "[flow.sides.x_lo]\ntype = \"inlet\"\nvelocity = [1.0, 0.0, 0.0]",
        )
        .replace(
            "x_hi = { type = \"outflow\" }",
            "[flow.sides.x_hi]\ntype = \"outflow\"",
        )
        .replace("y_lo = { type", "[flow.sides.y_lo]\ny_lo_unused = { type");
    let tables = tables
        .split("[flow.sides.y_lo]")
        .next()
        .unwrap()
        .to_string()
        + "\n[flow.adapt]\nevery = 5\ntolerance = 0.02\n[run]\nsteps = 100\n";
    let t = parse(&tables, "tables.toml").unwrap();
    assert_eq!(t.flow.as_ref().unwrap().sides.x_lo, f.sides.x_lo);
    // without the parent header the error says what to write
    let implied = tables.replace("[flow.sides]\n", "");
    let e = err(&implied);
    assert!(e.to_string().contains("[flow.sides] before"), "{e}");
}

#[test]
fn flow_cases_refuse_what_they_cannot_run() {
    let with = |a: &str, b: &str| FULL_FLOW.replacen(a, b, 1);
    // a side type that does not exist
    let e = err(&with("type = \"free_slip\"", "type = \"slippery\""));
    assert!(e.to_string().contains("slippery"), "{e}");
    let e = err(&with("cfl = 0.5", "cfl = 1.5"));
    assert_err(&e, 20, "flow.cfl", &["0 < cfl <= 1"]);
    let e = err(&with("tolerance = 1e-8", "tolerance = 0.5"));
    assert_err(&e, 27, "flow.tolerance", &["1e-3"]);
    let e = err(&with("[run]\n", "[run]\ndt = 0.1\n"));
    assert_err(&e, 45, "run.dt", &["flow.fixed_dt"]);
    let e = err(&format!("{FULL_FLOW}\n[poisson]\nlambda = -1.0\n"));
    assert!(e.to_string().contains("no [poisson] table"), "{e}");
    // Taylor–Green needs a periodic cube
    let e = err(&with("initial = \"uniform\"", "initial = \"taylor_green\""));
    assert_err(&e, 29, "flow.initial", &["periodic"]);
    let e = err(&with("every = 5", "every = 500"));
    assert_err(&e, 41, "flow.adapt.every", &["run.steps = 100"]);
}

#[test]
fn a_mesh_beyond_the_memory_limit_is_refused_with_the_estimate() {
    // reference: exact — the uniform starting mesh of MINIMAL has 8^3 = 512 cells,
    // 51,200 bytes at memory::MIN_BYTES_PER_CELL = 100
    let p = parse_indexed(MINIMAL, "cases/t.toml").unwrap();
    let c = p.checker();
    assert!(memory::check(&c, &p.case, Some(51_200.0)).is_ok());
    let e = memory::check(&c, &p.case, Some(51_199.0)).unwrap_err();
    assert_eq!(e.key(), Some("mesh.level"), "{e}");
    assert!(e.to_string().contains("5.120e2 cells"), "{e}");
    // a refinement region's cells count at its level: a box of half the unit
    // cube at level 5 adds 0.5 / (1/32)^3 = 16,384 cells
    let text = format!(
        "{MINIMAL}max_level = 5\n[[mesh.refine]]\nshape = \"box\"\nlo = [0.0, 0.0, 0.0]\nhi = [1.0, 1.0, 0.5]\nlevel = 5\n"
    );
    let p = parse_indexed(&text, "cases/t.toml").unwrap();
    let e = memory::check(&p.checker(), &p.case, Some(100.0 * 16_000.0)).unwrap_err();
    assert_eq!(e.key(), Some("mesh.refine[0].level"), "{e}");
    assert!(e.to_string().contains("1.690e4 cells"), "{e}");
}

#[test]
fn dem_grains_beyond_the_memory_limit_are_refused() {
    // reference: exact — 1,000 grains at memory::MIN_BYTES_PER_GRAIN = 800 bytes
    // beside the one-cell mesh of a DEM case (100 bytes)
    let text = "version = 1\n[domain]\nroots = [1, 1, 1]\nroot_size = 0.02\n[dem]\nend_time = 0.01\n[dem.contact]\nkn = 100.0\n[[dem.insert]]\nshape = \"sphere\"\nradius = 1e-4\ncount = 1000\nlo = [0.0, 0.0, 0.0]\nhi = [0.02, 0.02, 0.02]\n";
    let p = parse_indexed(text, "cases/t.toml").unwrap();
    let c = p.checker();
    assert!(memory::check(&c, &p.case, Some(800_100.0)).is_ok());
    let e = memory::check(&c, &p.case, Some(800_099.0)).unwrap_err();
    assert_eq!(e.key(), Some("dem.insert[0].count"), "{e}");
    assert!(e.to_string().contains("= 1000"), "{e}");
}
