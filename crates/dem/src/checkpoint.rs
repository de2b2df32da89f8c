//! DEM checkpoints: the engine's state written to one file, and an engine
//! rebuilt from one (the case layer supplies the setup: `--restart`).
//!
//! A checkpoint is taken between `Dem::run` calls, where every step is closed (the
//! velocities are at the end of the step): what the next step needs is each grain's
//! record (position, velocity, angular velocity, orientation, radius, mass,
//! inertia, shape), its force and torque (the next opening kick uses them), its
//! position at the last rebuild, its wall and wall-vertex histories, and the
//! touching pairs' tangential histories. The file (`NAME_000042.dem.ckpt`,
//! little-endian f64 words; ids as bit patterns) holds them gathered over ranks in
//! global-id order, so any rank count reads it back:
//!
//! ```text
//! [MAGIC, FORMAT, n, walls, histories, step, time, rebuilds]
//! n × [record (domain::RECORD), f, t, x at the last rebuild,
//!      wall histories (3 walls), k, vertex histories (3 k)]
//! histories × [gid a, gid b, shear]
//! ```
//!
//! A restart rebuilds the engine from the case with these grains (the start-up
//! overlap check is off: a checkpoint may be taken mid-impact) placed where they
//! were at the last rebuild, so that the pair list, the periodic images, the
//! wrapping into the box and the Verlet skin are those of the run that wrote it;
//! then it puts the positions and the rest of the state back and continues bit for
//! bit, periodic axes included (a rebuild wraps grains into the box: a wrap moved
//! to another step would change the rounding of every later position). Format 1
//! files (no rebuild positions) restart from a rebuild at the restart: bit for bit
//! without periodic axes, to rounding along them.

use std::path::{Path, PathBuf};

use crate::broad::History;
use crate::domain::{pack, unpack, RECORD};
use crate::{Dem, DemError, Particle, Setup};
use io::DEM_CHECKPOINT_MAGIC as MAGIC;
use math::Vec3;
use parallel::Comm;

const FORMAT: f64 = 2.0;
/// The format before the rebuild positions were kept (still read).
const FORMAT_1: f64 = 1.0;
const HEADER: usize = 8;

fn fail(path: &Path, why: String) -> DemError {
    DemError::Checkpoint {
        file: path.to_path_buf(),
        why,
    }
}

/// Write the checkpoint of `dem` to `path` (rank 0 writes). Collective.
pub fn save(comm: &Comm, dem: &Dem, path: &Path) -> Result<(), DemError> {
    let ps = &dem.particles;
    let nw = ps.walls;
    let mut recs = Vec::new();
    for i in 0..ps.n_owned {
        let mut one = Vec::new();
        pack(&ps.get(i), &mut one);
        one.extend_from_slice(&ps.f[i]);
        one.extend_from_slice(&ps.t[i]);
        one.extend_from_slice(dem.x_ref.get(i).unwrap_or(&ps.x[i]));
        for s in &ps.wall_shear[i * nw..(i + 1) * nw] {
            one.extend_from_slice(s);
        }
        let vs = dem.vertex_shear.get(i).map_or(&[][..], |v| &v[..]);
        one.push(vs.len() as f64);
        for s in vs {
            one.extend_from_slice(s);
        }
        // A length word first, so that records of different sizes can be sorted.
        recs.push(one.len() as f64);
        recs.extend(one);
    }
    let mut hist = Vec::new();
    for h in dem.histories() {
        // A pair shared by two ranks is kept by the owner of its lower id.
        if dem.find(h.key.0).is_some() {
            hist.extend_from_slice(&[f64::from_bits(h.key.0), f64::from_bits(h.key.1)]);
            hist.extend_from_slice(&h.shear);
        }
    }
    let recs = comm.allgatherv(&recs);
    let hist = comm.allgatherv(&hist);
    let mut failure = String::new();
    if comm.is_root() {
        let mut order: Vec<&[f64]> = Vec::new();
        let mut at = 0;
        while at < recs.len() {
            let len = recs[at] as usize;
            order.push(&recs[at + 1..at + 1 + len]);
            at += 1 + len;
        }
        order.sort_unstable_by_key(|r| r[0].to_bits());
        let mut words = vec![
            MAGIC,
            FORMAT,
            order.len() as f64,
            nw as f64,
            (hist.len() / 5) as f64,
            dem.stats.steps as f64,
            dem.stats.time,
            dem.stats.rebuilds as f64,
        ];
        for r in order {
            words.extend_from_slice(r);
        }
        words.extend_from_slice(&hist);
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        let tmp = io::tmp_path(path);
        if let Err(e) = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path)) {
            failure = format!("{}: cannot write the checkpoint: {e}", path.display());
        }
    }
    let all = comm.allgatherv(&failure.bytes().map(|b| b as u64).collect::<Vec<_>>());
    if all.is_empty() {
        Ok(())
    } else {
        let text: String = all.iter().map(|&b| b as u8 as char).collect();
        Err(DemError::Checkpoint {
            file: path.to_path_buf(),
            why: text,
        })
    }
}

/// One grain's saved state besides its record.
struct Saved {
    f: Vec3,
    t: Vec3,
    /// the position at the last rebuild (None: a format 1 file)
    x_ref: Option<Vec3>,
    wall: Vec<Vec3>,
    vertex: Vec<Vec3>,
}

