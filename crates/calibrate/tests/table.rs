//! The calibration file: the same samples in any order give the same bytes;
//! `[twel.stochastic]` is accepted by the meso model's own
//! `twel::stochastic::Table::from_rows` (its grid, order and ranges) and looks
//! up each bin's σ at its centre; an empty bin is σ = T = 0, count 0; an
//! unresolved T is refused or written as its bound, as the caller asks; the
//! file reads back to the same value.

mod common;

use common::Ou;
use octograin_calibrate::{fit, Bins, Calibration, Error, Fit, Header, Params, Sample, Unresolved};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn header() -> Header {
    Header {
        case: "cases/array_re20.toml".into(),
        closure: "di-felice".into(),
        kernel: "gaussian".into(),
        filter_width: "3 d".into(),
        provenance: "test".into(),
    }
}

fn bins() -> Bins {
    Bins::new(&[0.0, 10.0, 100.0], &[0.4, 0.6, 0.8, 1.0]).unwrap()
}

/// Two OU bins, one of fixed particles, one sample on the last edges, one outside.
fn samples() -> Vec<Sample> {
    let ou = |run, re, eps, sigma, t| Ou {
        run,
        re,
        eps,
        m: 1.1,
        sigma,
        t,
        dt: 0.05,
        series: 20,
        len: 200,
    };
    let mut s = ou(0, 5.0, 0.5, 0.2, 0.1).samples(1);
    s.extend(ou(1, 50.0, 0.9, 0.1, 0.2).samples(2));
    s.extend(common::constant(2, 6, 40, 0.05, 50.0, 0.45));
    let edge = |run, re, eps| Sample {
        run,
        particle: 0,
        step: 0,
        t: 0.0,
        re,
        eps,
        c_bar: 1.0,
        c_d: 1.3,
    };
    s.push(edge(3, 100.0, 1.0)); // the last edges are in: bin (1, 2)
    s.push(edge(4, 100.5, 0.5)); // outside every bin
    s
}

fn fitted(s: &[Sample]) -> Fit {
    let p = Params {
        replicates: 50,
        ..Params::default()
    };
    fit(s, &bins(), &p).unwrap()
}

#[test]
fn shuffled_samples_give_the_same_file() {
    let s = samples();
    let a = Calibration::from_fit(&header(), &fitted(&s), Unresolved::LowerBound).unwrap();
    let mut t = s.clone();
    t.shuffle(&mut ChaCha8Rng::seed_from_u64(3));
    assert_ne!(s, t);
    let b = Calibration::from_fit(&header(), &fitted(&t), Unresolved::LowerBound).unwrap();
    assert_eq!(a.to_toml().unwrap(), b.to_toml().unwrap());
}

#[test]
fn the_twel_block_is_a_table_the_meso_model_accepts() {
    let f = fitted(&samples());
    assert_eq!((f.samples, f.outside), (samples().len(), 1));
    let c = Calibration::from_fit(&header(), &f, Unresolved::LowerBound).unwrap();
    let text = c.to_toml().unwrap();
    assert!(
        text.contains("[twel.stochastic]") && text.contains("[[bins]]"),
        "{text}"
    );
    let back = Calibration::from_toml(&text, "t.toml".as_ref()).unwrap();
    let table = back.table().expect("twel accepts the block");
    let st = &back.twel.stochastic;
    assert_eq!(st.table.len(), 6);
    // bin (0, 0) = OU at Re 5, ε 0.5; (1, 0) fixed particles; (1, 2) the edge sample
    assert_eq!(st.counts, vec![4000, 0, 0, 240, 0, 4001]);
    for (k, row) in st.table.iter().enumerate() {
        let p = table.lookup(row[0], row[1]);
        assert_eq!(
            (p.sigma, p.t, p.clamped),
            (row[2], row[3], false),
            "row {k}"
        );
        if st.counts[k] == 0 {
            assert_eq!((row[2], row[3]), (0.0, 0.0), "empty bin {k}");
        }
    }
    assert_eq!(&st.table[0][..2], &[5.0, 0.5]);
    // the fixed particles: T only bounded, flagged in both places
    assert!(!st.t_resolved[3] && !back.bins[3].t_resolved);
    assert_eq!(back.bins[3].t_lower_bound, Some(39.0 * 0.05));
    assert_eq!(back.bins[3].t, None);
    assert_eq!(st.table[3][3], 39.0 * 0.05);
    assert!(st.t_resolved[0] && back.bins[0].t.is_some());
    assert_eq!(back.calibration.header, header());
    assert_eq!(back.calibration.outside, 1);
}

#[test]
fn an_unresolved_time_is_refused_naming_the_bin_and_the_bound() {
    let e = Calibration::from_fit(&header(), &fitted(&samples()), Unresolved::Refuse).unwrap_err();
    assert!(
        matches!(e, Error::Unresolved { bin: 3, tau_max, .. } if tau_max == 39.0 * 0.05),
        "{e}"
    );
    let s = e.to_string();
    assert!(s.contains("bin 3") && s.contains("re [10, 100)"), "{s}");
}

#[test]
fn the_file_reads_back_to_the_same_value() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("calibrate_table");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("calibration.toml");
    let c = Calibration::from_fit(&header(), &fitted(&samples()), Unresolved::LowerBound).unwrap();
    c.write(&path).unwrap();
    assert!(!dir.join("calibration.toml.tmp").exists());
    let back = Calibration::read(&path).unwrap();
    assert_eq!(back, c);
    let e = Calibration::read(&dir.join("none.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("none.toml"), "{e}");
}
