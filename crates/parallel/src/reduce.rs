//! Sums whose result does not depend on the number of ranks or threads.
//!
//! Floating-point addition is not associative, so a residual norm summed over two
//! ranks differs in its last bits from the same norm on one rank, and a solver that
//! stops on it could take a different number of cycles. Here every value is first
//! quantised to a fixed-point integer on a grid set by the global maximum
//! (2⁻⁹⁰ of it) and the integers are summed exactly in `i128`: any order, any
//! partition, the same bits. Up to 2³⁰ values fit without overflow.

use super::comm::Comm;
use rayon::prelude::*;

const FRACTION_BITS: i32 = 90;

/// Exact-order-independent sum of `f(i)` over `0..n` on this rank, then over all ranks.
pub fn sum_by<F>(comm: &Comm, n: usize, f: F) -> f64
where
    F: Fn(usize) -> f64 + Sync,
{
    let local_max = (0..n)
        .into_par_iter()
        .map(|i| f(i).abs())
        .reduce(|| 0.0, f64::max);
    let max = comm.max_f64(local_max);
    if !max.is_finite() {
        return f64::NAN;
    }
    if max == 0.0 {
        return 0.0;
    }
    let e = exponent(max);
    let scale = 2f64.powi(FRACTION_BITS - e);
    let local: i128 = (0..n).into_par_iter().map(|i| quantise(f(i) * scale)).sum();
    let parts = comm.allgatherv(&[local as u64, (local >> 64) as u64]);
    let total: i128 = parts
        .chunks(2)
        .map(|c| (c[0] as i128 & 0xFFFF_FFFF_FFFF_FFFF) | ((c[1] as i64 as i128) << 64))
        .sum();
    total as f64 / scale
}

/// Order-independent sums into `n_bins` bins: value `f(i)` of item `i` (over
/// `0..n` on this rank) added to bin `bin(i)` (< `n_bins`), every rank getting
/// every bin's total. One grid for all bins (2⁻⁹⁰ of the global maximum), the
/// integers summed exactly, as `sum_by`: any order, any partition, the same bits.
pub fn binned_sums<B, F>(comm: &Comm, n_bins: usize, n: usize, bin: B, f: F) -> Vec<f64>
where
    B: Fn(usize) -> usize,
    F: Fn(usize) -> f64,
{
    let local_max = (0..n).map(|i| f(i).abs()).fold(0.0, f64::max);
    let max = comm.max_f64(local_max);
    if !max.is_finite() {
        return vec![f64::NAN; n_bins];
    }
    if max == 0.0 {
        return vec![0.0; n_bins];
    }
    let scale = 2f64.powi(FRACTION_BITS - exponent(max));
    let mut local = vec![0i128; n_bins];
    for i in 0..n {
        local[bin(i)] += quantise(f(i) * scale);
    }
    let words: Vec<u64> = local
        .iter()
        .flat_map(|&v| [v as u64, (v >> 64) as u64])
        .collect();
    let parts = comm.allgatherv(&words);
    let mut total = vec![0i128; n_bins];
    for (k, c) in parts.chunks(2).enumerate() {
        total[k % n_bins] += (c[0] as i128 & 0xFFFF_FFFF_FFFF_FFFF) | ((c[1] as i64 as i128) << 64);
    }
    total.iter().map(|&t| t as f64 / scale).collect()
}

