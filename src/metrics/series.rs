//! A sampled signal: times and values, checked once.

/// Why a metric could not be computed from its input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MetricsError {
    /// Two sequences that must pair up have different lengths.
    #[error("{what}: expected {expected} samples, got {got}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Length of the reference sequence (the times, or the first signal).
        expected: usize,
        /// Length found.
        got: usize,
    },
    /// A time is not finite or not greater than the one before it.
    #[error("time sample {index} ({t} s) is not finite or not after the previous one")]
    BadTime {
        /// Index of the offending sample.
        index: usize,
        /// Its time, s.
        t: f64,
    },
    /// A spectrum was asked of a signal whose sample spacing is not uniform.
    #[error("sample interval {index} is {dt} s, the mean is {dt_mean} s: not uniformly sampled")]
    NonUniformSampling {
        /// Index of the first sample of the offending interval.
        index: usize,
        /// That interval, s.
        dt: f64,
        /// Mean interval of the window, s.
        dt_mean: f64,
    },
    /// Fewer samples than the metric needs.
    #[error("need at least {needed} samples, got {got}")]
    TooFewSamples {
        /// Minimum.
        needed: usize,
        /// Found.
        got: usize,
    },
    /// A numeric argument is out of its range.
    #[error("{name} = {value} is out of range")]
    BadArgument {
        /// Argument name.
        name: &'static str,
        /// Value given.
        value: f64,
    },
}

/// A signal `x(t)` sampled at strictly increasing, finite times `t` (s).
///
/// Borrowing, cheap to copy; windows are sub-slices.
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    t: &'a [f64],
    x: &'a [f64],
}

impl<'a> Series<'a> {
    /// Pairs `t` and `x`; fails if their lengths differ or `t` is not finite and strictly
    /// increasing (a log with repeated or NaN times would make every rate meaningless).
    pub fn new(t: &'a [f64], x: &'a [f64]) -> Result<Self, MetricsError> {
        if t.len() != x.len() {
            return Err(MetricsError::LengthMismatch {
                what: "values",
                expected: t.len(),
                got: x.len(),
            });
        }
        if let Some(index) = t.iter().position(|v| !v.is_finite()) {
            return Err(MetricsError::BadTime { index, t: t[index] });
        }
        if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(MetricsError::BadTime {
                index: k + 1,
                t: t[k + 1],
            });
        }
        Ok(Self { t, x })
    }

    /// Sample times, s.
    pub fn t(&self) -> &'a [f64] {
        self.t
    }

    /// Sample values.
    pub fn x(&self) -> &'a [f64] {
        self.x
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Time from the first to the last sample, s; `None` with fewer than two samples.
    pub fn span(&self) -> Option<f64> {
        match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) if self.t.len() >= 2 => Some(b - a),
            _ => None,
        }
    }

    /// The samples with `t ≥ t0`.
    pub fn since(&self, t0: f64) -> Series<'a> {
        let k = self.t.partition_point(|&t| t < t0);
        Series {
            t: &self.t[k..],
            x: &self.x[k..],
        }
    }

    /// The samples within `duration` s of the last one (`t ≥ t_end − duration`); the whole
    /// series when it is shorter than that.
    pub fn last(&self, duration: f64) -> Series<'a> {
        match self.t.last() {
            Some(&t_end) => self.since(t_end - duration),
            None => *self,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_mismatched_lengths_and_bad_times() {
        let t = [0.0, 1.0, 1.0];
        assert!(matches!(
            Series::new(&t, &[0.0; 2]),
            Err(MetricsError::LengthMismatch {
                expected: 3,
                got: 2,
                ..
            })
        ));
        assert!(matches!(
            Series::new(&t, &[0.0; 3]),
            Err(MetricsError::BadTime { index: 2, .. })
        ));
        assert!(Series::new(&[f64::NAN], &[0.0]).is_err());
        assert!(Series::new(&[0.0, f64::INFINITY], &[0.0; 2]).is_err());
        assert!(Series::new(&[], &[]).is_ok_and(|s| s.is_empty() && s.span().is_none()));
    }

    #[test]
    fn windows_select_by_time() -> Result<(), MetricsError> {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let x = [10.0, 11.0, 12.0, 13.0, 14.0];
        let s = Series::new(&t, &x)?;
        assert_eq!(s.since(2.0).x(), &[12.0, 13.0, 14.0]);
        assert_eq!(s.since(2.5).t(), &[3.0, 4.0]);
        assert_eq!(s.last(1.0).x(), &[13.0, 14.0]);
        assert_eq!(s.last(100.0).len(), 5);
        assert_eq!(s.since(5.0).len(), 0);
        assert_eq!(s.span(), Some(4.0));
        Ok(())
    }
}
