//! VTKHDF output read back by h5py and by VTK's own reader (what ParaView uses).
//!
//! Mesh: the unit cube as 2×2×2 root cells, one of them refined once, so 7 + 8 = 15
//! hexahedra of two sizes. Expected: VTK sees 15 hexahedra whose volumes are
//! positive (VTK point order respected) and sum to 1, and the field read back equals
//! the field written, bit for bit.

use octograin::io::{tmp_path, write_unstructured, CellBlock, IoError};
use octograin::parallel::Comm;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Mesh {
    origins: Vec<[f64; 3]>,
    sizes: Vec<f64>,
    levels: Vec<u8>,
}

impl Mesh {
    fn block(&self) -> CellBlock<'_> {
        CellBlock {
            origins: &self.origins,
            sizes: &self.sizes,
            levels: &self.levels,
        }
    }
}

/// 2×2×2 cells of edge 1/2 in the unit cube; the one at the origin split into 8.
fn two_level_mesh() -> Mesh {
    let mut m = Mesh {
        origins: vec![],
        sizes: vec![],
        levels: vec![],
    };
    for k in 0..2 {
        for j in 0..2 {
            for i in 0..2 {
                let o = [i as f64 * 0.5, j as f64 * 0.5, k as f64 * 0.5];
                if (i, j, k) == (0, 0, 0) {
                    for c in 0..8 {
                        let (a, b, d) =
                            ((c & 1) as f64, ((c >> 1) & 1) as f64, ((c >> 2) & 1) as f64);
                        m.origins
                            .push([o[0] + a * 0.25, o[1] + b * 0.25, o[2] + d * 0.25]);
                        m.sizes.push(0.25);
                        m.levels.push(2);
                    }
                } else {
                    m.origins.push(o);
                    m.sizes.push(0.5);
                    m.levels.push(1);
                }
            }
        }
    }
    m
}

/// A field that is not exactly representable in decimal: x + 2y + 3z at the centre, / 3.
fn field(m: &Mesh) -> Vec<f64> {
    m.origins
        .iter()
        .zip(&m.sizes)
        .map(|(o, &h)| ((o[0] + h / 2.0) + 2.0 * (o[1] + h / 2.0) + 3.0 * (o[2] + h / 2.0)) / 3.0)
        .collect()
}

use crate::common::Scratch;

const PREFIX: &str = "io_vtkhdf";

/// The project venv (scripts/setup.sh), or `$OCTOGRAIN_PYTHON`.
fn venv_python() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("OCTOGRAIN_PYTHON") {
        return Some(PathBuf::from(p));
    }
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    p.exists().then_some(p)
}

