//! Monte Carlo campaigns: how often a controller survives when the model it believes is wrong.
//!
//! A campaign file names a base scenario, fixed `[set]` overrides, `[[sample]]` distributions
//! over any scenario key, a number of flights and `[criteria]`. Flight `i` flies the base with
//! the values drawn for it, applied through the scenario loader's own `--set` mechanism (so any
//! key can be sampled and a bad one is named as the loader names it), with seed
//! `derive_seed(seed, i)`; its values come from a separate stream of that seed. So a flight
//! depends on nothing but the campaign and `i`: it can be reflown alone
//! (`quadlab run --from-campaign FILE --index N`), in any order, on any number of threads or
//! machines (`--shard K/N`, or `--shard auto` inside a Slurm job array or a Kubernetes Indexed
//! Job, then `quadlab merge`). Schema: `scenarios/CAMPAIGNS.md`.

mod error;
mod load;
mod merge;
mod plots;
mod record;
mod results;
mod run;
mod sample;
mod scheduler;
mod shard;
mod spec;
mod summary;

pub use crate::criteria::{criterion_of, Criteria, KeyMetrics};
pub use error::CampaignError;
pub use load::{load_campaign, Campaign, MAX_DRAWS};
pub use merge::merge_results;
pub use plots::{BY_FACTOR_FILE, HISTOGRAMS_FILE};
pub use record::{FlightRecord, VehicleRecord};
pub use results::{read_results, write_results, ResultsRead, ResultsWriter, RESULTS_FILE};
pub use run::{
    run_campaign, write_report, write_summary, CampaignOptions, CampaignRun, SIDE_BY_SIDE,
    SUMMARY_FILE,
};
pub use sample::{draw, FlightParams};
pub use scheduler::{shard_from_env, ScheduledShard, Scheduler, SHARD_COUNT_VAR};
pub use shard::Shard;
pub use spec::{CampaignFile, OnInvalid, SampleSpec};
pub use summary::{
    format_campaign_table, format_success_line, percentiles, wilson_interval, CampaignSummary,
    FactorBin, Percentiles, VehicleSuccess, WorstFlight,
};
