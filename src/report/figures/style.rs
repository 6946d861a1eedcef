//! What every figure shares: colours, fonts, axis ranges, and thinning long signals for
//! drawing without hiding their chattering.

use plotters::style::RGBColor;
use std::ops::Range;

/// BSMC lines.
pub const BSMC: RGBColor = RGBColor(205, 40, 40);
/// Fuzzy BSMC lines.
pub const FUZZY: RGBColor = RGBColor(25, 95, 205);
/// The reference (drawn dashed).
pub const REFERENCE: RGBColor = RGBColor(0, 0, 0);

/// Font family for every label (DejaVu Sans or whatever fontconfig maps it to: it has the
/// Greek letters ψ, φ, θ, ω).
pub const FONT: &str = "sans-serif";

/// One drawn line: a label for the legend, its points, colour and dash.
#[derive(Clone, Debug)]
pub struct Line<P> {
    /// Legend text.
    pub label: String,
    /// Points in data coordinates.
    pub points: Vec<P>,
    /// Colour.
    pub color: RGBColor,
    /// Dashed (references) or solid (flown).
    pub dashed: bool,
}

/// Keeps at most `2·buckets` of the points `(t_k, x_k)`: the minimum and the maximum of each
/// run of consecutive samples, in time order.
///
/// Drawing 20 000 samples into 1 000 pixels paints ~20 per column anyway; min/max per bucket
/// paints the same envelope, so a sign() chattering band stays exactly as thick as in the
/// full data (a plain stride would alias it away, as a coarse log does), while the SVG stays
/// small.
pub fn min_max_decimate(t: &[f64], x: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(x.len());
    if buckets == 0 || n <= 2 * buckets {
        return t.iter().copied().zip(x.iter().copied()).take(n).collect();
    }
    let size = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for start in (0..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut lo, mut hi) = (start, start);
        for k in start..end {
            if x[k] < x[lo] {
                lo = k;
            }
            if x[k] > x[hi] {
                hi = k;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], x[a]));
        if b != a {
            out.push((t[b], x[b]));
        }
    }
    out
}

/// Tick label for `v` on an axis spanning `span`: enough decimals for ~5 ticks, and no
/// "-0.0" (plotters' default prints rounding noise around zero with a sign).
pub fn tick_label(v: f64, span: f64) -> String {
    let step = span.abs() / 5.0;
    let digits = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        1
    };
    let text = format!("{v:.digits$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// At most `n` points of a smooth line, evenly strided, last point kept. Dashed lines get
/// this: plotters dashes each segment separately, and sub-pixel segments give ragged dashes.
pub fn stride<P: Copy>(points: &[P], n: usize) -> Vec<P> {
    let step = points.len().div_ceil(n.max(1)).max(1);
    let mut out: Vec<P> = points.iter().step_by(step).copied().collect();
    if points.len() % step != 1 && step > 1 {
        out.extend(points.last().copied());
    }
    out
}

/// The range covering every finite value of `values`, widened by 5 % on each side (a flat
/// signal gets ±5 % of its magnitude, or ±1e-3 at zero) so no line sits on the frame.
pub fn padded_range(values: impl IntoIterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return -1.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        (0.05 * lo.abs()).max(1e-3)
    };
    lo - pad..hi + pad
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_envelope_of_a_toggling_signal() {
        let t: Vec<f64> = (0..20_000).map(|k| k as f64 * 1e-3).collect();
        let x: Vec<f64> = (0..20_000)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let d = min_max_decimate(&t, &x, 1000);
        assert!(d.len() <= 2000);
        assert!(d.iter().filter(|p| p.1 == 1.0).count() >= 1000);
        assert!(d.iter().filter(|p| p.1 == -1.0).count() >= 1000);
        assert!(d.windows(2).all(|w| w[1].0 > w[0].0));
    }

    #[test]
    fn tick_labels_have_sensible_decimals_and_no_negative_zero() {
        assert_eq!(tick_label(-0.00001, 0.5), "0.0");
        assert_eq!(tick_label(0.25, 1.0), "0.2");
        assert_eq!(tick_label(200.0, 100.0), "200");
        assert_eq!(tick_label(15.005, 0.04), "15.005");
        assert_eq!(tick_label(0.01, 0.025), "0.010");
    }

    #[test]
    fn stride_keeps_ends() {
        let p: Vec<i32> = (0..1000).collect();
        let s = stride(&p, 300);
        assert!(s.len() <= 301 && s[0] == 0 && *s.last().unwrap_or(&0) == 999);
        assert_eq!(stride(&p[..10], 300).len(), 10);
    }

    #[test]
    fn ranges_are_padded_and_ignore_nan() {
        let r = padded_range([0.0, 1.0, f64::NAN]);
        assert!((r.start + 0.05).abs() < 1e-12 && (r.end - 1.05).abs() < 1e-12);
        let flat = padded_range([2.0, 2.0]);
        assert!(flat.start < 2.0 && flat.end > 2.0);
        assert_eq!(padded_range([f64::NAN]), -1.0..1.0);
    }
}
