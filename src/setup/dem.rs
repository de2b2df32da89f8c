//! A `[dem]` case turned into a `dem::Setup`: contact laws, walls and grains.
//!
//! Grains are inserted per `[[dem.insert]]` table in file order, each with its own
//! random stream (`StdRng` seeded with `dem.seed` + table index), so that the same
//! case gives the same grains on any rank count. Sphere radii follow
//! `radius_distribution` (rand_distr `Uniform`, `Normal`, `LogNormal`), truncated to
//! `radius_min..=radius_max` by rejection. A lattice insertion puts centres on a
//! cubic lattice of pitch `spacing` (default 1.05 × the largest bounding diameter)
//! from `lo` + r, x fastest; a random insertion draws centres uniformly in the region
//! shrunk by the bounding radius until the bounding sphere is clear of every grain
//! placed so far (at most `MAX_TRIES` draws per grain). A stiffness from
//! `contact_time` is that of the mean grain mass m̄: m_e = m̄/2 for pairs, m̄ on walls.
//! The periodic axes of `[domain]` are periodic for the grains (its box along them).

use std::collections::HashMap;

use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, LogNormal, Normal, StandardNormal};

use case::{
    Case, ContactSpec, DemSpec, GrainShape, InsertSpec, Model, Orientation, Placement,
    RadiusDistribution, WallKind,
};
use dem::law::{ContactLaw, Damping, Normal as NormalLaw, Tangential};
use dem::{Params, Plane, Setup};
use math::{Real, Vec3};
use shape::Shape;

/// Draws per grain before a random insertion gives up.
pub const MAX_TRIES: usize = 1000;

/// What is wrong, as the case checker reports it: key, value, allowed.
#[derive(Debug)]
pub struct Bad {
    pub key: String,
    pub value: String,
    pub allowed: String,
}

