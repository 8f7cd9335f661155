//! The presets shipped with geardyn: the commented files in `presets/`, compiled in.

use super::{Scenario, ScenarioError};

/// Every shipped preset: (name, file contents).
pub const PRESETS: &[(&str, &str)] = &[
    (
        "paper-fig3",
        include_str!("../../../../presets/paper-fig3.toml"),
    ),
    (
        "paper-fig3-uncoupled",
        include_str!("../../../../presets/paper-fig3-uncoupled.toml"),
    ),
    (
        "paper-fig4",
        include_str!("../../../../presets/paper-fig4.toml"),
    ),
    (
        "paper-fig4-uncoupled",
        include_str!("../../../../presets/paper-fig4-uncoupled.toml"),
    ),
    (
        "linear-resonance",
        include_str!("../../../../presets/linear-resonance.toml"),
    ),
    (
        "jump-phenomenon",
        include_str!("../../../../presets/jump-phenomenon.toml"),
    ),
    (
        "period-doubling",
        include_str!("../../../../presets/period-doubling.toml"),
    ),
    (
        "idle-rattle",
        include_str!("../../../../presets/idle-rattle.toml"),
    ),
    (
        "regime-map",
        include_str!("../../../../presets/regime-map.toml"),
    ),
    (
        "coexisting-attractors",
        include_str!("../../../../presets/coexisting-attractors.toml"),
    ),
];

/// Loads a shipped preset by name.
///
/// # Errors
/// Unknown name, or a malformed preset (a bug caught by the tests).
pub fn preset(name: &str) -> Result<Scenario, ScenarioError> {
    let (_, text) =
        PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| ScenarioError::UnknownPreset {
                name: super::text::brief(name),
                available: PRESETS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
    Scenario::from_toml(text, &format!("preset {name}"))
}
