//! Checks of `[dem]`: every range and the keys each wall type and grain shape
//! takes. Each failure names the line and the key (`dem.insert[2]` for a grain of
//! that table). The grains themselves are checked by the setup layer, built as
//! the run builds them.

use super::checker::{list, real, Checker};
use super::dem::{
    ContactSpec, DemSpec, GrainShape, InsertSpec, Model, Placement, RadiusDistribution, WallKind,
};
use super::error::CaseError;

/// Largest `dem.insert[].count`.
pub const MAX_COUNT: u32 = 10_000_000;

/// `meso`: the grains of a meso case (`[twel]`), whose fluid is `[flow]` and
/// whose run ends at `flow.end_time`.
pub fn dem(c: &Checker, d: &DemSpec, meso: bool) -> Result<(), CaseError> {
    for (key, instead) in [
        ("poisson", "a DEM case has no [poisson] table"),
        (
            "flow",
            "a DEM case has no [flow] table (a fluid coupling is a meso case: add [twel])",
        ),
        ("run.dt", "not in a DEM case: see dem.dt"),
        ("run.adapt_every", "not in a DEM case (no mesh is adapted)"),
    ] {
        if meso && key == "flow" {
            continue;
        }
        if c.index.contains(key) {
            return Err(c.error(c.index.line_of(key), key, "(set)", instead.to_string()));
        }
    }
    if meso && c.index.contains("dem.end_time") {
        return Err(c.error(
            c.index.line_of("dem.end_time"),
            "dem.end_time",
            real(d.end_time),
            "not in a meso case: the run ends at flow.end_time (or run.steps)".into(),
        ));
    }
    if meso {
        // the DEM sub-cycles each fluid step: no end time of its own
    } else if !c.index.contains("dem.end_time") {
        return Err(CaseError::MissingKey {
            file: c.file.to_string(),
            line: c.index.line_of("dem"),
            key: "dem.end_time".into(),
            allowed: format!("required, {}", super::keys::allowed("dem.end_time")),
        });
    }
    if !meso {
        c.positive("dem.end_time", d.end_time)?;
    }
    for (key, x) in [("dem.dt", d.dt), ("dem.skin", d.skin)] {
        c.ensure(x.is_finite() && x >= 0.0, key, real(x), None)?;
    }
    c.ensure(
        d.max_overlap.is_finite() && (0.0..1.0).contains(&d.max_overlap),
        "dem.max_overlap",
        real(d.max_overlap),
        None,
    )?;
    c.ensure(
        d.monitor_every >= 1,
        "dem.monitor_every",
        d.monitor_every,
        None,
    )?;
    c.finite3("dem.gravity", &d.gravity)?;
    if !c.index.contains("dem.contact") {
        return Err(CaseError::MissingKey {
            file: c.file.to_string(),
            line: c.index.line_of("dem"),
            key: "dem.contact".into(),
            allowed: "required, a [dem.contact] table (model, stiffness, restitution, friction)"
                .into(),
        });
    }
    contact(c, "dem.contact", &d.contact)?;
    if let Some(w) = &d.wall_contact {
        contact(c, "dem.wall_contact", w)?;
    }
    for (k, w) in d.walls.iter().enumerate() {
        let at = |key: &str| format!("dem.walls[{k}].{key}");
        let given = [
            ("point", w.point.is_some()),
            ("normal", w.normal.is_some()),
            ("lo", w.lo.is_some()),
            ("hi", w.hi.is_some()),
            ("axis", w.axis.is_some()),
            ("radius", w.radius.is_some()),
            ("span", w.span.is_some()),
        ];
        let wanted = w.kind.keys();
        for (key, is_set) in given {
            let why = format!(
                "type = \"{}\" takes {}",
                w.kind.name(),
                if wanted.is_empty() {
                    "no geometry keys".to_string()
                } else {
                    wanted.join(", ")
                }
            );
            if is_set != wanted.contains(&key) {
                let value = if is_set { "(set)" } else { "(absent)" };
                return Err(c.error(c.index.line_of(&at(key)), &at(key), value, why));
            }
        }
        for (key, v) in [
            ("point", w.point),
            ("normal", w.normal),
            ("lo", w.lo),
            ("hi", w.hi),
            ("axis", w.axis),
        ] {
            if let Some(v) = v {
                c.finite3(&at(key), &v)?;
            }
        }
        if let (Some(lo), Some(hi)) = (w.lo, w.hi) {
            c.ensure(
                (0..3).all(|a| lo[a] < hi[a]),
                &at("hi"),
                list(&hi),
                Some(format!("lo = {}", list(&lo))),
            )?;
        }
        if let Some(r) = w.radius {
            c.positive(&at("radius"), r)?;
        }
        if let Some(s) = w.span {
            c.ensure(
                s[0].is_finite() && s[1].is_finite() && s[0] < s[1],
                &at("span"),
                list(&s),
                None,
            )?;
        }
        if w.top && !matches!(w.kind, WallKind::Box | WallKind::Domain) {
            return Err(c.error(
                c.index.line_of(&at("top")),
                &at("top"),
                "true",
                format!(
                    "only for type = \"box\" or \"domain\", not \"{}\"",
                    w.kind.name()
                ),
            ));
        }
    }
    if d.insert.is_empty() {
        return Err(c.error(
            c.index.line_of("dem"),
            "dem.insert",
            "(none)",
            "at least one [[dem.insert]] table".into(),
        ));
    }
    for (k, ins) in d.insert.iter().enumerate() {
        insert(c, &format!("dem.insert[{k}]"), ins)?;
    }
    Ok(())
}