#[test]
fn written_file_has_the_vtkhdf_layout() {
    let m = two_level_mesh();
    let p = field(&m);
    let dir = Scratch::new(PREFIX, "layout");
    let path = dir.join("mesh.vtkhdf");
    write_unstructured(&Comm::Serial, &path, &m.block(), &[("p", &p)]).unwrap();
    assert!(
        !tmp_path(&path).exists(),
        "the tmp file must be renamed away"
    );

    let f = hdf5::File::open(&path).unwrap();
    let g = f.group("VTKHDF").unwrap();
    assert_eq!(
        g.attr("Version").unwrap().read_raw::<i64>().unwrap(),
        vec![2, 1]
    );
    let ty: hdf5::types::FixedAscii<16> = g.attr("Type").unwrap().read_scalar().unwrap();
    assert_eq!(ty.as_str(), "UnstructuredGrid");
    let n = m.sizes.len();
    assert_eq!(
        g.dataset("NumberOfCells")
            .unwrap()
            .read_raw::<i64>()
            .unwrap(),
        vec![n as i64]
    );
    assert_eq!(
        g.dataset("NumberOfPoints")
            .unwrap()
            .read_raw::<i64>()
            .unwrap(),
        vec![8 * n as i64]
    );
    assert_eq!(g.dataset("Points").unwrap().shape(), vec![8 * n, 3]);
    let offsets = g.dataset("Offsets").unwrap().read_raw::<i64>().unwrap();
    assert_eq!(offsets.len(), n + 1);
    assert_eq!(*offsets.last().unwrap(), 8 * n as i64);
    assert!(g
        .dataset("Types")
        .unwrap()
        .read_raw::<u8>()
        .unwrap()
        .iter()
        .all(|&t| t == 12));

    // Corner 6 of a hexahedron is the far corner (1,1,1).
    let points = g.dataset("Points").unwrap().read_raw::<f64>().unwrap();
    let far = &points[6 * 3..7 * 3];
    assert_eq!(far, &[0.25, 0.25, 0.25]);

    let cd = g.group("CellData").unwrap();
    let back = cd.dataset("p").unwrap().read_raw::<f64>().unwrap();
    assert!(back.iter().zip(&p).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(
        cd.dataset("level").unwrap().read_raw::<i32>().unwrap()[0],
        2
    );
    assert!(cd
        .dataset("rank")
        .unwrap()
        .read_raw::<i32>()
        .unwrap()
        .iter()
        .all(|&r| r == 0));
}

#[test]
fn h5py_and_vtk_reader_see_the_cells_and_field() {
    let Some(python) = venv_python() else {
        println!("NOTICE: skipping the h5py/VTK check: no .venv (run scripts/setup.sh)");
        return;
    };
    let m = two_level_mesh();
    let p = field(&m);
    let dir = Scratch::new(PREFIX, "vtk");
    let path = dir.join("mesh.vtkhdf");
    write_unstructured(
        &Comm::Serial,
        &path,
        &m.block(),
        &[("p", &p), ("q", &m.sizes)],
    )
    .unwrap();

    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/check_vtkhdf.py");
    let out = Command::new(&python)
        .arg(&script)
        .arg(&path)
        .arg(m.sizes.len().to_string())
        .arg("p")
        // `{:?}` prints the shortest decimal that round-trips, so Python parses the same bits.
        .args(p.iter().map(|v| format!("{v:?}")))
        .args(["--volume", "1.0"])
        .output()
        .expect("running the venv python");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{text}");
    assert!(out.status.success(), "check_vtkhdf.py failed:\n{text}");
}

#[test]
fn field_of_the_wrong_length_is_refused_and_writes_nothing() {
    let m = two_level_mesh();
    let short = vec![0.0; m.sizes.len() - 1];
    let dir = Scratch::new(PREFIX, "short");
    let path = dir.join("mesh.vtkhdf");
    let err = write_unstructured(&Comm::Serial, &path, &m.block(), &[("p", &short)]).unwrap_err();
    assert!(matches!(err, IoError::InvalidData { .. }), "{err}");
    assert!(
        err.to_string().contains("mesh.vtkhdf") && err.to_string().contains("`p`"),
        "{err}"
    );
    assert!(!path.exists() && !tmp_path(&path).exists());
}

#[test]
fn reserved_field_name_is_refused() {
    let m = two_level_mesh();
    let dir = Scratch::new(PREFIX, "reserved");
    let path = dir.join("mesh.vtkhdf");
    let err =
        write_unstructured(&Comm::Serial, &path, &m.block(), &[("level", &m.sizes)]).unwrap_err();
    assert!(err.to_string().contains("`level`"), "{err}");
}

#[test]
fn failed_write_keeps_the_previous_file() {
    let m = two_level_mesh();
    let p = field(&m);
    let dir = Scratch::new(PREFIX, "keep");
    let path = dir.join("mesh.vtkhdf");
    write_unstructured(&Comm::Serial, &path, &m.block(), &[("p", &p)]).unwrap();
    let before = std::fs::read(&path).unwrap();
    // A directory where the tmp file should go makes the next write fail.
    std::fs::create_dir(tmp_path(&path)).unwrap();
    let err = write_unstructured(&Comm::Serial, &path, &m.block(), &[("p", &m.sizes)]).unwrap_err();
    assert!(err.to_string().contains("mesh.vtkhdf.tmp"), "{err}");
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

#[test]
fn empty_mesh_is_a_valid_file() {
    let m = Mesh {
        origins: vec![],
        sizes: vec![],
        levels: vec![],
    };
    let dir = Scratch::new(PREFIX, "empty");
    let path = dir.join("mesh.vtkhdf");
    write_unstructured(&Comm::Serial, &path, &m.block(), &[("p", &[])]).unwrap();
    let f = hdf5::File::open(&path).unwrap();
    let offsets = f
        .dataset("VTKHDF/Offsets")
        .unwrap()
        .read_raw::<i64>()
        .unwrap();
    assert_eq!(offsets, vec![0]);
}
