//! Checks of `[dlmfd]`: every range, the size key each particle shape takes and
//! the keys a DLM/FD case does not read. The checks that need the particles built
//! (the coupling's start-up checks, the imposed paths, the surface level, the
//! viscous-stage bound) are the setup layer's, after these.
//! Each failure names the line and the key (`dlmfd.particles[1].centre` for the
//! second of two overlapping particles).

use super::checker::{list, real, Checker};
use super::dlmfd::{DlmfdSpec, MotionSpec, SIZE_KEYS};
use super::error::CaseError;
use super::spec::Case;
use math::Real;

/// Range of a spheroid's `aspect_ratio` a/b.
pub const MIN_ASPECT: Real = 0.1;
pub const MAX_ASPECT: Real = 10.0;

/// Fewest DEM sub-steps per contact time (velocity Verlet's bound, the DEM's
/// `MIN_STEPS_PER_CONTACT`; the setup layer's test checks that they agree).
pub const MIN_STEPS_PER_CONTACT: Real = 10.0;

/// Largest `dlmfd.uzawa.max_iterations`.
pub const MAX_UZAWA_ITERATIONS: u32 = 100_000;

pub fn dlmfd(c: &Checker, d: &DlmfdSpec, case: &Case) -> Result<(), CaseError> {
    if !case.mesh.refine.is_empty() {
        return Err(c.error(
            c.index.line_of("mesh.refine"),
            "mesh.refine",
            "(set)",
            "not in a DLM/FD case: the mesh follows the particle surfaces ([dlmfd.refine]) and the flow ([flow.adapt])".into(),
        ));
    }
    let f = case.flow.as_ref();
    let end_time = f.map_or(0.0, |f| f.end_time);
    if end_time <= 0.0 && !c.index.contains("run.steps") {
        return Err(CaseError::MissingKey {
            file: c.file.to_string(),
            line: c.index.line_of("flow"),
            key: "flow.end_time".into(),
            allowed: "required in a DLM/FD case (> 0), or run.steps: where the run stops".into(),
        });
    }
    c.positive("dlmfd.fluid_density", d.fluid_density)?;
    c.ensure(
        (0.25..=4.0).contains(&d.alpha),
        "dlmfd.alpha",
        real(d.alpha),
        None,
    )?;
    c.ensure(
        (0.0..=1.0).contains(&d.retract),
        "dlmfd.retract",
        real(d.retract),
        None,
    )?;
    for &cells in &d.control_volume_cells {
        c.positive("dlmfd.control_volume_cells", cells)?;
    }
    c.finite3("dlmfd.gravity", &d.gravity)?;
    c.ensure(
        d.velocity_scale.is_finite() && d.velocity_scale >= 0.0,
        "dlmfd.velocity_scale",
        real(d.velocity_scale),
        None,
    )?;
    let u = &d.uzawa;
    c.ensure(
        u.tolerance > 0.0 && u.tolerance < 1.0,
        "dlmfd.uzawa.tolerance",
        real(u.tolerance),
        None,
    )?;
    c.ensure(
        (1..=MAX_UZAWA_ITERATIONS).contains(&u.max_iterations),
        "dlmfd.uzawa.max_iterations",
        u.max_iterations,
        None,
    )?;
    let r = &d.refine;
    let n = r.cells_per_diameter;
    c.ensure(
        n == 0 || ((4..=256).contains(&n) && n.is_power_of_two()),
        "dlmfd.refine.cells_per_diameter",
        n,
        None,
    )?;
    c.positive("dlmfd.refine.shell", r.shell)?;
    c.positive("dlmfd.refine.grading", r.grading)?;
    let w = r.wake_cells_per_diameter;
    c.ensure(
        w == 0 || (n > 0 && w <= n && w.is_power_of_two()),
        "dlmfd.refine.wake_cells_per_diameter",
        w,
        None,
    )?;
    c.ensure(
        r.gap_levels <= octree::MAX_LEVEL as u32,
        "dlmfd.refine.gap_levels",
        r.gap_levels,
        None,
    )?;
    c.ensure(
        r.gap_cells.is_finite() && r.gap_cells > 0.0 && r.gap_cells <= 64.0,
        "dlmfd.refine.gap_cells",
        real(r.gap_cells),
        None,
    )?;
    let b = r.boundary_layer_cells;
    c.ensure(
        b == 0 || (b <= 8 && n > 0),
        "dlmfd.refine.boundary_layer_cells",
        b,
        None,
    )?;
    let w = &d.wall_contact;
    c.ensure(
        w.contact_time.is_finite() && w.contact_time >= 0.0,
        "dlmfd.wall_contact.contact_time",
        real(w.contact_time),
        None,
    )?;
    c.ensure(
        w.restitution > 0.0 && w.restitution <= 1.0,
        "dlmfd.wall_contact.restitution",
        real(w.restitution),
        None,
    )?;
    c.ensure(
        (0.0..=4.0).contains(&w.range_cells),
        "dlmfd.wall_contact.range_cells",
        real(w.range_cells),
        None,
    )?;
    if let Some(k) = &d.contacts {
        contacts(c, d, k)?;
    }
    for (k, ins) in d.insert.iter().enumerate() {
        super::dem_check::insert(c, &format!("dlmfd.insert[{k}]"), ins)?;
    }
    if d.particles.is_empty() && d.insert.is_empty() && case.calibrate.is_none() {
        return Err(c.error(
            c.index.line_of("dlmfd"),
            "dlmfd.particles",
            "(none)",
            super::keys::allowed("dlmfd.particles").into(),
        ));
    }
    for (k, p) in d.particles.iter().enumerate() {
        let at = |key: &str| format!("dlmfd.particles[{k}].{key}");
        let own = p.shape.size_keys();
        for key in SIZE_KEYS {
            if !own.contains(&key) && c.index.contains(&at(key)) {
                return Err(c.error(
                    c.index.line_of(&at(key)),
                    &at(key),
                    "(set)",
                    format!("shape = \"{}\" takes {}", p.shape.name(), own.join(" and ")),
                ));
            }
        }
        for key in own {
            if !c.index.contains(&at(key)) {
                return Err(CaseError::MissingKey {
                    file: c.file.to_string(),
                    line: c.index.line_of(&at("shape")),
                    key: at(key),
                    allowed: format!(
                        "required for shape = \"{}\": {}",
                        p.shape.name(),
                        super::keys::allowed(&at(key))
                    ),
                });
            }
        }
        for (key, v) in [("diameter", p.diameter), ("edge", p.edge)] {
            if let Some(v) = v {
                c.positive(&at(key), v)?;
            }
        }
        if let Some(r) = p.aspect_ratio {
            c.ensure(
                (MIN_ASPECT..=MAX_ASPECT).contains(&r),
                &at("aspect_ratio"),
                real(r),
                None,
            )?;
        }
        if let Some(v) = &p.vertices {
            for (i, x) in v.iter().enumerate() {
                c.finite3(&format!("{}[{i}]", at("vertices")), x)?;
            }
        }
        for (j, part) in p.parts.iter().flatten().enumerate() {
            for (i, x) in part.iter().enumerate() {
                c.finite3(&format!("{}[{j}][{i}]", at("parts")), x)?;
            }
        }
        c.positive(&at("density"), p.density)?;
        c.finite3(&at("centre"), &p.centre)?;
        let q = p.orientation;
        let norm = q.iter().map(|x| x * x).sum::<Real>().sqrt();
        c.ensure(
            norm.is_finite() && (norm - 1.0).abs() <= 1e-9,
            &at("orientation"),
            list(&q),
            Some(format!("here the norm is {norm:?}")),
        )?;
        c.finite3(&at("velocity"), &p.velocity)?;
        c.finite3(&at("omega"), &p.omega)?;
        c.finite3(&at("amplitude"), &p.amplitude)?;
        c.finite3(&at("angular_amplitude"), &p.angular_amplitude)?;
        c.ensure(
            p.frequency.is_finite() && p.frequency >= 0.0,
            &at("frequency"),
            real(p.frequency),
            None,
        )?;
        let oscillation = [
            ("amplitude", p.amplitude),
            ("angular_amplitude", p.angular_amplitude),
        ];
        for (key, v) in oscillation {
            if v.iter().any(|x| *x != 0.0) {
                if p.motion != MotionSpec::Imposed {
                    return Err(c.error(
                        c.index.line_of(&at(key)),
                        &at(key),
                        list(&v),
                        format!(
                            "[0.0, 0.0, 0.0] for motion = \"{}\" (an oscillation is a prescribed path: motion = \"imposed\")",
                            p.motion.name()
                        ),
                    ));
                }
                if p.frequency == 0.0 {
                    return Err(CaseError::MissingKey {
                        file: c.file.to_string(),
                        line: c.index.line_of(&at(key)),
                        key: at("frequency"),
                        allowed: format!(
                            "required with {} (> 0 Hz): {}",
                            at(key),
                            super::keys::allowed(&at("frequency"))
                        ),
                    });
                }
            }
        }
        if p.frequency != 0.0 && p.motion != MotionSpec::Imposed {
            return Err(c.error(
                c.index.line_of(&at("frequency")),
                &at("frequency"),
                real(p.frequency),
                format!(
                    "0 for motion = \"{}\" (an oscillation is a prescribed path: motion = \"imposed\")",
                    p.motion.name()
                ),
            ));
        }
        let (w, th) = (p.omega, p.angular_amplitude);
        let cr = math::vec3::cross(w, th);
        let n2 = |v: [Real; 3]| v.iter().map(|x| x * x).sum::<Real>();
        if n2(cr) > 1e-24 * n2(w) * n2(th) {
            return Err(c.error(
                c.index.line_of(&at("angular_amplitude")),
                &at("angular_amplitude"),
                list(&th),
                format!(
                    "parallel to dlmfd.particles[{k}].omega = {} (a rotation about one axis), or zero",
                    list(&w)
                ),
            ));
        }
        if p.motion == MotionSpec::Fixed {
            for (key, v) in [("velocity", p.velocity), ("omega", p.omega)] {
                if v.iter().any(|x| *x != 0.0) {
                    return Err(c.error(
                        c.index.line_of(&at(key)),
                        &at(key),
                        list(&v),
                        "[0.0, 0.0, 0.0] for motion = \"fixed\" (\"imposed\" holds a velocity)"
                            .into(),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// `[dlmfd.contacts]`: its laws, a sub-step that resolves a contact, a roughness
/// ≥ 0, free particles only, and not beside `[dlmfd.wall_contact]`.
fn contacts(c: &Checker, d: &DlmfdSpec, k: &super::dlmfd::ContactsSpec) -> Result<(), CaseError> {
    if d.wall_contact.contact_time > 0.0 {
        return Err(c.error(
            c.index.line_of("dlmfd.wall_contact.contact_time"),
            "dlmfd.wall_contact.contact_time",
            real(d.wall_contact.contact_time),
            "0 with [dlmfd.contacts]: the DEM's wall law ([dlmfd.contacts.wall]) takes the walls"
                .into(),
        ));
    }
    c.ensure(
        k.steps_per_contact.is_finite() && k.steps_per_contact >= MIN_STEPS_PER_CONTACT,
        "dlmfd.contacts.steps_per_contact",
        real(k.steps_per_contact),
        None,
    )?;
    c.ensure(
        k.roughness.is_finite() && k.roughness >= 0.0,
        "dlmfd.contacts.roughness",
        real(k.roughness),
        None,
    )?;
    c.ensure(
        k.lubrication_cutoff_cells.is_finite()
            && k.lubrication_cutoff_cells > 0.0
            && k.lubrication_cutoff_cells <= 8.0,
        "dlmfd.contacts.lubrication_cutoff_cells",
        real(k.lubrication_cutoff_cells),
        None,
    )?;
    c.ensure(
        k.lubrication_min_gap.is_finite() && k.lubrication_min_gap >= 0.0,
        "dlmfd.contacts.lubrication_min_gap",
        real(k.lubrication_min_gap),
        None,
    )?;
    super::dem_check::contact(c, "dlmfd.contacts.pair", &k.pair)?;
    if let Some(w) = &k.wall {
        super::dem_check::contact(c, "dlmfd.contacts.wall", w)?;
    }
    if let Some(i) = d
        .particles
        .iter()
        .position(|p| p.motion != MotionSpec::Free)
    {
        let key = format!("dlmfd.particles[{i}].motion");
        return Err(c.error(
            c.line_for(&[&key, &format!("dlmfd.particles[{i}]")]),
            &key,
            format!("\"{}\"", d.particles[i].motion.name()),
            "\"free\": with [dlmfd.contacts] every particle is a DEM grain".into(),
        ));
    }
    Ok(())
}