/// The keys of one contact law, `table` its dotted name (`dem.contact`).
pub(crate) fn contact(c: &Checker, table: &str, s: &ContactSpec) -> Result<(), CaseError> {
    let at = |key: &str| format!("{table}.{key}");
    let linear = matches!(s.model, Model::Hooke | Model::HookeHistory);
    let own: &[&str] = match s.model {
        Model::Hooke => &["kn", "contact_time"],
        Model::HookeHistory => &["kn", "contact_time", "kt_ratio"],
        Model::Hertz => &["young"],
        Model::Mindlin => &["young", "shear_modulus"],
    };
    for key in ["kn", "contact_time", "kt_ratio", "young", "shear_modulus"] {
        if c.index.contains(&at(key)) && !own.contains(&key) {
            return Err(c.error(
                c.index.line_of(&at(key)),
                &at(key),
                "(set)",
                format!("model = \"{}\" takes {}", s.model.name(), own.join(", ")),
            ));
        }
    }
    if linear {
        c.ensure(s.kn.is_finite() && s.kn >= 0.0, &at("kn"), real(s.kn), None)?;
        c.ensure(
            s.contact_time.is_finite() && s.contact_time >= 0.0,
            &at("contact_time"),
            real(s.contact_time),
            None,
        )?;
        if s.kn == 0.0 && s.contact_time == 0.0 {
            let key = if c.index.contains(&at("contact_time")) {
                at("contact_time")
            } else {
                at("kn")
            };
            return Err(c.error(
                c.line_for(&[&key, table]),
                &key,
                "0.0",
                format!(
                    "a positive stiffness: {table}.kn > 0 (N/m) or {table}.contact_time > 0 (s)"
                ),
            ));
        }
        if s.kn > 0.0 && s.contact_time > 0.0 {
            return Err(c.error(
                c.index.line_of(&at("contact_time")),
                &at("contact_time"),
                real(s.contact_time),
                format!("either {table}.kn or {table}.contact_time, not both"),
            ));
        }
        c.ensure(
            s.kt_ratio.is_finite() && s.kt_ratio >= 0.0,
            &at("kt_ratio"),
            real(s.kt_ratio),
            None,
        )?;
    } else {
        c.positive(&at("young"), s.young)?;
        if s.model == Model::Mindlin {
            c.positive(&at("shear_modulus"), s.shear_modulus)?;
        }
    }
    c.ensure(
        s.restitution > 0.0 && s.restitution <= 1.0,
        &at("restitution"),
        real(s.restitution),
        None,
    )?;
    for (key, x) in [
        ("friction", s.friction),
        ("rolling", s.rolling),
        ("tangential_damping", s.tangential_damping),
    ] {
        c.ensure(x.is_finite() && x >= 0.0, &at(key), real(x), None)?;
    }
    Ok(())
}

