//! Reading a campaign: the file, its base scenario, and the scenario of any one flight.

use super::error::CampaignError;
use super::record::{FlightRecord, KeyMetrics, VehicleRecord};
use super::sample::{draw, FlightParams};
use super::spec::{CampaignFile, OnInvalid};
use crate::airframe::AirframeCache;
use crate::metrics::FlightMetrics;
use crate::rng::derive_seed;
use crate::runner::fly_in_memory_with;
use crate::scenario::{describe_toml_error, parse_scenario_with, Scenario, ScenarioError};
use crate::sim::FlightResult;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Stream of a flight's seed that its sampling generator is derived from. Wind terms use the
/// small streams 0, 1, …, so a large constant keeps the two apart.
const SAMPLING_STREAM: u64 = 0x5341_4D50_4C45; // "SAMPLE"

/// Draws tried per flight under `on_invalid = "redraw"` before giving up: a distribution that
/// is invalid this often is a mistake, not a constraint.
pub const MAX_DRAWS: u64 = 100;

/// A campaign that passed validation, its base scenario read once.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// The campaign file.
    pub path: PathBuf,
    /// Name (from the file or its stem).
    pub name: String,
    /// Its content.
    pub file: CampaignFile,
    /// The base scenario file.
    pub base_path: PathBuf,
    base_text: String,
    /// `[set]` as `key=value` assignments, in the order applied.
    set: Vec<String>,
    /// The airframes its flights load, each once (shared by its clones and variants).
    airframes: Arc<AirframeCache>,
}

/// Loads and validates a campaign: the file, its base scenario with `[set]` applied, and the
/// scenario of flight 0 (which applies every sampled key, so a mistyped key or a value of the
/// wrong type is reported before anything flies).
pub fn load_campaign(path: &Path) -> Result<Campaign, CampaignError> {
    let text = std::fs::read_to_string(path).map_err(|source| CampaignError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let file: CampaignFile = toml::from_str(&text).map_err(|e| CampaignError::Toml {
        path: path.to_path_buf(),
        message: describe_toml_error(&text, &e),
    })?;
    file.validate(path)?;
    let base_path = path.parent().unwrap_or(Path::new(".")).join(&file.base);
    let base_text = std::fs::read_to_string(&base_path).map_err(|source| CampaignError::Base {
        campaign: path.to_path_buf(),
        source: Box::new(crate::scenario::ScenarioError::Read {
            path: base_path.clone(),
            source,
        }),
    })?;
    let set = file.set.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let name = file.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "campaign".into())
    });
    let campaign = Campaign {
        path: path.to_path_buf(),
        name,
        file,
        base_path,
        base_text,
        set,
        airframes: Arc::default(),
    };
    campaign
        .parse(&campaign.set)
        .map_err(|source| CampaignError::Base {
            campaign: path.to_path_buf(),
            source: Box::new(source),
        })?;
    campaign.check_sample_keys()?;
    campaign.scenario(0)?;
    Ok(campaign)
}

impl Campaign {
    /// The same campaign with `extra` assignments applied after `[set]` (and before the
    /// samples): flight `i` keeps its seed and its sampled values, which depend only on the
    /// campaign's seed and `i`. The league table flies every controller this way.
    pub fn with_overrides(&self, extra: &[String]) -> Result<Campaign, CampaignError> {
        let mut variant = self.clone();
        variant.set.extend(extra.iter().cloned());
        variant
            .parse(&variant.set)
            .map_err(|source| CampaignError::Base {
                campaign: self.path.clone(),
                source: Box::new(source),
            })?;
        variant.scenario(0)?;
        Ok(variant)
    }

    /// The base scenario with `overrides` applied, validated; its airframes loaded once per
    /// campaign.
    fn parse(&self, overrides: &[String]) -> Result<Scenario, ScenarioError> {
        parse_scenario_with(&self.base_text, &self.base_path, overrides, &self.airframes)
    }

