//! Reading a scenario: TOML text (+ `--set` overrides) → [`ScenarioFile`] → validated [`Scenario`].

use super::error::ScenarioError;
use super::schema::ScenarioFile;
pub use super::toml_error::describe_toml_error;
use super::validate::validate;
use crate::airframe::{AirframeCache, AirframeModel};
use crate::sim::Rates;
use std::path::{Path, PathBuf};

/// A scenario that passed validation: ready to be built into a flight.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// Name (from the file or its stem).
    pub name: String,
    /// The file's content (after overrides).
    pub file: ScenarioFile,
    /// The nominal airframe (what the controller believes) of vehicle 0.
    pub airframe: AirframeModel,
    /// Every vehicle with its effective sections and nominal airframe (one for a
    /// single-vehicle file, built from its top-level sections).
    pub vehicles: Vec<super::fleet::ScenarioVehicle>,
    /// The rates, checked against the physics rate.
    pub rates: Rates,
    /// Bodies, attachments and obstacles with their names resolved.
    pub layout: crate::world::WorldLayout,
    /// Vehicle 0's joint drives, resolved (`[[joint]]`).
    pub joints: Vec<crate::sim::JointControl>,
    /// Things that are allowed but probably not meant (a gust after the flight ends).
    pub warnings: Vec<String>,
    /// The `--set key=value` overrides applied to the file, in order (empty: none).
    pub overrides: Vec<String>,
}

/// The largest scenario file quadlab reads, bytes. A scenario is a page of TOML (a long
/// waypoint list a few hundred kilobytes); a bigger file is a mistake, refused before it is read
/// into memory.
pub const MAX_SCENARIO_BYTES: u64 = 4 * 1024 * 1024;

/// Loads and validates a scenario file, applying `overrides` (`key.path=value`) first.
pub fn load_scenario(path: &Path, overrides: &[String]) -> Result<Scenario, ScenarioError> {
    let invalid = |message: String| ScenarioError::Invalid {
        path: path.to_path_buf(),
        field: "file".into(),
        message,
    };
    let bytes = crate::input::read_limited(path, MAX_SCENARIO_BYTES).map_err(|e| match e {
        crate::input::ReadLimitedError::Io(source) => ScenarioError::Read {
            path: path.to_path_buf(),
            source,
        },
        crate::input::ReadLimitedError::TooLarge { limit } => {
            invalid(format!("larger than {limit} bytes: not a scenario"))
        }
    })?;
    let text = crate::input::utf8_or_line(bytes).map_err(|(line, column, message)| {
        invalid(format!("line {line}, column {column}: {message}"))
    })?;
    parse_scenario(&text, path, overrides)
}

/// Parses scenario text; `path` names it in messages and anchors relative paths.
pub fn parse_scenario(
    text: &str,
    path: &Path,
    overrides: &[String],
) -> Result<Scenario, ScenarioError> {
    parse_scenario_with(text, path, overrides, &AirframeCache::default())
}

/// [`parse_scenario`], loading airframes through `airframes`: a caller that parses many
/// variants of one scenario (a campaign's flights) loads each URDF once.
pub fn parse_scenario_with(
    text: &str,
    path: &Path,
    overrides: &[String],
    airframes: &AirframeCache,
) -> Result<Scenario, ScenarioError> {
    let toml_error = |e: toml::de::Error| ScenarioError::Toml {
        path: path.to_path_buf(),
        message: describe_toml_error(text, &e),
    };
    let base: toml::Table = toml::from_str(text).map_err(toml_error)?;
    let mut value = base.clone();
    for assignment in overrides {
        apply_override(&mut value, assignment).map_err(|e| name_the_file(e, path))?;
    }
    reject_non_finite(&toml::Value::Table(value.clone()), "", path)?;
    let file: ScenarioFile = if overrides.is_empty() {
        toml::from_str(text).map_err(toml_error)?
    } else {
        toml::Value::Table(value)
            .try_into()
            .map_err(|e| blame_override(text, path, &base, overrides, &e))?
    };
    let mut scenario = validate(command_line_paths(file, overrides), path, airframes)
        .map_err(|e| blame_invalid(e, overrides))?;
    scenario.overrides = overrides.to_vec();
    Ok(scenario)
}

