//! Everything that can be wrong with a scene, said so that the user can fix it: where (file,
//! line and column, or the field's path), what was found, and what is allowed.

use std::path::PathBuf;

/// A scene that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("cannot read scene file {path}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The RON text does not parse, or a value has the wrong type or an unknown name.
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax {
        /// The file (or `--set` argument, or `<default scene>`).
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser says, with the field's path when known.
        message: String,
    },
    /// A `--set PATH=VALUE` override that cannot be applied.
    #[error("--set {argument}: {message}")]
    Override {
        /// The argument as given.
        argument: String,
        /// Why it cannot be applied.
        message: String,
    },
    /// A value out of its allowed range.
    #[error("{path} = {shown}: {reason}", shown = shown(.value))]
    Invalid {
        /// Dotted path of the field in the scene (`env.rh`).
        path: String,
        /// The value found.
        value: String,
        /// What is allowed, and why.
        reason: String,
    },
}

/// A value as the user reads it: a number that prints as a long run of digits (`1e300`, `1e-300`
/// written out) in scientific notation instead.
fn shown(value: &str) -> String {
    match value.parse::<f64>() {
        Ok(v) if value.len() > 12 && format!("{v:e}").len() < value.len() => format!("{v:e}"),
        _ => value.to_string(),
    }
}

impl SceneError {
    /// An out-of-range value at `path`.
    pub fn invalid(
        path: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            path: path.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// Prefixes the path of an [`SceneError::Invalid`] with a section (`prefix.path`).
    pub fn in_section(self, section: &str) -> Self {
        match self {
            Self::Invalid {
                path,
                value,
                reason,
            } => Self::Invalid {
                path: format!("{section}.{path}"),
                value,
                reason,
            },
            other => other,
        }
    }
}

/// Turns a physics crate's `InvalidParameter { field, value, reason }` into a scene error at
/// `section.field`.
pub(crate) trait IntoSceneError {
    /// The error, located in `section`.
    fn in_section(self, section: &str) -> SceneError;
}

impl IntoSceneError for bed_gen::BedError {
    fn in_section(self, section: &str) -> SceneError {
        match self {
            bed_gen::BedError::InvalidParameter {
                field,
                value,
                reason,
            } => SceneError::Invalid {
                path: format!("{section}.{field}"),
                value,
                reason,
            },
            other => SceneError::Invalid {
                path: section.to_string(),
                value: String::new(),
                reason: other.to_string(),
            },
        }
    }
}

impl IntoSceneError for wind::WindError {
    fn in_section(self, section: &str) -> SceneError {
        match self {
            wind::WindError::InvalidParameter {
                field,
                value,
                reason,
            } => SceneError::Invalid {
                path: format!("{section}.{field}"),
                value,
                reason,
            },
            other => SceneError::invalid(section, "", other.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_are_shown_in_scientific_notation() {
        let e = SceneError::invalid("grains.density", 1e300, "too dense");
        assert_eq!(e.to_string(), "grains.density = 1e300: too dense");
        let e = SceneError::invalid("charging.carrier_mass", 1.67262192595e-27, "m");
        assert_eq!(
            e.to_string(),
            "charging.carrier_mass = 1.67262192595e-27: m"
        );
        for short in [
            "-2650",
            "0.00025",
            "NaN",
            "-inf",
            "Explicit",
            "123456789.25",
        ] {
            assert_eq!(shown(short), short);
        }
    }
}