/// `sum_by` of every bin at once: `K` values `f(i)` of item `i` (over `0..n` on
/// this rank) go to bin `bin(i)` (< `n_bins`); each bin and component is summed
/// on its own grid (2⁻⁹⁰ of its own global maximum), so its total has the bits
/// of `sum_by` over that bin's items, with two collectives for all bins instead
/// of two per bin and component.
pub fn sums_by_bin<const K: usize, B, F>(
    comm: &Comm,
    n_bins: usize,
    n: usize,
    bin: B,
    f: F,
) -> Vec<[f64; K]>
where
    B: Fn(usize) -> usize,
    F: Fn(usize) -> [f64; K],
{
    let values: Vec<(usize, [f64; K])> = (0..n).map(|i| (bin(i), f(i))).collect();
    let mut local_max = vec![0.0f64; n_bins * K];
    for (b, v) in &values {
        for c in 0..K {
            local_max[b * K + c] = local_max[b * K + c].max(v[c].abs());
        }
    }
    let mut max = vec![0.0f64; n_bins * K];
    for chunk in comm.allgatherv(&local_max).chunks(n_bins * K) {
        for (m, x) in max.iter_mut().zip(chunk) {
            *m = m.max(*x);
        }
    }
    let scale: Vec<f64> = max
        .iter()
        .map(|&m| {
            if m.is_finite() && m > 0.0 {
                2f64.powi(FRACTION_BITS - exponent(m))
            } else {
                0.0
            }
        })
        .collect();
    let mut local = vec![0i128; n_bins * K];
    for (b, v) in &values {
        for c in 0..K {
            let k = b * K + c;
            if scale[k] > 0.0 {
                local[k] += quantise(v[c] * scale[k]);
            }
        }
    }
    let words: Vec<u64> = local
        .iter()
        .flat_map(|&v| [v as u64, (v >> 64) as u64])
        .collect();
    let mut total = vec![0i128; n_bins * K];
    for (k, c) in comm.allgatherv(&words).chunks(2).enumerate() {
        total[k % (n_bins * K)] +=
            (c[0] as i128 & 0xFFFF_FFFF_FFFF_FFFF) | ((c[1] as i64 as i128) << 64);
    }
    (0..n_bins)
        .map(|b| {
            std::array::from_fn(|c| {
                let k = b * K + c;
                match (max[k].is_finite(), max[k] == 0.0) {
                    (false, _) => f64::NAN,
                    (true, true) => 0.0,
                    (true, false) => total[k] as f64 / scale[k],
                }
            })
        })
        .collect()
}

/// Sum of a slice, order independent across ranks and threads.
pub fn sum(comm: &Comm, v: &[f64]) -> f64 {
    sum_by(comm, v.len(), |i| v[i])
}

/// Euclidean norm of a distributed vector, order independent.
pub fn norm2(comm: &Comm, v: &[f64]) -> f64 {
    sum_by(comm, v.len(), |i| v[i] * v[i]).sqrt()
}

/// Maximum absolute value over ranks (max is exact in any order).
pub fn norm_inf(comm: &Comm, v: &[f64]) -> f64 {
    comm.max_f64(v.par_iter().map(|x| x.abs()).reduce(|| 0.0, f64::max))
}

/// Order-independent checksum of a distributed field on the leaves: a wrapping sum
/// of a mix of each key with the exact bits of its value, the same for any partition.
pub fn checksum(comm: &Comm, keys: &[octree::Key], v: &[f64]) -> u64 {
    let local = keys.iter().zip(v).fold(0u64, |acc, (k, x)| {
        let mut h = k.0 ^ x.to_bits().rotate_left(17);
        h = h.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        h ^= h >> 29;
        acc.wrapping_add(h)
    });
    comm.allgatherv(&[local])
        .iter()
        .fold(0u64, |a, b| a.wrapping_add(*b))
}

/// `v.round() as i128` for finite |v| < 2¹²⁷ (the nearest integer, ties away
/// from zero), without the library's rounding call and software conversion:
/// below 2⁵² through the hardware's truncation to i64, above it (where v is an
/// integer) from its bits. The same integers, so the same sums, at a fraction
/// of the cost.
#[inline]
fn quantise(v: f64) -> i128 {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    if v.abs() < TWO_52 {
        let t = v as i64; // towards zero, exact here
        let frac = v - t as f64; // exact: v and t share their integer bits
        let r = if frac >= 0.5 {
            t + 1
        } else if frac <= -0.5 {
            t - 1
        } else {
            t
        };
        r as i128
    } else {
        let bits = v.to_bits();
        let shift = ((bits >> 52) & 0x7ff) as u32 - 1075; // ≥ 0 from 2⁵² on
        let mag = (((bits & ((1u64 << 52) - 1)) | (1u64 << 52)) as i128) << shift;
        if v < 0.0 {
            -mag
        } else {
            mag
        }
    }
}

