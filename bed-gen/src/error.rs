//! Errors of bed generation.

/// What can go wrong when validating a bed configuration or generating a bed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BedError {
    /// A configuration value is out of its allowed range. `field` is the path inside the section
    /// (`"gsd"`, `"diameters[2]"`); the caller prefixes the scene path.
    #[error("{field} = {value}: {reason}")]
    InvalidParameter {
        /// Path of the field inside the configuration section.
        field: String,
        /// The offending value, as written.
        value: String,
        /// What is allowed, and why.
        reason: String,
    },
    /// No valid position was found for a disk: the front has no gap that can hold it.
    #[error(
        "no valid position for disk {index} (diameter {diameter} m) after {placed} disks: \
         the size range may be too wide for the domain length"
    )]
    NoCandidate {
        /// Index the disk would have had.
        index: usize,
        /// Its diameter (m).
        diameter: f64,
        /// Disks placed so far.
        placed: usize,
    },
}
