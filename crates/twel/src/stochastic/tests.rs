//! The Ornstein–Uhlenbeck process against its exact statistics (stationary
//! variance σ², lag-1 autocorrelation a = e^(−Δt/T); Gillespie 1996), with
//! tolerances of four standard errors of the estimators for the sample size;
//! the draws' independence of call order; the table's checks and interpolation
//! (exact identities).

use super::*;

/// Stationary series of `n` steps of one grain, from the stationary start.
fn series(f: &Fluctuation, id: u64, p: &Params, dt: Real, n: usize) -> Vec<Real> {
    let mut c = f.start(id, 0, p.sigma);
    let mut out = Vec::with_capacity(n);
    for step in 1..=n as u64 {
        c = f.advance(c, p, dt, id, step);
        out.push(c);
    }
    out
}

fn moments(x: &[Real]) -> (Real, Real, Real) {
    let n = x.len() as Real;
    let m = x.iter().sum::<Real>() / n;
    let var = x.iter().map(|v| (v - m) * (v - m)).sum::<Real>() / n;
    let lag1 = x.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<Real>() / ((n - 1.0) * var);
    (m, var, lag1)
}

/// Var(C′) → σ², corr(C′ₙ, C′ₙ₊₁) → a. For an AR(1) series of N values the
/// sample variance has standard error σ² √(2(1+a²)/((1−a²)N)) and the lag-1
/// autocorrelation √((1−a²)/N) (Bartlett 1946); the mean σ √((1+a)/((1−a)N)).
#[test]
fn stationary_variance_and_correlation_are_exact() {
    let f = Fluctuation { seed: 2017 };
    let p = Params {
        sigma: 0.3,
        t: 0.5,
        clamped: false,
        empty: None,
    };
    let dt = 0.1;
    let a = decay(dt, p.t);
    let n = 200_000;
    let x = series(&f, 42, &p, dt, n);
    let (m, var, lag1) = moments(&x);
    let nn = n as Real;
    let s2 = p.sigma * p.sigma;
    let se_var = s2 * (2.0 * (1.0 + a * a) / ((1.0 - a * a) * nn)).sqrt();
    let se_lag = ((1.0 - a * a) / nn).sqrt();
    let se_m = p.sigma * ((1.0 + a) / ((1.0 - a) * nn)).sqrt();
    assert!(
        (var - s2).abs() < 4.0 * se_var,
        "var {var} vs {s2} (se {se_var})"
    );
    assert!(
        (lag1 - a).abs() < 4.0 * se_lag,
        "lag-1 {lag1} vs {a} (se {se_lag})"
    );
    assert!(m.abs() < 4.0 * se_m, "mean {m} (se {se_m})");
}

/// T = 0: a = 0 and C′ = σ ξ exactly (white noise, lag-1 correlation within 4/√N of 0).
#[test]
fn zero_correlation_time_is_white_noise() {
    let f = Fluctuation { seed: 7 };
    let p = Params {
        sigma: 0.2,
        t: 0.0,
        clamped: false,
        empty: None,
    };
    assert_eq!(decay(0.01, 0.0), 0.0);
    let c = f.advance(123.0, &p, 0.01, 5, 9);
    assert_eq!(c, 0.2 * noise::standard_normal(7, 5, 9));
    let n = 50_000;
    let (_, var, lag1) = moments(&series(&f, 1, &p, 0.01, n));
    assert!(lag1.abs() < 4.0 / (n as Real).sqrt(), "lag-1 {lag1}");
    let se = 0.04 * (2.0 / n as Real).sqrt();
    assert!((var - 0.04).abs() < 4.0 * se, "var {var}");
}

/// Exact identity: the draw for (seed, id, step) is the same whatever was drawn
/// before, in any order (what makes ranks and restarts agree bit for bit).
#[test]
fn draws_do_not_depend_on_call_order() {
    let ids = [0u64, 1, 17, 1 << 40];
    let steps = [0u64, 1, 2, 99, u64::MAX];
    let forward: Vec<u64> = ids
        .iter()
        .flat_map(|&i| {
            steps
                .iter()
                .map(move |&s| noise::standard_normal(3, i, s).to_bits())
        })
        .collect();
    let mut backward = Vec::new();
    for &s in steps.iter().rev() {
        for &i in ids.iter().rev() {
            backward.push(((i, s), noise::standard_normal(3, i, s).to_bits()));
        }
    }
    for (k, &i) in ids.iter().enumerate() {
        for (l, &s) in steps.iter().enumerate() {
            let b = backward.iter().find(|e| e.0 == (i, s)).unwrap().1;
            assert_eq!(forward[k * steps.len() + l], b);
        }
    }
    // different seed, id or step: a different draw
    let x = noise::standard_normal(3, 1, 2);
    assert_ne!(x, noise::standard_normal(4, 1, 2));
    assert_ne!(x, noise::standard_normal(3, 2, 2));
    assert_ne!(x, noise::standard_normal(3, 1, 3));
}

