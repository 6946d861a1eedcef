//! Airframes already loaded, for a caller that validates many scenarios of the same files.
//!
//! A campaign parses and validates its base scenario again for every flight and every redraw
//! (the samples are applied to the TOML, so each flight is checked like a file of its own), and
//! loading the URDF was most of that: ≈ 3.4 M instructions a load, ≈ 2.6 loads a flight of the
//! standard mismatch campaign (half its inertia draws are redrawn), ≈ 3 % of the flight. A
//! cache owned by the campaign loads each (URDF, sidecar, options) once, so every flight of
//! one campaign also flies the files as they were when it started, not as an editor left them
//! halfway through.

use super::{load_airframe_with, AirframeError, LoadOptions, LoadedAirframe};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Distinct airframes kept. A campaign has one or a few (an override may swap the model); a
/// bound keeps a caller that loads endless distinct files from growing without end.
const CAPACITY: usize = 16;

/// Loaded airframes by what they were loaded from. Shared between the threads of a campaign;
/// loads happen outside the lock, so two threads may load the same airframe once each.
#[derive(Debug, Default)]
pub struct AirframeCache {
    entries: Mutex<Vec<(Key, LoadedAirframe)>>,
}

#[derive(Debug, PartialEq)]
struct Key {
    urdf: PathBuf,
    sidecar: Option<PathBuf>,
    options: LoadOptions,
}

impl AirframeCache {
    /// [`load_airframe_with`], or a copy of what it returned for the same paths and options
    /// before. A failed load is not kept: it is tried (and reported) again.
    pub fn load(
        &self,
        urdf_path: &Path,
        sidecar: Option<&Path>,
        options: &LoadOptions,
    ) -> Result<LoadedAirframe, AirframeError> {
        let key = Key {
            urdf: urdf_path.to_path_buf(),
            sidecar: sidecar.map(Path::to_path_buf),
            options: options.clone(),
        };
        if let Some((_, loaded)) = self.lock().iter().find(|(k, _)| *k == key) {
            return Ok(loaded.clone());
        }
        let loaded = load_airframe_with(urdf_path, sidecar, options)?;
        let mut entries = self.lock();
        if entries.len() < CAPACITY && !entries.iter().any(|(k, _)| *k == key) {
            entries.push((key, loaded.clone()));
        }
        Ok(loaded)
    }

    /// Airframes held.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether nothing has been loaded through this cache yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<(Key, LoadedAirframe)>> {
        // A panic while holding the lock leaves only whole entries behind.
        self.entries
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_urdf() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/zeghlache_quadrotor.urdf")
    }

    #[test]
    fn a_second_load_is_the_first_ones_airframe() {
        let cache = AirframeCache::default();
        let options = LoadOptions::default();
        let first = cache.load(&paper_urdf(), None, &options).unwrap();
        let second = cache.load(&paper_urdf(), None, &options).unwrap();
        assert_eq!(cache.len(), 1);
        let direct = load_airframe_with(&paper_urdf(), None, &options).unwrap();
        for loaded in [&first, &second] {
            assert_eq!(format!("{:?}", loaded.model), format!("{:?}", direct.model));
            assert_eq!(loaded.warnings, direct.warnings);
        }
    }

    #[test]
    fn other_files_or_options_are_other_entries_and_failures_are_not_kept() {
        let cache = AirframeCache::default();
        let options = LoadOptions::default();
        cache.load(&paper_urdf(), None, &options).unwrap();
        let hulls = LoadOptions {
            mesh_collision: crate::airframe::MeshCollision::ConvexHull,
            ..LoadOptions::default()
        };
        cache.load(&paper_urdf(), None, &hulls).unwrap();
        let arm = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/quadrotor_arm.urdf");
        let arm_model = cache.load(&arm, None, &options).unwrap().model;
        assert_eq!(cache.len(), 3);
        assert!(!arm_model.articulation.is_empty());
        let missing = Path::new("no/such/airframe.urdf");
        assert!(cache.load(missing, None, &options).is_err());
        assert!(cache.load(missing, None, &options).is_err());
        assert_eq!(cache.len(), 3);
    }
}