fn bad(key: String, value: impl std::fmt::Display, allowed: impl Into<String>) -> Bad {
    Bad {
        key,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// The setup and where each grain and wall came from (for error messages).
pub struct Built {
    pub setup: Setup,
    /// `[[dem.insert]]` index of every grain.
    pub insert_of: Vec<usize>,
    /// `[[dem.walls]]` index of every plane.
    pub wall_of: Vec<usize>,
}

/// The box of `[domain]`: (lo, hi).
pub fn domain_box(case: &Case) -> (Vec3, Vec3) {
    let d = &case.domain;
    let lo = d.origin;
    let hi = [0, 1, 2].map(|k| lo[k] + d.roots[k] as Real * d.root_size);
    (lo, hi)
}

/// Build the setup of the DEM case `case` (it has `[dem]`).
pub fn build(case: &Case) -> Result<Built, Bad> {
    let spec = case
        .dem
        .as_ref()
        .ok_or_else(|| bad("dem".into(), "(absent)", "a [dem] table"))?;
    let (walls, wall_of) = walls(case, spec)?;
    // Laws need the mean mass: grains first, with a placeholder law.
    let placeholder = ContactLaw::lammps_hooke_history(1.0, 0.0, 0.0, 0.0, 0.0);
    let mut setup = Setup::new(Params::new(placeholder, placeholder));
    setup.walls = walls;
    let mut insert_of = Vec::new();
    let r_all = spec
        .insert
        .iter()
        .enumerate()
        .map(|(k, i)| bound_radius(i, &format!("dem.insert[{k}]")).map(|(_, hi)| hi))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .fold(0.0, Real::max);
    let mut placed = Placed::new(2.0 * r_all.max(1e-300));
    for (k, ins) in spec.insert.iter().enumerate() {
        let before = setup.particles.len();
        insert(&mut setup, &mut placed, spec, k, ins)?;
        insert_of.extend(std::iter::repeat_n(k, setup.particles.len() - before));
    }
    let n = setup.particles.len().max(1) as Real;
    let m_mean = setup.particles.iter().map(|p| p.mass).sum::<Real>() / n;
    let pair = law(&spec.contact, 0.5 * m_mean);
    let wall = match &spec.wall_contact {
        Some(w) => law(w, m_mean),
        None => pair,
    };
    let mut params = Params::new(pair, wall);
    params.gravity = spec.gravity;
    params.dt = (spec.dt > 0.0).then_some(spec.dt);
    params.skin = (spec.skin > 0.0).then_some(spec.skin);
    params.max_overlap = spec.max_overlap;
    let (dlo, dhi) = domain_box(case);
    for a in 0..3 {
        if case.domain.periodic[a] {
            params.periodic[a] = Some([dlo[a], dhi[a]]);
        }
    }
    setup.params = params;
    Ok(Built {
        setup,
        insert_of,
        wall_of,
    })
}

/// The engine's law for `c` (ranges were checked by the case checker).
pub fn law(c: &ContactSpec, m_e: Real) -> ContactLaw {
    let e = c.restitution;
    let linear_kn = || {
        if c.kn > 0.0 {
            c.kn
        } else {
            let l = ContactLaw::linear_from_contact_time(
                c.contact_time,
                m_e,
                e,
                Tangential::Frictionless,
                0.0,
            );
            match l.normal {
                NormalLaw::Linear { kn } => kn,
                NormalLaw::Hertz { .. } => unreachable!("a linear law"),
            }
        }
    };
    let (normal, tangential) = match c.model {
        Model::Hooke => (
            NormalLaw::Linear { kn: linear_kn() },
            Tangential::Slider {
                eta_t: c.tangential_damping,
            },
        ),
        Model::HookeHistory => {
            let kn = linear_kn();
            (
                NormalLaw::Linear { kn },
                Tangential::History {
                    kt: c.kt_ratio * kn,
                    gamma_t: c.tangential_damping,
                },
            )
        }
        Model::Hertz => (
            NormalLaw::Hertz { young_eff: c.young },
            Tangential::Slider {
                eta_t: c.tangential_damping,
            },
        ),
        Model::Mindlin => (
            NormalLaw::Hertz { young_eff: c.young },
            Tangential::Mindlin {
                shear_modulus_eff: c.shear_modulus,
                gamma_t: c.tangential_damping,
            },
        ),
    };
    ContactLaw {
        normal,
        damping: Damping::Restitution(e),
        tangential,
        mu: c.friction,
        rolling: c.rolling,
    }
}

fn walls(case: &Case, spec: &DemSpec) -> Result<(Vec<Plane>, Vec<usize>), Bad> {
    let mut out = Vec::new();
    let mut of = Vec::new();
    let (dlo, dhi) = domain_box(case);
    for (k, w) in spec.walls.iter().enumerate() {
        let at = |key: &str| format!("dem.walls[{k}].{key}");
        let need3 = |v: Option<Vec3>, key: &str| {
            v.ok_or_else(|| {
                bad(
                    at(key),
                    "(absent)",
                    format!("required for type = \"{}\"", w.kind.name()),
                )
            })
        };
        let before = out.len();
        match w.kind {
            WallKind::Plane => {
                let p = Plane::new(
                    out.len(),
                    need3(w.point, "point")?,
                    need3(w.normal, "normal")?,
                )
                .map_err(|e| bad(at("normal"), format!("{:?}", w.normal), e.to_string()))?;
                out.push(p);
            }
            WallKind::Box => {
                out.extend(Plane::open_box(
                    need3(w.lo, "lo")?,
                    need3(w.hi, "hi")?,
                    w.top,
                ));
            }
            WallKind::Domain => {
                for a in 0..3 {
                    if case.domain.periodic[a] {
                        continue;
                    }
                    out.push(Plane::axis(a, dlo[a], true));
                    if a < 2 || w.top {
                        out.push(Plane::axis(a, dhi[a], false));
                    }
                }
            }
            WallKind::Cylinder => {
                let radius = w.radius.ok_or_else(|| {
                    bad(at("radius"), "(absent)", "required for type = \"cylinder\"")
                })?;
                let span = w.span.ok_or_else(|| {
                    bad(at("span"), "(absent)", "required for type = \"cylinder\"")
                })?;
                let p = Plane::cylinder(
                    out.len(),
                    need3(w.point, "point")?,
                    need3(w.axis, "axis")?,
                    radius,
                    span,
                )
                .map_err(|e| bad(at("radius"), radius, e.to_string()))?;
                out.push(p);
            }
        }
        of.extend(std::iter::repeat_n(k, out.len() - before));
    }
    Ok((out, of))
}

/// The bounding radius range of the grains of `ins`: (smallest, largest).
pub fn bound_radius(ins: &InsertSpec, table: &str) -> Result<(Real, Real), Bad> {
    match ins.shape {
        GrainShape::Sphere => {
            let (lo, hi) = radius_bounds(ins);
            Ok((lo, hi))
        }
        _ => {
            let s = shape(ins, table)?;
            let r = s.bounding_radius(0.0);
            Ok((r, r))
        }
    }
}

/// Truncation bounds of a sphere radius distribution.
fn radius_bounds(ins: &InsertSpec) -> (Real, Real) {
    let r = ins.radius.unwrap_or(0.0);
    let s = ins.radius_sigma.unwrap_or(0.0);
    match ins.radius_distribution {
        RadiusDistribution::Constant => (r, r),
        RadiusDistribution::Uniform => (ins.radius_min.unwrap_or(r), ins.radius_max.unwrap_or(r)),
        RadiusDistribution::Normal => (
            ins.radius_min.unwrap_or((r - 3.0 * s).max(0.1 * r)),
            ins.radius_max.unwrap_or(r + 3.0 * s),
        ),
        RadiusDistribution::Lognormal => (
            ins.radius_min.unwrap_or(r * (-3.0 * s).exp()),
            ins.radius_max.unwrap_or(r * (3.0 * s).exp()),
        ),
    }
}

/// The shape of a non-spherical insertion (`k` names the table in errors).
fn shape(ins: &InsertSpec, table: &str) -> Result<Shape, Bad> {
    let at = |key: &str| format!("{table}.{key}");
    let edge = || {
        ins.edge.ok_or_else(|| {
            bad(
                at("edge"),
                "(absent)",
                format!("required for shape = \"{}\"", ins.shape.name()),
            )
        })
    };
    let s = match ins.shape {
        GrainShape::Sphere => Ok(Shape::Sphere),
        GrainShape::Cube => Shape::cube(edge()?),
        GrainShape::Tetrahedron => Shape::tetrahedron(edge()?),
        GrainShape::Polyhedron => {
            let v = ins.vertices.as_ref().ok_or_else(|| {
                bad(
                    at("vertices"),
                    "(absent)",
                    "required for shape = \"polyhedron\"",
                )
            })?;
            Shape::convex("polyhedron", v)
        }
        GrainShape::Composite => {
            let p = ins.parts.as_ref().ok_or_else(|| {
                bad(
                    at("parts"),
                    "(absent)",
                    "required for shape = \"composite\"",
                )
            })?;
            Shape::composite("composite", p)
        }
    };
    s.map_err(|e| {
        let key = match ins.shape {
            GrainShape::Polyhedron => "vertices",
            GrainShape::Composite => "parts",
            _ => "edge",
        };
        bad(at(key), "(these)", e.to_string())
    })
}

/// Bounding spheres placed so far, hashed by cells of the largest diameter.
pub struct Placed {
    cell: Real,
    map: HashMap<[i64; 3], Vec<(Vec3, Real)>>,
}

impl Placed {
    pub fn new(cell: Real) -> Placed {
        Placed {
            cell,
            map: HashMap::new(),
        }
    }

    fn key(&self, x: Vec3) -> [i64; 3] {
        x.map(|v| (v / self.cell).floor() as i64)
    }

    fn clear(&self, x: Vec3, r: Real) -> bool {
        let c = self.key(x);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if let Some(list) = self.map.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        for (y, s) in list {
                            let d2: Real = (0..3).map(|k| (x[k] - y[k]).powi(2)).sum();
                            if d2 < (r + s) * (r + s) {
                                return false;
                            }
                        }
                    }
                }
            }
        }
        true
    }

    pub fn add(&mut self, x: Vec3, r: Real) {
        let k = self.key(x);
        self.map.entry(k).or_default().push((x, r));
    }
}

