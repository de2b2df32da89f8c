//! The samples sorted by (run, particle, step) and cut into series, one per
//! (run, particle): the order every sum of the fit runs in, so the same samples
//! in any order give the same bits. Within a series the steps and the times
//! must advance evenly, and all series share one Δt: a lag of k samples is then
//! the delay τ = k Δt in every series, which the autocorrelation of the fit
//! averages over.

use crate::error::Error;
use crate::sample::Sample;
use math::Real;
use std::ops::Range;

/// Two time increments closer than this (relative to Δt) are the same: times
/// written as step × Δt in floating point differ by rounding only.
const SPACING_TOLERANCE: Real = 1e-6;

/// The samples in order and the series they form.
#[derive(Clone, Debug)]
pub struct Sorted {
    pub samples: Vec<Sample>,
    /// one range of `samples` per (run, particle), in order
    pub series: Vec<Range<usize>>,
    /// the spacing of every series of more than one sample; `None` if none has two
    pub dt: Option<Real>,
}

/// Check, sort and cut `samples` into series.
pub fn sort(samples: &[Sample]) -> Result<Sorted, Error> {
    if samples.is_empty() {
        return Err(Error::NoSamples);
    }
    for (i, s) in samples.iter().enumerate() {
        s.check(i)?;
    }
    let mut sorted = samples.to_vec();
    sorted.sort_by_key(Sample::key);
    if let Some(w) = sorted.windows(2).find(|w| w[0].key() == w[1].key()) {
        let (run, particle, step) = w[0].key();
        return Err(Error::Duplicate {
            run,
            particle,
            step,
        });
    }
    let mut series = Vec::new();
    let mut start = 0;
    for i in 1..=sorted.len() {
        let same = i < sorted.len()
            && (sorted[i].run, sorted[i].particle) == (sorted[start].run, sorted[start].particle);
        if !same {
            series.push(start..i);
            start = i;
        }
    }
    let mut dt: Option<(Real, u32)> = None;
    for r in &series {
        let Some(d) = spacing(&sorted[r.clone()])? else {
            continue;
        };
        match dt {
            None => dt = Some((d, sorted[r.start].run)),
            Some((d0, run0)) if (d - d0).abs() > SPACING_TOLERANCE * d0 => {
                return Err(Error::MixedSpacing {
                    run: sorted[r.start].run,
                    particle: sorted[r.start].particle,
                    dt: d,
                    first_run: run0,
                    first_dt: d0,
                })
            }
            Some(_) => {}
        }
    }
    Ok(Sorted {
        samples: sorted,
        series,
        dt: dt.map(|d| d.0),
    })
}

/// The Δt of one series (steps and times both evenly spaced), `None` for one sample.
fn spacing(s: &[Sample]) -> Result<Option<Real>, Error> {
    if s.len() < 2 {
        return Ok(None);
    }
    let stride = s[1].step - s[0].step;
    let dt = (s[s.len() - 1].t - s[0].t) / (s.len() - 1) as Real;
    let uneven = |w: &[Sample], key, got, expected| Error::Uneven {
        run: w[1].run,
        particle: w[1].particle,
        step: w[1].step,
        key,
        got,
        expected,
    };
    // the steps first: a missing sample is the likelier mistake, and names its step
    for w in s.windows(2) {
        if w[1].step - w[0].step != stride {
            let got = (w[1].step - w[0].step) as Real;
            return Err(uneven(w, "step", got, stride as Real));
        }
    }
    for w in s.windows(2) {
        let d = w[1].t - w[0].t;
        if !(dt > 0.0) || (d - dt).abs() > SPACING_TOLERANCE * dt {
            return Err(uneven(w, "t", d, dt));
        }
    }
    Ok(Some(dt))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(run: u32, particle: u32, step: u64, t: Real) -> Sample {
        Sample {
            run,
            particle,
            step,
            t,
            re: 1.0,
            eps: 0.5,
            c_bar: 1.0,
            c_d: 1.0,
        }
    }

    /// Series are cut by (run, particle) after sorting, whatever the input order.
    #[test]
    fn samples_sort_into_series_of_one_spacing() {
        let x = [
            s(1, 0, 3, 0.3),
            s(0, 2, 0, 0.0),
            s(1, 0, 2, 0.2),
            s(0, 2, 1, 0.1),
        ];
        let o = sort(&x).unwrap();
        assert_eq!(o.series, vec![0..2, 2..4]);
        assert_eq!(o.samples[0].key(), (0, 2, 0));
        assert!((o.dt.unwrap() - 0.1).abs() < 1e-15);
    }

    /// A gap in a series, a second Δt, a duplicate: refused, naming the series.
    #[test]
    fn uneven_mixed_and_duplicate_samples_are_refused() {
        let e = sort(&[s(0, 1, 0, 0.0), s(0, 1, 1, 0.1), s(0, 1, 3, 0.3)]).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Uneven {
                    run: 0,
                    particle: 1,
                    step: 3,
                    key: "step",
                    ..
                }
            ),
            "{e}"
        );
        let e = sort(&[s(0, 1, 0, 0.0), s(0, 1, 1, 0.1), s(0, 1, 2, 0.25)]).unwrap_err();
        assert!(matches!(e, Error::Uneven { key: "t", .. }), "{e}");
        let e = sort(&[
            s(0, 0, 0, 0.0),
            s(0, 0, 1, 0.1),
            s(3, 0, 0, 0.0),
            s(3, 0, 1, 0.2),
        ])
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::MixedSpacing {
                    run: 3,
                    first_run: 0,
                    ..
                }
            ),
            "{e}"
        );
        let e = sort(&[s(0, 0, 0, 0.0), s(0, 0, 0, 0.0)]).unwrap_err();
        assert!(matches!(e, Error::Duplicate { step: 0, .. }), "{e}");
        assert!(matches!(sort(&[]), Err(Error::NoSamples)));
        let mut bad = s(0, 0, 0, 0.0);
        bad.c_bar = 0.0;
        let e = sort(&[s(0, 0, 1, 0.1), bad]).unwrap_err().to_string();
        assert!(e.contains("sample 1") && e.contains("c_bar = 0"), "{e}");
    }
}
