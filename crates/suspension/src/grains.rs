//! The free DLM/FD particles as DEM grains: global id k for the k-th free particle,
//! the same centre, velocities, orientation (the principal frame in both models),
//! mass ρ_p V_p and principal inertia; a sphere's radius grown by half the
//! roughness height (`params`). The walls are the domain's bounded sides
//! (`dlmfd::motion::contact_walls`: walls, and inlets and outflows, which stop
//! the particles as a distributor plate or a screen does), moved inwards by
//! half the roughness; the DEM's gravity is zero (the
//! buoyant weight is in the held load). The DEM is periodic along the domain's
//! periodic axes (`periodic_of`): it wraps a centre that crosses a periodic side
//! as the DLM/FD does (`dlmfd::images`, the same formula) and puts the contacts
//! between a grain and the images of the others.
//!
//! The DEM grains are the particles of every rank (the DLM/FD particle set is on
//! every rank): each rank runs the same DEM on `Comm::Serial`, so the contacts are
//! the same bits on any number of ranks.

use dem::particles::SPHERE;
use dem::{Params, Plane, Setup};
use dlmfd::{Motion, Particle};
use math::{Real, Vec3};

use super::{ContactParams, SuspensionError};

/// The indices of the free particles, in global-id order.
pub fn free_indices(particles: &[Particle]) -> Vec<usize> {
    (0..particles.len())
        .filter(|&i| particles[i].motion == Motion::Free)
        .collect()
}

/// The DEM set-up of the free `particles` against `walls` (a point and the
/// inward normal of each, `dlmfd::motion::contact_walls`).
pub fn setup(
    walls: &[(Vec3, Vec3)],
    particles: &[Particle],
    contact: &ContactParams,
) -> Result<Setup, SuspensionError> {
    setup_on(walls, [None; 3], particles, contact)
}

/// The DEM's periodic axes of `domain`: [lo, hi] along each periodic one.
pub fn periodic_of(domain: &octree::Domain) -> [Option<[Real; 2]>; 3] {
    let (o, l, p) = (domain.origin(), domain.lengths(), domain.periodic());
    std::array::from_fn(|a| p[a].then_some([o[a], o[a] + l[a]]))
}

/// `setup`, the DEM periodic along the axes of `periodic` (`periodic_of`).
pub fn setup_on(
    walls: &[(Vec3, Vec3)],
    periodic: [Option<[Real; 2]>; 3],
    particles: &[Particle],
    contact: &ContactParams,
) -> Result<Setup, SuspensionError> {
    contact.check()?;
    if let Some(i) = (0..particles.len()).find(|&i| particles[i].motion != Motion::Free) {
        return Err(SuspensionError::Particle {
            index: i,
            why: format!(
                "is {:?}: particle contacts through the DEM take free particles only",
                particles[i].motion
            ),
        });
    }
    let mut params = Params::new(contact.pair, contact.wall);
    params.gravity = [0.0; 3];
    params.periodic = periodic;
    if let Some(l) = &contact.lubrication {
        if let Some(i) = particles.iter().position(|p| !p.shape.is_sphere()) {
            return Err(SuspensionError::Particle {
                index: i,
                why: "not a sphere: the lubrication correction is for spheres".into(),
            });
        }
        // the Verlet list must hold every pair within the cut-off
        let r_min = particles
            .iter()
            .map(|p| p.radius)
            .fold(Real::INFINITY, Real::min);
        params.skin = Some((0.2 * r_min).max(1.01 * l.cutoff));
    }
    let mut setup = Setup::new(params);
    let half = 0.5 * contact.roughness;
    // one DEM shape per distinct polyhedron (by name, size and volume)
    let mut known: Vec<(String, u64, u64, u32)> = Vec::new();
    for (k, p) in particles.iter().enumerate() {
        let shape = if p.shape.is_sphere() {
            SPHERE
        } else if p.shape.spheroid_axes().is_some() {
            return Err(SuspensionError::Particle {
                index: k,
                why: "a spheroid: the DEM's contact laws take spheres and polyhedra".into(),
            });
        } else {
            if half > 0.0 {
                return Err(SuspensionError::Particle {
                    index: k,
                    why: "a polyhedron with a roughness height: roughness is for spheres (set roughness = 0)".into(),
                });
            }
            let key = (
                p.shape.name().to_string(),
                p.bounding_radius().to_bits(),
                p.volume().to_bits(),
            );
            match known
                .iter()
                .find(|s| (&s.0, s.1, s.2) == (&key.0, key.1, key.2))
            {
                Some(s) => s.3,
                None => {
                    let id = setup.add_shape(p.shape.clone());
                    known.push((key.0, key.1, key.2, id));
                    id
                }
            }
        };
        let radius = if shape == SPHERE {
            p.radius + half
        } else {
            p.bounding_radius()
        };
        setup.particles.push(dem::Particle {
            gid: k as u64,
            x: p.centre,
            v: p.velocity,
            w: p.omega,
            q: p.orientation,
            radius,
            mass: p.mass(),
            inertia: p.shape.inertia(p.radius, p.density),
            shape,
        });
    }
    for (k, &(x0, n)) in walls.iter().enumerate() {
        let x: [Real; 3] = std::array::from_fn(|a| x0[a] + half * n[a]);
        setup.walls.push(Plane::new(k, x, n)?);
    }
    Ok(setup)
}
