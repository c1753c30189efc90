//! Detector settings from a file: `--config` on `detect`, `--detector` on `fly` and `demo`.

use std::path::{Path, PathBuf};

use anyhow::Context;
use hopdrone::detect::DetectorConfig;
use hopdrone::GridSize;

/// `--detector FILE.toml`, shared by the commands that fly.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct DetectorArgs {
    /// Detector settings (TOML, any `DetectorConfig` field; `hopdrone detect --show-config`
    /// prints them all). The grid always comes from the mission's patterns.
    #[arg(long, value_name = "FILE.toml")]
    pub detector: Option<PathBuf>,
}

impl DetectorArgs {
    /// The configuration for markers of `grid`: the file's settings (or the defaults) with the
    /// grid the patterns need.
    pub fn config(&self, grid: GridSize) -> anyhow::Result<DetectorConfig> {
        let mut cfg = match &self.detector {
            Some(p) => load(p)?,
            None => DetectorConfig::default(),
        };
        cfg.grid = grid;
        Ok(cfg)
    }
}

/// Reads a detector configuration file; the error names the file and what is wrong with it.
pub fn load(path: &Path) -> anyhow::Result<DetectorConfig> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read detector settings '{}'", path.display()))?;
    DetectorConfig::from_toml(&text)
        .with_context(|| format!("detector settings '{}'", path.display()))
}
