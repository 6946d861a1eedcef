//! Drawing one flight's parameters. Each `[[sample]]` entry has its own random stream derived
//! from the flight's sampling seed and the entry's position, so flight `i`'s values depend on
//! nothing but the campaign seed and `i` (not on other flights, jobs or shards), and adding an
//! entry leaves the values of the others unchanged.

use super::spec::SampleSpec;
use crate::rng::{derive_seed, flight_rng, FlightRng};
use rand::Rng;
use rand_distr::StandardNormal;
use serde_json::Value as Json;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

/// Truncated-normal redraws before giving up and clamping (a `[low, high]` far in a tail).
const MAX_NORMAL_REDRAWS: usize = 10_000;

/// What one flight was given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FlightParams {
    /// The sampled `key=value` assignments, in application order, in `--set` syntax.
    pub overrides: Vec<String>,
    /// Key → the value applied (a number, string or array).
    pub params: BTreeMap<String, Json>,
    /// Scalars to analyse success against: each component of an array (`key[j]`), the
    /// magnitude and azimuth of a horizontal vector, the magnitude of a ball sample.
    pub factors: BTreeMap<String, Json>,
    /// Draws rejected before this one (`on_invalid = "redraw"`); set by the caller.
    pub redraws: u64,
}

/// Draws every entry of `samples` for the flight whose sampling seed is `seed`.
pub fn draw(samples: &[SampleSpec], seed: u64) -> FlightParams {
    let mut out = FlightParams::default();
    for (j, spec) in samples.iter().enumerate() {
        let mut rng = flight_rng(derive_seed(seed, j as u64));
        let key = spec.key().to_string();
        let mut factor = |name: String, v: f64| {
            out.factors.insert(name, number(v));
        };
        let value = match spec {
            SampleSpec::Uniform { low, high, dim, .. } => {
                components(&key, *dim, &mut factor, || uniform(&mut rng, *low, *high))
            }
            SampleSpec::Normal {
                mean,
                std,
                low,
                high,
                dim,
                ..
            } => components(&key, *dim, &mut factor, || {
                truncated_normal(&mut rng, *mean, *std, *low, *high)
            }),
            SampleSpec::Choice { values, .. } => {
                let v = values[rng.random_range(0..values.len())].clone();
                let json = serde_json::to_value(&v).unwrap_or(Json::Null);
                out.factors.insert(key.clone(), json);
                v
            }
            SampleSpec::HorizontalVector {
                magnitude_low,
                magnitude_high,
                ..
            } => {
                let m = uniform(&mut rng, *magnitude_low, *magnitude_high);
                let a = uniform(&mut rng, 0.0, TAU);
                factor(format!("{key}.magnitude"), m);
                factor(format!("{key}.azimuth_rad"), a);
                floats(&[m * a.cos(), m * a.sin(), 0.0])
            }
            SampleSpec::Ball { radius, .. } => {
                // Direction: a normalised Gaussian vector; magnitude r·u^⅓ for uniform volume.
                let g: [f64; 3] = std::array::from_fn(|_| rng.sample(StandardNormal));
                let norm = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt().max(1e-300);
                let r = radius * uniform(&mut rng, 0.0, 1.0).cbrt();
                let v = g.map(|c| r * c / norm);
                for (c, x) in v.iter().enumerate() {
                    factor(format!("{key}[{c}]"), *x);
                }
                factor(format!("{key}.magnitude"), r);
                floats(&v)
            }
        };
        out.overrides.push(format!("{key}={value}"));
        out.params
            .insert(key, serde_json::to_value(&value).unwrap_or(Json::Null));
    }
    out
}

/// A scalar (`dim` absent) or an array of `dim` draws, each recorded as a factor.
fn components(
    key: &str,
    dim: Option<usize>,
    factor: &mut impl FnMut(String, f64),
    mut draw: impl FnMut() -> f64,
) -> toml::Value {
    match dim {
        None => {
            let v = draw();
            factor(key.to_string(), v);
            toml::Value::Float(v)
        }
        Some(n) => {
            let v: Vec<f64> = (0..n).map(|_| draw()).collect();
            for (c, x) in v.iter().enumerate() {
                factor(format!("{key}[{c}]"), *x);
            }
            floats(&v)
        }
    }
}

