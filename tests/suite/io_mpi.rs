//! The io layer under `mpirun -n 2`: running on two ranks "must not change what is
//! written — only who holds the cells".
//!
//! `two_ranks_write_what_one_rank_writes` runs this same test binary under
//! `mpirun -n 2` (the ignored `mpi_child` test), then compares with a one-rank run:
//! identical VTKHDF datasets except `CellData/rank`, identical checkpoint read back on
//! both ranks, and the same error on both ranks when only one rank's input is bad.
//! Skipped with a notice when `mpirun` is not installed.

use octograin::io::{
    read_checkpoint, write_checkpoint, write_unstructured, CellBlock, Checkpoint, Series,
};
use octograin::parallel::Comm;
use std::path::{Path, PathBuf};
use std::process::Command;

const RANKS: usize = 2;
const DIR_VAR: &str = "OCTOGRAIN_IO_MPI_DIR";

/// A 3×3×3 grid of cubes with a field, as (origins, sizes, levels, field).
fn grid() -> (Vec<[f64; 3]>, Vec<f64>, Vec<u8>, Vec<f64>) {
    let h = 1.0 / 3.0;
    let origins: Vec<[f64; 3]> = (0..27)
        .map(|c| {
            [
                (c % 3) as f64 * h,
                ((c / 3) % 3) as f64 * h,
                (c / 9) as f64 * h,
            ]
        })
        .collect();
    let field = origins
        .iter()
        .map(|o| (o[0] - 0.1 * o[1]).exp() + o[2])
        .collect();
    (origins, vec![h; 27], vec![1; 27], field)
}

fn checkpoint() -> Checkpoint {
    Checkpoint {
        format_version: octograin::io::CHECKPOINT_FORMAT_VERSION,
        step: 7,
        time: 0.7,
        domain_roots: [1, 1, 1],
        domain_origin: [0.0; 3],
        root_size: 1.0,
        periodic: [false, true, false],
        leaves: (0..27).collect(),
        fields: vec![("p".into(), grid().3)],
        case_text: "name = \"mpi\"\n".into(),
    }
}

/// This rank's contiguous share of 0..n.
fn share(n: usize, rank: usize, size: usize) -> std::ops::Range<usize> {
    n * rank / size..n * (rank + 1) / size
}

/// Everything the child and the one-rank reference both write, into `dir`.
fn write_all(comm: &Comm, dir: &Path) {
    let (origins, sizes, levels, field) = grid();
    let r = share(sizes.len(), comm.rank(), comm.size());
    let block = CellBlock {
        origins: &origins[r.clone()],
        sizes: &sizes[r.clone()],
        levels: &levels[r.clone()],
    };
    write_unstructured(comm, &dir.join("grid.vtkhdf"), &block, &[("p", &field[r])]).unwrap();
    write_checkpoint(comm, &dir.join("run.ck.h5"), &checkpoint()).unwrap();
    let mut series = Series::create(dir, "grid");
    series.record(comm, 0, 0.0).unwrap();
    series.record(comm, 5, 0.5).unwrap();
    let resumed = Series::resume(comm, dir, "grid", 4).unwrap();
    assert_eq!(resumed.entries().len(), 1);
}