/// Exact identity: a run resumed at step 50 from the saved C′ alone continues
/// with the same bits as the run that went through (no generator state).
#[test]
fn restart_from_the_saved_value_is_bit_identical() {
    let f = Fluctuation { seed: 99 };
    let p = Params {
        sigma: 0.4,
        t: 0.03,
        clamped: false,
        empty: None,
    };
    let run = |from: u64, c0: Real, to: u64| {
        let mut c = c0;
        for step in from + 1..=to {
            c = f.advance(c, &p, 0.01, 8, step);
        }
        c
    };
    let c0 = f.start(8, 0, p.sigma);
    let saved = run(0, c0, 50);
    assert_eq!(run(0, c0, 100).to_bits(), run(50, saved, 100).to_bits());
}

/// The clip keeps C_d^t in [0, 2 C̄] and scales the force by C_d^t/C̄.
#[test]
fn clip_keeps_the_drag_coefficient_non_negative() {
    assert_eq!(clipped(-5.0, 2.0), -2.0);
    assert_eq!(clipped(0.5, 2.0), 0.5);
    assert_eq!(total_force([1.0, -2.0, 0.0], 2.0, -5.0), [0.0, -0.0, 0.0]);
    assert_eq!(total_force([1.0, -2.0, 0.0], 2.0, 1.0), [1.5, -3.0, 0.0]);
    assert_eq!(
        total_force([1.0, 0.0, 0.0], Real::INFINITY, 1.0),
        [1.0, 0.0, 0.0]
    );
}

fn grid() -> Vec<Row> {
    let mut rows = Vec::new();
    for re in [1.0, 10.0, 100.0] {
        for eps in [0.4, 0.6, 0.8, 1.0] {
            rows.push(Row {
                re,
                eps,
                sigma: 0.1 * re + eps,
                t: 2.0 * eps,
            });
        }
    }
    rows
}

/// Exact identity: bilinear interpolation reproduces a field bilinear in (Re, ε)
/// inside each cell and the nodes; outside, the edge value, flagged.
#[test]
fn table_interpolates_bilinearly_and_clamps_outside() {
    let t = Table::from_rows(&grid()).unwrap();
    let p = t.lookup(10.0, 0.6);
    assert_eq!((p.sigma, p.t, p.clamped), (1.6, 1.2, false));
    let p = t.lookup(5.5, 0.7);
    assert!((p.sigma - (0.55 + 0.7)).abs() < 1e-14 && (p.t - 1.4).abs() < 1e-14 && !p.clamped);
    let p = t.lookup(1000.0, 0.2);
    assert!((p.sigma - (10.0 + 0.4)).abs() < 1e-14 && p.clamped);
}

/// Each malformed table is refused, naming the row and key.
#[test]
fn table_refuses_gaps_bad_values_and_disorder() {
    assert_eq!(Table::from_rows(&[]), Err(TableError::Empty));
    let mut r = grid();
    r[5].sigma = -0.1;
    let e = Table::from_rows(&r).unwrap_err().to_string();
    assert!(e.contains("row 5") && e.contains("sigma = -0.1"), "{e}");
    let mut r = grid();
    r[7].t = Real::NAN;
    assert!(Table::from_rows(&r)
        .unwrap_err()
        .to_string()
        .contains("row 7: t"));
    let mut r = grid();
    r.remove(6); // a gap in the grid
    let e = Table::from_rows(&r).unwrap_err().to_string();
    assert!(e.contains("row 6") && e.contains("expected"), "{e}");
    let mut r = grid();
    r.swap(4, 8); // re out of order
    assert!(matches!(
        Table::from_rows(&r),
        Err(TableError::Grid { row: 5, .. })
    ));
    let mut r = grid();
    r.swap(1, 2); // eps out of order
    assert!(matches!(Table::from_rows(&r), Err(TableError::Grid { .. })));
    // the last point of a 2 × 2 grid missing: an error, not a panic
    let row = |re, eps| Row {
        re,
        eps,
        sigma: 0.1,
        t: 1e-3,
    };
    let r = [row(0.0, 0.4), row(0.0, 1.0), row(50.0, 0.4)];
    assert!(
        matches!(Table::from_rows(&r), Err(TableError::Grid { row: 2, .. })),
        "{:?}",
        Table::from_rows(&r)
    );
}

use super::super::error::TableError;

/// Exact (the bilinear weights): with the samples per row, a lookup that gives
/// weight to a row of none names it; one that stays on counted rows does not.
#[test]
fn a_lookup_on_an_empty_row_names_it() {
    let rows: Vec<Row> = [(0.0, 0.4), (0.0, 1.0), (20.0, 0.4), (20.0, 1.0)]
        .iter()
        .map(|&(re, eps)| Row {
            re,
            eps,
            sigma: 0.1,
            t: 1e-2,
        })
        .collect();
    let t = Table::from_rows(&rows)
        .unwrap()
        .with_counts(vec![5, 0, 5, 5])
        .unwrap();
    assert_eq!(t.lookup(0.0, 0.4).empty, None);
    assert_eq!(t.lookup(10.0, 0.4).empty, None);
    assert_eq!(t.lookup(10.0, 0.7).empty, Some((0.0, 1.0)));
    assert_eq!(t.lookup(20.0, 1.0).empty, None);
    let bad = Table::from_rows(&rows).unwrap().with_counts(vec![1, 2]);
    assert!(bad.is_err());
}