fn floats(v: &[f64]) -> toml::Value {
    toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect())
}

fn number(v: f64) -> Json {
    serde_json::Number::from_f64(v).map_or(Json::Null, Json::Number)
}

fn uniform(rng: &mut FlightRng, low: f64, high: f64) -> f64 {
    low + (high - low) * rng.random::<f64>()
}

fn truncated_normal(rng: &mut FlightRng, mean: f64, std: f64, low: f64, high: f64) -> f64 {
    for _ in 0..MAX_NORMAL_REDRAWS {
        let x = mean + std * rng.sample::<f64, _>(StandardNormal);
        if (low..=high).contains(&x) {
            return x;
        }
    }
    mean.clamp(low, high)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn specs() -> Vec<SampleSpec> {
        vec![
            SampleSpec::Uniform {
                key: "mismatch.mass".into(),
                low: 0.8,
                high: 1.2,
                dim: None,
            },
            SampleSpec::Normal {
                key: "mismatch.inertia".into(),
                mean: 1.0,
                std: 0.2,
                low: 0.9,
                high: 1.1,
                dim: Some(3),
            },
            SampleSpec::Choice {
                key: "controller.kind".into(),
                values: vec!["bsmc".into(), "pid".into()],
            },
            SampleSpec::HorizontalVector {
                key: "wind.0.peak_w".into(),
                magnitude_low: 1.0,
                magnitude_high: 3.0,
            },
            SampleSpec::Ball {
                key: "mismatch.com_offset_m".into(),
                radius: 0.01,
            },
        ]
    }

    #[test]
    fn draws_stay_in_their_ranges_and_repeat_for_a_seed() {
        for seed in 0..200 {
            let p = draw(&specs(), seed);
            assert_eq!(p, draw(&specs(), seed));
            let f = |k: &str| p.factors[k].as_f64().unwrap();
            assert!((0.8..=1.2).contains(&f("mismatch.mass")));
            for c in 0..3 {
                assert!((0.9..=1.1).contains(&f(&format!("mismatch.inertia[{c}]"))));
            }
            let m = f("wind.0.peak_w.magnitude");
            assert!((1.0..=3.0).contains(&m));
            let w = p.params["wind.0.peak_w"].as_array().unwrap();
            let w: Vec<f64> = w.iter().map(|x| x.as_f64().unwrap()).collect();
            assert!(((w[0] * w[0] + w[1] * w[1]).sqrt() - m).abs() < 1e-12 && w[2] == 0.0);
            assert!(f("mismatch.com_offset_m.magnitude") <= 0.01);
            assert!(["bsmc", "pid"].contains(&p.factors["controller.kind"].as_str().unwrap()));
        }
    }

    #[test]
    fn an_entry_added_at_the_end_changes_no_other_value() {
        let mut more = specs();
        more.push(SampleSpec::Uniform {
            key: "initial.position".into(),
            low: -0.1,
            high: 0.1,
            dim: Some(3),
        });
        let (a, b) = (draw(&specs(), 7), draw(&more, 7));
        assert_eq!(a.overrides[..], b.overrides[..a.overrides.len()]);
    }

    #[test]
    fn override_text_reads_back_as_the_same_numbers() {
        // Values reach the scenario as `--set` text: the text must carry every bit.
        for seed in 0..50 {
            let p = draw(&specs(), seed);
            for o in &p.overrides {
                let (key, raw) = o.split_once('=').unwrap();
                let back: toml::Table = toml::from_str(&format!("v = {raw}")).unwrap();
                assert_eq!(
                    serde_json::to_value(&back["v"]).unwrap(),
                    p.params[key],
                    "{o}"
                );
            }
        }
    }
}