#[test]
#[ignore = "run under mpirun by two_ranks_write_what_one_rank_writes"]
fn mpi_child() {
    let Some(dir) = std::env::var_os(DIR_VAR).map(PathBuf::from) else {
        return;
    };
    let (comm, _guard) = Comm::init();
    assert_eq!(comm.size(), RANKS);
    write_all(&comm, &dir);

    let ck = read_checkpoint(&comm, &dir.join("run.ck.h5")).unwrap();
    assert_eq!(
        ck.checksum(),
        checkpoint().checksum(),
        "rank {} got a different checkpoint",
        comm.rank()
    );

    // Only rank 1's field is short: every rank must return that same error.
    let (origins, sizes, levels, field) = grid();
    let r = share(sizes.len(), comm.rank(), comm.size());
    let mut mine = field[r.clone()].to_vec();
    if comm.rank() == 1 {
        mine.pop();
    }
    let block = CellBlock {
        origins: &origins[r.clone()],
        sizes: &sizes[r.clone()],
        levels: &levels[r],
    };
    let bad =
        write_unstructured(&comm, &dir.join("bad.vtkhdf"), &block, &[("p", &mine)]).unwrap_err();
    let missing = read_checkpoint(&comm, &dir.join("nope.h5")).unwrap_err();
    std::fs::write(
        dir.join(format!("errors.{}", comm.rank())),
        format!("{bad}\n{missing}\n"),
    )
    .unwrap();
    comm.barrier();
}

fn read_all<T: hdf5::H5Type>(path: &Path, name: &str) -> Vec<T> {
    hdf5::File::open(path)
        .unwrap()
        .dataset(name)
        .unwrap()
        .read_raw()
        .unwrap()
}

#[test]
fn two_ranks_write_what_one_rank_writes() {
    if Command::new("mpirun").arg("--version").output().is_err() {
        println!("NOTICE: skipping the two-rank io test: no mpirun");
        return;
    }
    let base =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("io_mpi-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (one, two) = (base.join("one"), base.join("two"));
    std::fs::create_dir_all(&one).unwrap();
    std::fs::create_dir_all(&two).unwrap();
    write_all(&Comm::Serial, &one);

    let out = Command::new("mpirun")
        .args([
            "--allow-run-as-root",
            "--oversubscribe",
            "-n",
            &RANKS.to_string(),
        ])
        .arg(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "io_mpi::mpi_child",
            "--ignored",
            "--test-threads=1",
            "--nocapture",
        ])
        .env(DIR_VAR, &two)
        .output()
        .expect("running mpirun");
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "two-rank child failed:\n{log}");

    let (v1, v2) = (one.join("grid.vtkhdf"), two.join("grid.vtkhdf"));
    for name in ["Points", "VTKHDF/CellData/p"]
        .iter()
        .map(|n| n.strip_prefix("VTKHDF/").unwrap_or(n))
    {
        let name = format!("VTKHDF/{name}");
        let (a, b) = (read_all::<f64>(&v1, &name), read_all::<f64>(&v2, &name));
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()) && a.len() == b.len(),
            "{name} differs"
        );
    }
    for name in ["Connectivity", "Offsets", "NumberOfCells"] {
        let name = format!("VTKHDF/{name}");
        assert_eq!(
            read_all::<i64>(&v1, &name),
            read_all::<i64>(&v2, &name),
            "{name} differs"
        );
    }
    let owners = read_all::<i32>(&v2, "VTKHDF/CellData/rank");
    assert_eq!(
        owners,
        (0..27)
            .map(|c| if c < 13 { 0 } else { 1 })
            .collect::<Vec<i32>>()
    );

    let c1 = read_checkpoint(&Comm::Serial, &one.join("run.ck.h5")).unwrap();
    let c2 = read_checkpoint(&Comm::Serial, &two.join("run.ck.h5")).unwrap();
    assert_eq!(c1.checksum(), c2.checksum());
    assert_eq!(
        std::fs::read(one.join("grid.vtkhdf.series")).unwrap(),
        std::fs::read(two.join("grid.vtkhdf.series")).unwrap()
    );

    let e0 = std::fs::read_to_string(two.join("errors.0")).unwrap();
    let e1 = std::fs::read_to_string(two.join("errors.1")).unwrap();
    assert_eq!(e0, e1, "ranks returned different errors");
    assert!(
        e0.contains("bad.vtkhdf") && e0.contains("field `p` has 13 values"),
        "{e0}"
    );
    assert!(e0.contains("nope.h5: no such file"), "{e0}");
    std::fs::remove_dir_all(&base).unwrap();
}
