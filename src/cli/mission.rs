use std::path::PathBuf;
use std::process::ExitCode;

use hopdrone::pilot::Mission;

#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Print a mission (the built-in default when no file is given) as TOML, or as JSON.
    Show {
        /// Mission file (TOML) or a built-in mission (default, course, course-blind); omit for
        /// the built-in default.
        file: Option<PathBuf>,
        /// JSON instead of TOML.
        #[arg(long)]
        json: bool,
    },
}

/// The mission a command should fly: the file's, a built-in one by name (`default`, `course`,
/// `course-blind`, when no file of that name exists), or the built-in default.
pub fn load(file: Option<&std::path::Path>) -> anyhow::Result<Mission> {
    match file {
        Some(p) => {
            if !p.exists() {
                if let Some(m) = p.to_str().and_then(Mission::builtin_named) {
                    return Ok(m);
                }
                anyhow::bail!(
                    "no mission file {} and no built-in mission of that name (built-in: {}; 'hopdrone mission show > my.toml' writes the default to start from)",
                    p.display(),
                    Mission::BUILTIN_NAMES.join(", ")
                );
            }
            Ok(Mission::load(p)?)
        }
        None => Ok(Mission::builtin()),
    }
}

pub fn run(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Show { file, json } => {
            let mission = load(file.as_deref())?;
            if json {
                println!("{}", serde_json::to_string_pretty(&mission.to_json())?);
            } else {
                print!("{}", mission.to_toml_string());
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