/// The keys of one insertion table, `at` its place (`dem.insert[2]`,
/// `dlmfd.insert[0]`).
pub fn insert(c: &Checker, at: &str, ins: &InsertSpec) -> Result<(), CaseError> {
    let at = |key: &str| format!("{at}.{key}");
    c.ensure(
        (1..=MAX_COUNT).contains(&ins.count),
        &at("count"),
        ins.count,
        None,
    )?;
    c.positive(&at("density"), ins.density)?;
    c.finite3(&at("lo"), &ins.lo)?;
    c.finite3(&at("hi"), &ins.hi)?;
    c.ensure(
        (0..3).all(|a| ins.lo[a] < ins.hi[a]),
        &at("hi"),
        list(&ins.hi),
        Some(format!("lo = {}", list(&ins.lo))),
    )?;
    c.ensure(
        ins.spacing.is_finite() && ins.spacing >= 0.0,
        &at("spacing"),
        real(ins.spacing),
        None,
    )?;
    if ins.method == Placement::Random && c.index.contains(&at("spacing")) {
        return Err(c.error(
            c.index.line_of(&at("spacing")),
            &at("spacing"),
            real(ins.spacing),
            "only for method = \"lattice\"".into(),
        ));
    }
    c.finite3(&at("velocity"), &ins.velocity)?;
    c.ensure(
        ins.velocity_jitter.is_finite() && ins.velocity_jitter >= 0.0,
        &at("velocity_jitter"),
        real(ins.velocity_jitter),
        None,
    )?;
    let sphere = ins.shape == GrainShape::Sphere;
    let own: &[&str] = match ins.shape {
        GrainShape::Sphere => &[
            "radius",
            "radius_distribution",
            "radius_min",
            "radius_max",
            "radius_sigma",
        ],
        GrainShape::Cube | GrainShape::Tetrahedron => &["edge", "orientation"],
        GrainShape::Polyhedron => &["vertices", "orientation"],
        GrainShape::Composite => &["parts", "orientation"],
    };
    for key in [
        "radius",
        "radius_distribution",
        "radius_min",
        "radius_max",
        "radius_sigma",
        "edge",
        "vertices",
        "parts",
        "orientation",
    ] {
        if c.index.contains(&at(key)) && !own.contains(&key) {
            return Err(c.error(
                c.index.line_of(&at(key)),
                &at(key),
                "(set)",
                format!("shape = \"{}\" takes {}", ins.shape.name(), own.join(", ")),
            ));
        }
    }
    if let Some(e) = ins.edge {
        c.positive(&at("edge"), e)?;
    }
    if sphere {
        let dist = ins.radius_distribution;
        let need: &[&str] = match dist {
            RadiusDistribution::Constant => &["radius"],
            RadiusDistribution::Uniform => &["radius_min", "radius_max"],
            RadiusDistribution::Normal | RadiusDistribution::Lognormal => {
                &["radius", "radius_sigma"]
            }
        };
        for key in need {
            if !c.index.contains(&at(key)) {
                return Err(CaseError::MissingKey {
                    file: c.file.to_string(),
                    line: c.index.line_of(&at("radius_distribution")),
                    key: at(key),
                    allowed: format!(
                        "required for radius_distribution = \"{}\": {}",
                        format!("{dist:?}").to_lowercase(),
                        super::keys::allowed(&at(key))
                    ),
                });
            }
        }
        for (key, v) in [
            ("radius", ins.radius),
            ("radius_min", ins.radius_min),
            ("radius_max", ins.radius_max),
            ("radius_sigma", ins.radius_sigma),
        ] {
            if let Some(v) = v {
                c.positive(&at(key), v)?;
            }
        }
        if let (Some(lo), Some(hi)) = (ins.radius_min, ins.radius_max) {
            c.ensure(
                lo <= hi,
                &at("radius_max"),
                real(hi),
                Some(format!("radius_min = {lo:?}")),
            )?;
        }
    }
    Ok(())
}