/// A `--set vehicle.NAME.…` that names no vehicle is about the file's `[[vehicle]]` list: the
/// message names the file too.
fn name_the_file(e: ScenarioError, path: &Path) -> ScenarioError {
    match e {
        ScenarioError::OverrideKey {
            assignment,
            message,
        } if assignment.trim_start().starts_with("vehicle.") => ScenarioError::OverrideKey {
            message: format!("{}: {message}", path.display()),
            assignment,
        },
        e => e,
    }
}

/// A field refused by validation that an override wrote (its dotted key is the field or a
/// prefix of it) is reported against that override, as `--set KEY=VALUE: FIELD: message`.
fn blame_invalid(e: ScenarioError, overrides: &[String]) -> ScenarioError {
    let ScenarioError::Invalid { field, message, .. } = &e else {
        return e;
    };
    let written_by = |a: &&String| {
        a.split_once('=').is_some_and(|(k, _)| {
            let k = k.trim();
            field == k || field.starts_with(&format!("{k}."))
        })
    };
    match overrides.iter().rev().find(written_by) {
        Some(assignment) => ScenarioError::Override {
            assignment: assignment.clone(),
            message: format!("{field}: {message}"),
        },
        None => e,
    }
}

/// Paths given with `--set airframe.model=…`, `--set airframe.sidecar=…` or
/// `--set airframe.package_path=[…]` (or the same keys of a `[[vehicle]]`) are typed relative
/// to the current directory, as everything on a command line is; paths written in the file stay
/// relative to the file. An absolute path survives `validate`'s join with the file's folder.
fn command_line_paths(mut file: ScenarioFile, overrides: &[String]) -> ScenarioFile {
    let set = |key: &str| {
        overrides
            .iter()
            .any(|a| a.split_once('=').is_some_and(|(k, _)| k.trim() == key))
    };
    let Ok(cwd) = std::env::current_dir() else {
        return file;
    };
    let from_cwd = |p: &str| cwd.join(p).to_string_lossy().into_owned();
    let rebase = |a: &mut super::schema::AirframeSection, prefix: &str| {
        if set(&format!("{prefix}airframe.model")) {
            a.model = from_cwd(&a.model);
        }
        if set(&format!("{prefix}airframe.sidecar")) {
            a.sidecar = a.sidecar.as_deref().map(from_cwd);
        }
        if set(&format!("{prefix}airframe.package_path")) {
            a.package_path = a.package_path.iter().map(|p| from_cwd(p)).collect();
        }
    };
    rebase(&mut file.airframe, "");
    // A fleet's vehicles, reached by index or by name (`--set vehicle.leader.airframe.model=…`).
    for (i, v) in file.vehicle.iter_mut().enumerate() {
        let name = v.name.clone();
        if let Some(a) = v.airframe.as_mut() {
            rebase(a, &format!("vehicle.{i}."));
            rebase(a, &format!("vehicle.{name}."));
        }
    }
    file
}

/// The error of a document that stopped parsing once `overrides` were applied, pinned on the
/// first override whose application gives that error, named by its dotted key (not by lines of
/// the rewritten document, which the user never sees). When the file alone already fails the
/// same way, the file's own error (with its line) is the one to show.
fn blame_override(
    text: &str,
    path: &Path,
    base: &toml::Table,
    overrides: &[String],
    e: &toml::de::Error,
) -> ScenarioError {
    let message = e.message().trim_end().to_string();
    let fails_the_same = |table: toml::Table| {
        toml::Value::Table(table)
            .try_into::<ScenarioFile>()
            .err()
            .is_some_and(|f| f.message().trim_end() == message)
    };
    if fails_the_same(base.clone()) {
        if let Err(e) = toml::from_str::<ScenarioFile>(text) {
            return ScenarioError::Toml {
                path: path.to_path_buf(),
                message: describe_toml_error(text, &e),
            };
        }
    }
    let mut table = base.clone();
    let mut blamed = overrides.last().cloned().unwrap_or_default();
    for assignment in overrides {
        // Every override applied once already: none of them fails to apply.
        if apply_override(&mut table, assignment).is_ok() && fails_the_same(table.clone()) {
            blamed = assignment.clone();
            break;
        }
    }
    let key = blamed
        .split_once('=')
        .map_or(blamed.as_str(), |(k, _)| k.trim());
    // toml names the keys it was in when it can ("in `controller.gains.z`"); that path is the
    // one to show when it reaches deeper than the override's own key.
    let shown = e.to_string();
    let deeper = shown
        .lines()
        .find_map(|l| l.strip_prefix("in `")?.strip_suffix('`'))
        .filter(|path| path.starts_with(key) && path.len() > key.len());
    let mut message = format!("{}: {message}", deeper.unwrap_or(key));
    if let Some(hint) = super::toml_error::nearest_key_hint(&message) {
        message = format!("{message}\n{hint}");
    }
    if super::toml_error::is_unknown_key(&message) {
        ScenarioError::OverrideKey {
            assignment: blamed,
            message,
        }
    } else {
        ScenarioError::Override {
            assignment: blamed,
            message,
        }
    }
}