/// One grain an insertion table places: centre, velocity, orientation as
/// drawn (before a body's principal frame), radius (a sphere's; a body's
/// bounding one).
#[derive(Clone, Copy, Debug)]
pub struct Draw {
    pub x: Vec3,
    pub v: Vec3,
    pub q: [Real; 4],
    pub r: Real,
}

fn insert(
    setup: &mut Setup,
    placed: &mut Placed,
    spec: &DemSpec,
    k: usize,
    ins: &InsertSpec,
) -> Result<(), Bad> {
    let (body, grains) = draws(placed, spec.seed, &format!("dem.insert[{k}]"), k, ins)?;
    let sid = body.map(|s| setup.add_shape(s));
    for g in grains {
        match sid {
            None => {
                setup.add_sphere(g.x, g.v, g.r, ins.density);
            }
            Some(id) => {
                setup.add_body(id, g.x, g.v, g.q, ins.density);
            }
        }
    }
    Ok(())
}

/// The grains of the insertion table `ins` (the `k`-th, `at` its key), clear
/// of those in `placed` (which takes them), its random stream seeded
/// `seed + k`; and its body's shape (None: spheres).
pub fn draws(
    placed: &mut Placed,
    seed: u64,
    at: &str,
    k: usize,
    ins: &InsertSpec,
) -> Result<(Option<Shape>, Vec<Draw>), Bad> {
    let table = at;
    let at = |key: &str| format!("{table}.{key}");
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed.wrapping_add(k as u64));
    let body = match ins.shape {
        GrainShape::Sphere => None,
        _ => Some(shape(ins, table)?),
    };
    let (r_lo, r_hi) = bound_radius(ins, table)?;
    let n = ins.count as usize;
    let radii: Vec<Real> = match ins.shape {
        GrainShape::Sphere => sphere_radii(ins, n, &mut rng)
            .map_err(|w| bad(at("radius_distribution"), "(this)", w))?,
        _ => vec![r_hi; n],
    };
    let lo = ins.lo;
    let hi = ins.hi;
    let centres: Vec<Vec3> = match ins.method {
        Placement::Lattice => {
            let s = if ins.spacing > 0.0 {
                ins.spacing
            } else {
                1.05 * 2.0 * r_hi
            };
            let per = [0, 1, 2].map(|a| {
                let room = hi[a] - lo[a] - 2.0 * r_hi;
                if room < 0.0 {
                    0
                } else {
                    (room / s).floor() as usize + 1
                }
            });
            let fit = per[0] * per[1] * per[2];
            if fit < n {
                return Err(bad(
                    at("count"),
                    n,
                    format!(
                        "at most {fit} grains fit on the lattice of pitch {s:e} m in lo..hi ({} x {} x {})",
                        per[0], per[1], per[2]
                    ),
                ));
            }
            (0..n)
                .map(|j| {
                    let (i, jj, l) = (j % per[0], (j / per[0]) % per[1], j / (per[0] * per[1]));
                    [
                        lo[0] + r_hi + i as Real * s,
                        lo[1] + r_hi + jj as Real * s,
                        lo[2] + r_hi + l as Real * s,
                    ]
                })
                .collect()
        }
        Placement::Random => {
            let mut out = Vec::with_capacity(n);
            for (j, &r) in radii.iter().enumerate() {
                let mut ok = None;
                for _ in 0..MAX_TRIES {
                    let x = [0, 1, 2].map(|a| {
                        let (a0, a1) = (lo[a] + r, hi[a] - r);
                        if a1 > a0 {
                            rng.random_range(a0..a1)
                        } else {
                            0.5 * (lo[a] + hi[a])
                        }
                    });
                    if placed.clear(x, r) {
                        ok = Some(x);
                        break;
                    }
                }
                let Some(x) = ok else {
                    return Err(bad(
                        at("count"),
                        n,
                        format!(
                            "a random insertion that fits: only {j} grains were placed clear of the others in lo..hi ({MAX_TRIES} draws for the next): enlarge the region or lower the count"
                        ),
                    ));
                };
                placed.add(x, r);
                out.push(x);
            }
            out
        }
    };
    let _ = r_lo;
    let mut out = Vec::with_capacity(n);
    for (j, x) in centres.into_iter().enumerate() {
        if ins.method == Placement::Lattice {
            placed.add(x, radii[j]);
        }
        let jit = ins.velocity_jitter;
        let v = [0, 1, 2].map(|a| {
            ins.velocity[a]
                + if jit > 0.0 {
                    rng.random_range(-jit..jit)
                } else {
                    0.0
                }
        });
        let q = match (&body, ins.orientation) {
            (Some(_), Orientation::Random) => random_quaternion(&mut rng),
            _ => [1.0, 0.0, 0.0, 0.0],
        };
        out.push(Draw {
            x,
            v,
            q,
            r: radii[j],
        });
    }
    Ok((body, out))
}

