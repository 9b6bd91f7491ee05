//! Where a command's parameters come from: a preset, parameter files and
//! `--set` assignments, and for commands on a recorded bag the parameter set
//! the bag records.

use std::path::{Path, PathBuf};

use gearnoise_core::config::ParamSet;
use gearnoise_recording::BagReader;
use gearnoise_session::error::Result;
use gearnoise_session::session::recorded_params::{
    apply_recorded, check_recorded_files, recorded_record, RecordSource,
};
use gearnoise_session::session::replay::open_for_replay;

/// The preset every command starts from (`--preset`).
pub const DEFAULT_PRESET: &str = "nasa-glenn";

/// Parameter sources shared by every command (`--preset`, `--config`, `--set`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sources {
    /// Built-in preset to start from.
    pub preset: String,
    /// ROS 2 parameter YAML files, applied in order.
    pub config: Vec<PathBuf>,
    /// `dotted.name=value` assignments, applied after the files.
    pub set: Vec<String>,
}

impl Default for Sources {
    fn default() -> Self {
        Sources {
            preset: DEFAULT_PRESET.to_string(),
            config: Vec::new(),
            set: Vec::new(),
        }
    }
}

impl Sources {
    /// The preset, overlaid by the parameters recorded in the open `bag` (if
    /// given and it holds them), then by the files, then by every `set`; and
    /// whether the bag's parameters were applied. Warnings about parameters
    /// that do not apply to the chosen model are pushed to `warnings`.
    pub fn load_over(
        &self,
        bag: Option<(&BagReader, &Path)>,
        warnings: &mut Vec<String>,
    ) -> Result<(ParamSet, bool)> {
        let mut params = ParamSet::preset(&self.preset)?;
        let recorded = match bag {
            Some((reader, path)) => apply_recorded(&mut params, reader, path)?,
            None => false,
        };
        for file in &self.config {
            params.apply_file(file)?;
        }
        for assignment in &self.set {
            params.apply_set(assignment)?;
        }
        warnings.extend(gearnoise_model::analysis::inapplicable_parameters(&params));
        Ok((params, recorded))
    }

    /// [`Self::load_over`] without a bag.
    pub fn load(&self, warnings: &mut Vec<String>) -> Result<ParamSet> {
        Ok(self.load_over(None, warnings)?.0)
    }
}

/// Parameter sources of a command on a recorded bag: by default the
/// parameters the bag records come between the preset and the files.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RecordedSources {
    /// Preset, files and assignments.
    pub sources: Sources,
    /// Ignore the bag's recorded parameters (`--no-recorded-parameters`).
    pub no_recorded_parameters: bool,
    /// Read the files the recorded parameters name (`--allow-recorded-files`).
    pub allow_recorded_files: bool,
}

impl RecordedSources {
    /// The parameters for `bag` (None: the sources alone), and which copy of
    /// the bag's record was applied (None: the preset).
    pub fn load_for(
        &self,
        bag: Option<&Path>,
        warnings: &mut Vec<String>,
    ) -> Result<(ParamSet, Option<RecordSource>)> {
        match bag.filter(|_| !self.no_recorded_parameters) {
            Some(bag) => self.load_for_open(&open_for_replay(bag)?, bag, warnings),
            None => Ok((self.sources.load_over(None, warnings)?.0, None)),
        }
    }

    /// [`Self::load_for`] of a bag already open (`path` names it).
    pub fn load_for_open(
        &self,
        reader: &BagReader,
        path: &Path,
        warnings: &mut Vec<String>,
    ) -> Result<(ParamSet, Option<RecordSource>)> {
        let bag = Some((reader, path)).filter(|_| !self.no_recorded_parameters);
        let (params, recorded) = self.sources.load_over(bag, warnings)?;
        if bag.is_some() {
            check_recorded_files(&params, reader, path, self.allow_recorded_files)?;
        }
        // Which copy of the record was applied (the MCAP record or custom_data).
        let source = recorded
            .then(|| recorded_record(reader))
            .transpose()?
            .flatten()
            .map(|(_, source)| source);
        Ok((params, source))
    }

    /// Where the parameters came from, in the order applied: the recorded
    /// set (or the preset), then each file and each assignment.
    pub fn describe(&self, recorded: Option<RecordSource>) -> String {
        let preset = &self.sources.preset;
        let mut parts = vec![match (recorded, self.no_recorded_parameters) {
            (Some(source), _) => format!("as recorded in the bag, from {}", source.describe()),
            (None, true) => format!("--preset {preset} (the recorded ones ignored)"),
            (None, false) => format!("--preset {preset} (the bag holds none)"),
        }];
        parts.extend(
            self.sources
                .config
                .iter()
                .map(|f| format!("--config {}", f.display())),
        );
        parts.extend(self.sources.set.iter().map(|a| format!("--set {a}")));
        parts.join(", then ")
    }
}