/// Applies `a.b.c=value`: the value is read as TOML (number, bool, string, array, inline
/// table), or taken as a plain string if it does not parse. Numeric segments index arrays
/// (`wind.0.peak_w=[3, 0, 0]`).
fn apply_override(root: &mut toml::Table, assignment: &str) -> Result<(), ScenarioError> {
    let fail = |message: String| ScenarioError::OverrideKey {
        assignment: assignment.to_string(),
        message,
    };
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| fail("expected key=value".into()))?;
    let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let mut segments: Vec<&str> = key.trim().split('.').collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err(fail("empty key segment".into()));
    }
    // `vehicle.NAME.…` reaches the `[[vehicle]]` entry of that name (by index works as for any
    // array of tables).
    let index;
    if let (["vehicle", name, _, ..], Some(toml::Value::Array(vehicles))) =
        (segments.as_slice(), root.get("vehicle"))
    {
        if name.parse::<usize>().is_err() {
            index = super::fleet::vehicle_index(vehicles, name)
                .map_err(fail)?
                .to_string();
            segments[1] = &index;
        }
    } else if segments.first() == Some(&"vehicle") && segments.len() > 2 {
        return Err(fail("the scenario has no [[vehicle]] entries".into()));
    }
    let mut node = root;
    for (i, seg) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        if last {
            node.insert(seg.to_string(), value);
            return Ok(());
        }
        let entry = node
            .entry(seg.to_string())
            .or_insert_with(|| toml::Value::Table(Default::default()));
        if let Ok(index) = segments[i + 1].parse::<usize>() {
            let array = entry
                .as_array_mut()
                .ok_or_else(|| fail(format!("`{seg}` is not an array")))?;
            let item = array
                .get_mut(index)
                .ok_or_else(|| fail(format!("`{seg}` has no element {index}")))?;
            let table = item
                .as_table_mut()
                .ok_or_else(|| fail(format!("`{seg}.{index}` is not a table")))?;
            if i + 2 == segments.len() {
                return Err(fail(
                    "cannot replace a whole array element; set one of its keys".into(),
                ));
            }
            // Skip the index segment by recursing on the rest.
            let rest = segments[i + 2..].join(".");
            return apply_override(table, &format!("{rest}={raw}"));
        }
        node = entry
            .as_table_mut()
            .ok_or_else(|| fail(format!("`{seg}` is not a table")))?;
    }
    Ok(())
}

/// TOML allows `nan` and `inf`; no quantity in a scenario may be either.
fn reject_non_finite(value: &toml::Value, at: &str, path: &Path) -> Result<(), ScenarioError> {
    let child = |k: &str| {
        if at.is_empty() {
            k.to_string()
        } else {
            format!("{at}.{k}")
        }
    };
    match value {
        toml::Value::Float(f) if !f.is_finite() => Err(ScenarioError::Invalid {
            path: path.to_path_buf(),
            field: at.to_string(),
            message: format!("{f} is not a finite number"),
        }),
        toml::Value::Table(t) => t
            .iter()
            .try_for_each(|(k, v)| reject_non_finite(v, &child(k), path)),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, v)| reject_non_finite(v, &format!("{at}[{i}]"), path)),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_reach_nested_tables_and_arrays() {
        let mut t: toml::Table = toml::from_str("a = 1\n[b]\nc = 2\n[[w]]\nx = 1\n").unwrap();
        apply_override(&mut t, "b.c=3.5").unwrap();
        apply_override(&mut t, "w.0.x=[1, 2]").unwrap();
        apply_override(&mut t, "d.e=hello").unwrap();
        assert_eq!(t["b"]["c"].as_float(), Some(3.5));
        assert_eq!(t["w"][0]["x"].as_array().unwrap().len(), 2);
        assert_eq!(t["d"]["e"].as_str(), Some("hello"));
        assert!(apply_override(&mut t, "novalue").is_err());
        assert!(apply_override(&mut t, "w.7.x=1").is_err());
    }
}
