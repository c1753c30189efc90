//! What one entry of a pattern's sequence may be: an SDK command, sent once, or an action flown
//! by the marker's pose (`approach CM`, `align`, `center`; see [`super::approach`]), with the
//! text form a mission file uses for both. The vocabulary that the mission checks when it loads,
//! and that the sequence runner and the approach fly; re-exported by `pilot::mission`.

use crate::tello::{Command, CommandError};

/// One entry of a pattern's sequence: an SDK command, or an action flown by the marker's pose
/// (measure, move, measure again; see [`super::approach`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// One SDK command, sent once.
    Send(Command),
    /// Stop this many cm in front of the marker, centred on it and facing it.
    Approach(u32),
    /// Turn to face the marker squarely (look along its normal).
    Align,
    /// Move sideways and up or down until the marker is centred in the view.
    Center,
}

/// Range of `approach CM` (cm): the SDK's range of a straight move.
pub const APPROACH_CM: (u32, u32) = crate::tello::command::MOVE_CM;

impl Action {
    /// The SDK command, when this is one.
    pub fn command(&self) -> Option<&Command> {
        match self {
            Action::Send(c) => Some(c),
            _ => None,
        }
    }

    /// Whether this flies by the marker's pose (and so needs its size).
    pub fn needs_pose(&self) -> bool {
        !matches!(self, Action::Send(_))
    }
}

impl From<Command> for Action {
    fn from(c: Command) -> Self {
        Action::Send(c)
    }
}

impl PartialEq<Command> for Action {
    fn eq(&self, other: &Command) -> bool {
        self.command() == Some(other)
    }
}

impl std::fmt::Display for Action {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Action::Send(c) => write!(f, "{c}"),
            Action::Approach(cm) => write!(f, "approach {cm}"),
            Action::Align => f.write_str("align"),
            Action::Center => f.write_str("center"),
        }
    }
}

/// Why an action's text is not one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ActionError {
    #[error("'approach' takes one argument, the distance to stop in front of the marker in cm ({}..={}), e.g. 'approach 80'", APPROACH_CM.0, APPROACH_CM.1)]
    ApproachArgs,
    #[error("'approach {cm}': the distance must be {}..={} cm", APPROACH_CM.0, APPROACH_CM.1)]
    ApproachRange { cm: i64 },
    #[error("'{0}' takes no argument")]
    NoArgs(String),
    #[error(transparent)]
    Command(#[from] CommandError),
}

impl std::str::FromStr for Action {
    type Err = ActionError;

    /// An action's text (`approach 80`, `align`, `center`) or an SDK command's, checked for
    /// range.
    fn from_str(text: &str) -> Result<Action, ActionError> {
        let words: Vec<&str> = text.split_whitespace().collect();
        match words.first().map(|w| w.to_ascii_lowercase()).as_deref() {
            Some("approach") => {
                let [_, n] = words[..] else {
                    return Err(ActionError::ApproachArgs);
                };
                let cm: i64 = n.parse().map_err(|_| ActionError::ApproachArgs)?;
                if !(APPROACH_CM.0 as i64..=APPROACH_CM.1 as i64).contains(&cm) {
                    return Err(ActionError::ApproachRange { cm });
                }
                Ok(Action::Approach(cm as u32))
            }
            Some(w @ ("align" | "center")) => {
                if words.len() != 1 {
                    return Err(ActionError::NoArgs(w.to_string()));
                }
                Ok(if w == "align" {
                    Action::Align
                } else {
                    Action::Center
                })
            }
            _ => {
                let cmd: Command = text.parse()?;
                cmd.validate()?;
                Ok(Action::Send(cmd))
            }
        }
    }
}
