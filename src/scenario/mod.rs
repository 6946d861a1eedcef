//! Scenarios: the TOML a user writes, validated into typed parameters.

/// A TOML error as a user-facing message: toml's own text already carries line, column and a
/// caret under the offending span.
pub fn toml_error_message(_text: &str, error: &toml::de::Error) -> String {
    error.to_string()
}
