//! Reading a scenario: TOML text (+ `--set` overrides) → [`ScenarioFile`] → validated [`Scenario`].

use super::error::ScenarioError;
use super::schema::ScenarioFile;
use super::validate::validate;
use crate::airframe::AirframeModel;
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
    /// The nominal airframe (what the controller believes).
    pub airframe: AirframeModel,
    /// The rates, checked against the physics rate.
    pub rates: Rates,
    /// Things that are allowed but probably not meant (a gust after the flight ends).
    pub warnings: Vec<String>,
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
    let toml_error = |e: toml::de::Error, text: &str| ScenarioError::Toml {
        path: path.to_path_buf(),
        message: describe_toml_error(text, &e),
    };
    let mut value: toml::Table = toml::from_str(text).map_err(|e| toml_error(e, text))?;
    for assignment in overrides {
        apply_override(&mut value, assignment)?;
    }
    reject_non_finite(&toml::Value::Table(value.clone()), "", path)?;
    let file: ScenarioFile = if overrides.is_empty() {
        toml::from_str(text).map_err(|e| toml_error(e, text))?
    } else {
        let rewritten = toml::to_string(&value).map_err(|e| ScenarioError::Override {
            assignment: overrides.join(" "),
            message: e.to_string(),
        })?;
        toml::from_str(&rewritten).map_err(|e| ScenarioError::Toml {
            path: path.to_path_buf(),
            message: format!(
                "after --set overrides: {}",
                describe_toml_error(&rewritten, &e)
            ),
        })?
    };
    validate(file, path)
}

/// toml's message (line, column, caret), plus the nearest valid key for an unknown one.
pub fn describe_toml_error(_text: &str, e: &toml::de::Error) -> String {
    let message = e.to_string();
    match nearest_key_hint(&message) {
        Some(hint) => format!("{}\n{hint}", message.trim_end()),
        None => message,
    }
}

/// From serde's "unknown field `x`, expected one of `a`, `b`" (or "unknown variant"), the
/// closest expected name by edit distance.
fn nearest_key_hint(message: &str) -> Option<String> {
    let (kind, rest) = ["unknown field `", "unknown variant `"]
        .iter()
        .find_map(|k| message.split_once(k).map(|(_, r)| (*k, r)))?;
    let (given, expected) = rest.split_once('`')?;
    let names: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    let best = names
        .iter()
        .min_by_key(|n| strsim::damerau_levenshtein(given, n))?;
    let what = if kind.contains("field") {
        "key"
    } else {
        "value"
    };
    Some(format!(
        "help: unknown {what} `{given}`; the nearest valid one is `{best}`"
    ))
}

/// Applies `a.b.c=value`: the value is read as TOML (number, bool, string, array, inline
/// table), or taken as a plain string if it does not parse. Numeric segments index arrays
/// (`wind.0.peak_w=[3, 0, 0]`).
fn apply_override(root: &mut toml::Table, assignment: &str) -> Result<(), ScenarioError> {
    let fail = |message: String| ScenarioError::Override {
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
    let segments: Vec<&str> = key.trim().split('.').collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err(fail("empty key segment".into()));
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
    fn nearest_key_is_suggested() {
        let msg = "unknown field `durtion_s`, expected one of `name`, `duration_s`, `seed`";
        assert_eq!(
            nearest_key_hint(msg).unwrap(),
            "help: unknown key `durtion_s`; the nearest valid one is `duration_s`"
        );
    }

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
