//! Where a scene comes from: a file (or the embedded default) and `--set` overrides. The command
//! line's arguments are one such source; a test, a bench or a study builds one directly.

use std::path::{Path, PathBuf};

use super::{Scene, SceneError, SceneParams};

/// A scene file (or the embedded default) and the overrides applied to it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneSource {
    /// Scene file (RON); without one, the embedded default scene (`scenes/default.ron`).
    pub scene: Option<PathBuf>,
    /// Overrides `PATH=VALUE` (VALUE is RON), applied in order after the file is read.
    pub set: Vec<String>,
}

impl SceneSource {
    /// Loads, overrides and validates the scene. Nothing is written before this succeeds.
    pub fn params(&self) -> Result<SceneParams, SceneError> {
        let mut scene = Scene::load(self.scene.as_deref())?;
        // Paths in a scene file are relative to its folder; `--set` values to the working
        // directory (they are applied after).
        if let Some(file) = &self.scene {
            let folder = file.parent().unwrap_or(Path::new(""));
            scene.domain.resolve_bed_from(folder);
            scene.bed.resolve_table(folder);
        }
        scene.apply_overrides(&self.set)?;
        scene.validate()
    }
}