    /// The seed flight `index` flies with.
    pub fn flight_seed(&self, index: u64) -> u64 {
        derive_seed(self.file.seed, index)
    }

    /// Each sampled key, applied alone (with flight 0's value) to the base and `[set]`, must be
    /// a key of the scenario: a mistyped key is named here, by itself, before anything is drawn
    /// again or flown.
    fn check_sample_keys(&self) -> Result<(), CampaignError> {
        let params = self.params(0, 0);
        for (i, assignment) in params.overrides.iter().enumerate() {
            let overrides: Vec<String> = self.set.iter().chain([assignment]).cloned().collect();
            if let Err(e @ ScenarioError::OverrideKey { .. }) = self.parse(&overrides) {
                return Err(CampaignError::Invalid {
                    path: self.path.clone(),
                    field: format!("sample[{i}].key"),
                    message: format!(
                        "`{}` is not a key of the base scenario: {e}",
                        self.file.sample[i].key()
                    ),
                });
            }
        }
        Ok(())
    }

    /// Draw `attempt` (0 first) of flight `index`'s parameters.
    pub fn params(&self, index: u64, attempt: u64) -> FlightParams {
        let stream = derive_seed(self.flight_seed(index), SAMPLING_STREAM);
        let seed = if attempt == 0 {
            stream
        } else {
            derive_seed(stream, attempt)
        };
        draw(&self.file.sample, seed)
    }

    /// The validated scenario of flight `index`: the base, `[set]`, then the samples, all
    /// through the scenario loader's `--set` mechanism; with `on_invalid = "redraw"`, the first
    /// draw that makes a valid scenario.
    pub fn scenario(&self, index: u64) -> Result<(Scenario, FlightParams), CampaignError> {
        let attempts = match self.file.on_invalid {
            OnInvalid::Error => 1,
            OnInvalid::Redraw => MAX_DRAWS,
        };
        let mut attempt = 0;
        loop {
            let mut params = self.params(index, attempt);
            params.redraws = attempt;
            let overrides: Vec<String> =
                self.set.iter().chain(&params.overrides).cloned().collect();
            match self.parse(&overrides) {
                Ok(scenario) => return Ok((scenario, params)),
                // A key that does not exist is wrong whatever is drawn for it: no redraw.
                Err(e)
                    if attempt + 1 < attempts
                        && !matches!(e, ScenarioError::OverrideKey { .. }) =>
                {
                    attempt += 1
                }
                Err(source) => {
                    return Err(CampaignError::Flight {
                        campaign: self.path.clone(),
                        index,
                        params: format!(
                            "{} (draw {} of {attempts})",
                            params.overrides.join(" "),
                            attempt + 1
                        ),
                        source: Box::new(source),
                    })
                }
            }
        }
    }

    /// Flies flight `index` (memory recorder only) and judges it.
    pub fn fly(&self, index: u64) -> Result<FlightRecord, CampaignError> {
        self.fly_with(index, None)
    }

    /// [`Campaign::fly`] with `controller` instead of the scenario's own when one is given (a
    /// controller built outside the registry, e.g. a Python callable's).
    pub fn fly_with(
        &self,
        index: u64,
        controller: Option<Box<dyn crate::control::Controller>>,
    ) -> Result<FlightRecord, CampaignError> {
        let (scenario, params) = self.scenario(index)?;
        if scenario.vehicles.len() > 1 {
            return self.fly_fleet(index, params, &scenario, controller);
        }
        let (result, metrics, _) =
            fly_in_memory_with(&scenario, self.flight_seed(index), controller).map_err(|e| {
                CampaignError::Run {
                    index,
                    message: e.to_string(),
                }
            })?;
        Ok(self.record(index, params, &result, &metrics))
    }

