//! Detector settings from a file: `--config` on `detect`, `--detector` on `fly` and `demo`.

use std::path::{Path, PathBuf};

use anyhow::Context;
use hopdrone::detect::DetectorConfig;

/// `--detector FILE.toml`, shared by the commands that fly.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct DetectorArgs {
    /// Detector settings (TOML, any `DetectorConfig` field; `hopdrone detect --show-config`
    /// prints them all). The grid always comes from the mission's patterns.
    #[arg(long, value_name = "FILE.toml")]
    pub detector: Option<PathBuf>,
}

impl DetectorArgs {
    /// The file's settings, read and checked before anything flies; `None` without the option.
    pub fn load(&self) -> anyhow::Result<Option<DetectorConfig>> {
        self.detector.as_deref().map(load).transpose()
    }
}

/// Reads a detector configuration file; the error names the file and what is wrong with it.
pub fn load(path: &Path) -> anyhow::Result<DetectorConfig> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read detector settings '{}'", path.display()))?;
    DetectorConfig::from_toml(&text)
        .with_context(|| format!("detector settings '{}'", path.display()))
}