/// e such that 2^(e-1) <= x < 2^e for finite x > 0.
fn exponent(x: f64) -> i32 {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // subnormal
        -1021
    } else {
        biased - 1022
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact solution: the order of summation must not change the bits.
    #[test]
    fn sum_is_order_independent() {
        let v: Vec<f64> = (0..10_000)
            .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 - 0.37 + 1e-9 * i as f64)
            .collect();
        let mut w = v.clone();
        w.reverse();
        let c = Comm::Serial;
        assert_eq!(sum(&c, &v).to_bits(), sum(&c, &w).to_bits());
        let naive: f64 = v.iter().sum();
        assert!((sum(&c, &v) - naive).abs() < 1e-9);
    }

    /// Exact: each bin's total has the bits of `sum_by` over that bin's items
    /// (zeros elsewhere), its own grid; an infinite value makes its bin NaN.
    #[test]
    fn sums_by_bin_are_sum_by_per_bin() {
        let v: Vec<f64> = (0..1000)
            .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 - 0.37 + 1e-7 * (i % 13) as f64)
            .collect();
        let c = Comm::Serial;
        let scaled = |i: usize| if i % 5 == 2 { 1e6 * v[i] } else { v[i] };
        let got = sums_by_bin(&c, 6, v.len(), |i| i % 5, |i| [scaled(i), -v[i]]);
        for b in 0..5 {
            for k in 0..2 {
                let want = sum_by(&c, v.len(), |i| match (i % 5 == b, k) {
                    (false, _) => 0.0,
                    (true, 0) => scaled(i),
                    (true, _) => -v[i],
                });
                assert_eq!(got[b][k].to_bits(), want.to_bits(), "bin {b} component {k}");
            }
        }
        assert_eq!(got[5], [0.0, 0.0]);
        let inf = sums_by_bin(
            &c,
            2,
            3,
            |i| i % 2,
            |i| [if i == 1 { f64::INFINITY } else { 1.0 }],
        );
        assert_eq!(inf[0], [2.0]);
        assert!(inf[1][0].is_nan());
    }

    /// Exact: bins summed in any order give the same bits, and each bin's total
    /// is its own values' sum.
    #[test]
    fn binned_sums_are_order_independent() {
        let v: Vec<f64> = (0..1000)
            .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 - 0.37)
            .collect();
        let c = Comm::Serial;
        let a = binned_sums(&c, 7, v.len(), |i| i % 7, |i| v[i]);
        let n = v.len();
        let b = binned_sums(&c, 7, n, |i| (n - 1 - i) % 7, |i| v[n - 1 - i]);
        assert_eq!(a, b);
        for k in 0..7 {
            let naive: f64 = v.iter().skip(k).step_by(7).sum();
            assert!((a[k] - naive).abs() < 1e-12);
        }
    }

    /// Exact reference: the standard library's `round` and conversion, on ties
    /// (k + ½), their neighbours, negatives, and values from 2⁻³ to 2¹²⁰.
    #[test]
    fn quantise_is_round_then_convert() {
        let mut vals = vec![0.0, -0.0, 0.5, -0.5, 1.5, -2.5, 0.49999999999999994];
        for e in -3..120 {
            let b = 2f64.powi(e);
            for m in [1.0, 1.5, 1.25, 1.9999999999999998, 1.0000000000000002, 1.7] {
                for x in [b * m, b * m + 0.5, b * m - 0.5] {
                    vals.extend([
                        x,
                        -x,
                        f64::from_bits(x.to_bits() + 1),
                        f64::from_bits(x.to_bits().wrapping_sub(1)),
                    ]);
                }
            }
        }
        for k in 0..10_000u64 {
            let x = (k as f64 * 0.618_033_988_749_895).fract() * 2f64.powi((k % 100) as i32 - 10);
            vals.extend([x, -x]);
        }
        for v in vals.into_iter().filter(|v| v.is_finite()) {
            assert_eq!(quantise(v), v.round() as i128, "{v:e}");
        }
    }

    #[test]
    fn sum_of_cancelling_values_is_exact() {
        let v = [1e10, 1.0, -1e10];
        assert_eq!(sum(&Comm::Serial, &v), 1.0);
    }
}