    /// [`Campaign::fly`] for the flights `indices`, side by side in one rapier world where
    /// they can share one (`runner::fly_batch_in_memory`): each record is the one
    /// [`Campaign::fly`] writes. One result per index, in order; a fleet flies alone.
    pub fn fly_batch(&self, indices: &[u64]) -> Vec<Result<FlightRecord, CampaignError>> {
        let drawn: Vec<_> = indices.iter().map(|&i| (i, self.scenario(i))).collect();
        let single: Vec<(&Scenario, u64)> = drawn
            .iter()
            .filter_map(|(i, d)| match d {
                Ok((s, _)) if s.vehicles.len() <= 1 => Some((s, self.flight_seed(*i))),
                _ => None,
            })
            .collect();
        let mut flown = crate::runner::fly_batch_in_memory(&single).into_iter();
        drawn
            .into_iter()
            .map(|(index, d)| {
                let (scenario, params) = d?;
                if scenario.vehicles.len() > 1 {
                    return self.fly_fleet(index, params, &scenario, None);
                }
                let (result, metrics) = flown
                    .next()
                    .expect("one per single-vehicle flight")
                    .map_err(|e| CampaignError::Run {
                        index,
                        message: e.to_string(),
                    })?;
                Ok(self.record(index, params, &result, &metrics))
            })
            .collect()
    }

    /// A fleet's flight: every vehicle judged on its own criteria (the campaign's), then the
    /// fleet's separation and payload bounds, as `quadlab run` judges a fleet; the flight
    /// passes when all of them hold. `metrics` keeps vehicle 0's numbers.
    fn fly_fleet(
        &self,
        index: u64,
        params: FlightParams,
        scenario: &Scenario,
        controller: Option<Box<dyn crate::control::Controller>>,
    ) -> Result<FlightRecord, CampaignError> {
        let run_error = |e: crate::runner::RunError| CampaignError::Run {
            index,
            message: e.to_string(),
        };
        let (result, metrics) =
            crate::runner::fly_fleet_in_memory(scenario, self.flight_seed(index), controller)
                .map_err(run_error)?;
        let fleet = crate::runner::FleetSummary::new(scenario, &result, metrics);
        let judged = fleet.judge(&self.file.criteria, scenario, &result);
        let failed = |prefix: Option<&str>| -> Vec<String> {
            judged
                .iter()
                .filter(|j| !j.passed)
                .filter(|j| {
                    prefix.is_none_or(|p| {
                        j.criterion
                            .strip_prefix(p)
                            .is_some_and(|r| r.starts_with('.'))
                    })
                })
                .map(|j| format!("{}: {}", j.criterion, j.detail))
                .collect()
        };
        let vehicles: Vec<VehicleRecord> = fleet
            .vehicles
            .iter()
            .map(|v| {
                let reasons = failed(Some(&v.name));
                VehicleRecord {
                    name: v.name.clone(),
                    outcome: v.outcome.clone(),
                    metrics: v.key.clone().with_world(result.stats.world.as_ref()),
                    passed: reasons.is_empty(),
                    reasons,
                }
            })
            .collect();
        let reasons = failed(None);
        Ok(FlightRecord {
            index,
            seed: self.flight_seed(index),
            params: params.params,
            factors: params.factors,
            redraws: params.redraws,
            outcome: result.outcome.clone(),
            t_end_s: result.t_end,
            metrics: vehicles[0].metrics.clone(),
            passed: reasons.is_empty(),
            reasons,
            vehicles,
        })
    }

    /// The results line of a flown flight (also used by `run --from-campaign`).
    pub fn record(
        &self,
        index: u64,
        params: FlightParams,
        result: &FlightResult,
        metrics: &FlightMetrics,
    ) -> FlightRecord {
        let key = KeyMetrics::new(metrics, result.stats.first_contact_s)
            .with_world(result.stats.world.as_ref());
        let reasons = self.file.criteria.failures(&result.outcome, &key);
        FlightRecord {
            index,
            seed: self.flight_seed(index),
            params: params.params,
            factors: params.factors,
            redraws: params.redraws,
            outcome: result.outcome.clone(),
            t_end_s: result.t_end,
            metrics: key,
            passed: reasons.is_empty(),
            reasons,
            vehicles: Vec::new(),
        }
    }
}