/// A uniformly random rotation: a normalised 4-vector of standard normals.
fn random_quaternion(rng: &mut impl Rng) -> [Real; 4] {
    let q: [Real; 4] = [0; 4].map(|_| StandardNormal.sample(rng));
    let m = q.iter().map(|c| c * c).sum::<Real>().sqrt();
    q.map(|c| c / m)
}

fn sphere_radii(ins: &InsertSpec, n: usize, rng: &mut impl Rng) -> Result<Vec<Real>, String> {
    let (lo, hi) = radius_bounds(ins);
    let r = ins.radius.unwrap_or(0.0);
    let s = ins.radius_sigma.unwrap_or(0.0);
    let draw = |rng: &mut dyn FnMut() -> Real| -> Result<Real, String> {
        for _ in 0..MAX_TRIES {
            let x = rng();
            if x >= lo && x <= hi {
                return Ok(x);
            }
        }
        Err(format!(
            "a distribution with mass in radius_min..=radius_max = {lo:e}..={hi:e} m"
        ))
    };
    let mut out = Vec::with_capacity(n);
    match ins.radius_distribution {
        RadiusDistribution::Constant => out.resize(n, r),
        RadiusDistribution::Uniform => {
            for _ in 0..n {
                out.push(if hi > lo {
                    rng.random_range(lo..=hi)
                } else {
                    lo
                });
            }
        }
        RadiusDistribution::Normal => {
            let d = Normal::new(r, s).map_err(|e| e.to_string())?;
            for _ in 0..n {
                out.push(draw(&mut || d.sample(rng))?);
            }
        }
        RadiusDistribution::Lognormal => {
            let d = LogNormal::new(r.ln(), s).map_err(|e| e.to_string())?;
            for _ in 0..n {
                out.push(draw(&mut || d.sample(rng))?);
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(insert: &str) -> Case {
        let text = format!(
            "version = 1\n[domain]\nroots = [1, 1, 1]\nroot_size = 0.02\n[dem]\nend_time = 0.01\n[dem.contact]\nkn = 100.0\n[[dem.walls]]\ntype = \"domain\"\n[[dem.insert]]\n{insert}\n"
        );
        case::parse(&text, "t.toml").unwrap()
    }

    /// Reference (exact): a normal truncated symmetrically about its mean keeps that
    /// mean; every radius lies within the bounds. Tolerance 4 σ/√n.
    #[test]
    fn normal_radii_are_truncated_symmetrically() {
        let c = case(
            "shape = \"sphere\"\ncount = 2000\nradius = 3e-4\nradius_distribution = \"normal\"\nradius_sigma = 5e-5\nradius_min = 2.5e-4\nradius_max = 3.5e-4\nlo = [0.0, 0.0, 0.0]\nhi = [0.02, 0.02, 0.02]\nmethod = \"random\"",
        );
        let b = build(&c).unwrap();
        let r: Vec<Real> = b.setup.particles.iter().map(|p| p.radius).collect();
        assert_eq!(r.len(), 2000);
        assert!(r.iter().all(|&x| (2.5e-4..=3.5e-4).contains(&x)));
        let mean = r.iter().sum::<Real>() / r.len() as Real;
        assert!(
            (mean - 3e-4).abs() < 4.0 * 5e-5 / (2000.0 as Real).sqrt(),
            "mean {mean:e}"
        );
    }

    /// Random insertion: every grain inside the region, no two bounding spheres
    /// overlapping (exact: the rejection test).
    #[test]
    fn random_insertion_is_clear_and_inside() {
        let c = case(
            "shape = \"sphere\"\ncount = 500\nradius_distribution = \"uniform\"\nradius_min = 3e-4\nradius_max = 6e-4\nlo = [0.0, 0.0, 0.0]\nhi = [0.02, 0.02, 0.01]\nmethod = \"random\"",
        );
        let b = build(&c).unwrap();
        let ps = &b.setup.particles;
        for (i, p) in ps.iter().enumerate() {
            for a in 0..3 {
                let hi = if a == 2 { 0.01 } else { 0.02 };
                assert!(p.x[a] - p.radius >= 0.0 && p.x[a] + p.radius <= hi);
            }
            for q in &ps[..i] {
                let d: Real = (0..3)
                    .map(|a| (p.x[a] - q.x[a]).powi(2))
                    .sum::<Real>()
                    .sqrt();
                assert!(d >= p.radius + q.radius, "{} and {} overlap", p.gid, q.gid);
            }
        }
    }
}