/// A checkpoint read back: the grains, their saved states, the pairs' histories
/// and the counters.
pub struct Checkpoint {
    file: PathBuf,
    walls: usize,
    particles: Vec<Particle>,
    saved: Vec<(u64, Saved)>,
    hist: Vec<History>,
    step: u64,
    time: f64,
    rebuilds: u64,
}

/// Read the checkpoint at `path`.
pub fn read(path: &Path) -> Result<Checkpoint, DemError> {
    let bytes = std::fs::read(path).map_err(|e| fail(path, format!("cannot read it: {e}")))?;
    if bytes.len() % 8 != 0 || bytes.len() < 8 * HEADER {
        return Err(fail(path, "not a DEM checkpoint (length)".into()));
    }
    let w: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    if w[0] != MAGIC || !(w[1] == FORMAT || w[1] == FORMAT_1) {
        return Err(fail(path, "not a DEM checkpoint of format 1 or 2".into()));
    }
    // words of the rebuild position in a grain's saved state
    let xr = if w[1] == FORMAT { 3 } else { 0 };
    let (n, nw, nh) = (w[2] as usize, w[3] as usize, w[4] as usize);
    let (step, time, rebuilds) = (w[5] as u64, w[6], w[7] as u64);
    let three =
        |s: &[f64]| -> Vec<Vec3> { s.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect() };
    let mut particles = Vec::with_capacity(n);
    let mut saved: Vec<(u64, Saved)> = Vec::with_capacity(n);
    let mut at = HEADER;
    let short = || fail(path, "truncated".into());
    for _ in 0..n {
        let fixed = RECORD + 6 + xr + 3 * nw + 1;
        let r = w.get(at..at + fixed).ok_or_else(short)?;
        let p = unpack(&r[..RECORD]);
        let o = RECORD;
        let k = r[o + 6 + xr + 3 * nw] as usize;
        let vs = w.get(at + fixed..at + fixed + 3 * k).ok_or_else(short)?;
        let ow = o + 6 + xr;
        saved.push((
            p.gid,
            Saved {
                f: [r[o], r[o + 1], r[o + 2]],
                t: [r[o + 3], r[o + 4], r[o + 5]],
                x_ref: (xr == 3).then(|| [r[o + 6], r[o + 7], r[o + 8]]),
                wall: three(&r[ow..ow + 3 * nw]),
                vertex: three(vs),
            },
        ));
        particles.push(p);
        at += fixed + 3 * k;
    }
    let hist: Vec<History> = w
        .get(at..at + 5 * nh)
        .ok_or_else(short)?
        .chunks_exact(5)
        .map(|h| History {
            key: (h[0].to_bits(), h[1].to_bits()),
            shear: [h[2], h[3], h[4]],
        })
        .collect();
    Ok(Checkpoint {
        file: path.to_path_buf(),
        walls: nw,
        particles,
        saved,
        hist,
        step,
        time,
        rebuilds,
    })
}

impl Dem {
    /// The engine of `setup` (its walls, shapes and laws) with the state of
    /// `ck`. Collective.
    pub fn resume(comm: &Comm, mut setup: Setup, ck: Checkpoint) -> Result<Dem, DemError> {
        let Checkpoint {
            file,
            walls: nw,
            particles,
            mut saved,
            hist,
            step,
            time,
            rebuilds,
        } = ck;
        let path = file.as_path();
        if setup.walls.len() != nw {
            return Err(fail(
                path,
                format!("it has {nw} walls, the case {}", setup.walls.len()),
            ));
        }
        if particles
            .iter()
            .any(|p| p.shape as usize >= setup.shapes.len())
        {
            return Err(fail(
                path,
                "its grains use shapes the case does not define".into(),
            ));
        }
        saved.sort_unstable_by_key(|s| s.0);
        let at_rebuild = |gid: u64| {
            let k = saved.binary_search_by_key(&gid, |s| s.0).ok()?;
            saved[k].1.x_ref
        };
        // the grains where the last rebuild left them: the same list and images
        setup.particles = particles
            .iter()
            .map(|p| Particle {
                x: at_rebuild(p.gid).unwrap_or(p.x),
                ..*p
            })
            .collect();
        setup.params.max_overlap = 1.0;
        let mut dem = Dem::new(comm, setup).map_err(|e| fail(path, e.to_string()))?;
        dem.rebuild_with(comm, hist);
        let now: Vec<(u64, Vec3)> = {
            let mut v: Vec<(u64, Vec3)> = particles.iter().map(|p| (p.gid, p.x)).collect();
            v.sort_unstable_by_key(|p| p.0);
            v
        };
        let ps = &mut dem.particles;
        for i in 0..ps.n_owned {
            let k = saved
                .binary_search_by_key(&ps.gid[i], |s| s.0)
                .map_err(|_| fail(path, format!("grain {} is missing", ps.gid[i])))?;
            let s = &saved[k].1;
            if s.x_ref.is_some() {
                let j = now
                    .binary_search_by_key(&ps.gid[i], |p| p.0)
                    .map_err(|_| fail(path, format!("grain {} is missing", ps.gid[i])))?;
                ps.x[i] = now[j].1;
            }
            ps.f[i] = s.f;
            ps.t[i] = s.t;
            ps.wall_shear[i * nw..(i + 1) * nw].copy_from_slice(&s.wall);
            dem.vertex_shear[i] = s.vertex.clone();
        }
        dem.started = true;
        dem.pack_hot(0);
        dem.stats.steps = step;
        dem.stats.time = time;
        dem.stats.rebuilds = rebuilds;
        Ok(dem)
    }
}
