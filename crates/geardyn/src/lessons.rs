//! Lessons: guided sequences a teacher steps through in front of a class. Each step loads a
//! scenario (a preset with overrides), says in two or three sentences what to look at and
//! why, names the panel that matters and, where the text states it, the response the step
//! shows (`expect`, checked by the tests against the engine). Lessons are TOML files like
//! presets: the shipped ones are in `lessons/`, a teacher's own are opened from a file.
//!
//! ```toml
//! title = "Linear resonance to chaos"
//! description = "…"
//!
//! [[step]]
//! title = "A linear pair"
//! preset = "linear-resonance"
//! set = ["speed=0.79"]        # optional, as `--set`
//! panel = "history"           # history, phase, poincare, spectrum, bifurcation, map
//! expect = "period-1"         # optional: the classification `geardyn run` finds
//! text = "…"
//! ```

use std::path::Path;

use serde::Deserialize;

use crate::analysis::Classification;
use crate::scenario::{Scenario, ScenarioError, preset};

/// The shipped lessons: (name, file contents).
pub const LESSONS: &[(&str, &str)] = &[
    ("coupling", include_str!("../../../lessons/coupling.toml")),
    (
        "route-to-chaos",
        include_str!("../../../lessons/route-to-chaos.toml"),
    ),
    (
        "idle-rattle",
        include_str!("../../../lessons/idle-rattle.toml"),
    ),
];

/// The shipped lessons' names and titles (or why one does not read), read once: the
/// window's menu lists them every frame it is open.
pub fn shipped_titles() -> &'static [(&'static str, String)] {
    static TITLES: std::sync::OnceLock<Vec<(&'static str, String)>> = std::sync::OnceLock::new();
    TITLES.get_or_init(|| {
        LESSONS
            .iter()
            .map(|(name, _)| {
                let title = Lesson::shipped(name).map_or_else(|e| e.to_string(), |l| l.title);
                (*name, title)
            })
            .collect()
    })
}

/// The panels a step can point at (the window's panel names).
pub const PANELS: &[&str] = &[
    "history",
    "phase",
    "poincare",
    "spectrum",
    "bifurcation",
    "map",
];

/// Largest lesson file read.
const MAX_LESSON_BYTES: u64 = 1 << 20;

/// A lesson: a title and its steps.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// Shown above the steps.
    pub title: String,
    /// One line on what the lesson is about.
    #[serde(default)]
    pub description: String,
    /// The steps, in order.
    #[serde(rename = "step")]
    pub steps: Vec<Step>,
}

/// One step of a lesson.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Its heading.
    pub title: String,
    /// The preset it starts from.
    pub preset: String,
    /// Overrides, `KEY=VALUE` as on the command line.
    #[serde(default)]
    pub set: Vec<String>,
    /// Both models overlaid (coupled and uncoupled).
    #[serde(default)]
    pub overlay: bool,
    /// The panel to look at (one of [`PANELS`]).
    pub panel: String,
    /// The classification label the step's scenario has (`period-1`, `chaotic`, …), if the
    /// text says so.
    #[serde(default)]
    pub expect: Option<String>,
    /// What to look at and why.
    pub text: String,
}

/// Why a lesson cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LessonError {
    /// Not readable, not TOML, or not a lesson's fields.
    #[error("{source_name}: {message}")]
    Syntax {
        /// The file (or the shipped lesson's name).
        source_name: String,
        /// What is wrong.
        message: String,
    },
    /// A step whose scenario, panel or expectation is not valid.
    #[error("{source_name}, step {step} ({title}): {message}")]
    Step {
        /// The file.
        source_name: String,
        /// Its number, from 1.
        step: usize,
        /// Its title.
        title: String,
        /// What is wrong.
        message: String,
    },
}

impl Step {
    /// The scenario of the step: its preset with its overrides.
    ///
    /// # Errors
    /// An unknown preset, a bad override.
    pub fn scenario(&self) -> Result<Scenario, ScenarioError> {
        preset(&self.preset)?.with_assignments(&self.set)
    }

    /// The classification the step says it shows.
    #[must_use]
    pub fn expected(&self) -> Option<Classification> {
        self.expect.as_deref().and_then(Classification::from_label)
    }
}

impl Lesson {
    /// Reads and checks a lesson (every step's scenario, panel and expectation).
    ///
    /// # Errors
    /// [`LessonError`] naming the file, the step and what is wrong.
    pub fn parse(text: &str, source_name: &str) -> Result<Self, LessonError> {
        let lesson: Self = toml::from_str(text).map_err(|e| LessonError::Syntax {
            source_name: source_name.to_string(),
            message: e.message().to_string(),
        })?;
        if lesson.steps.is_empty() {
            return Err(LessonError::Syntax {
                source_name: source_name.to_string(),
                message: "a lesson needs at least one [[step]]".to_string(),
            });
        }
        for (k, step) in lesson.steps.iter().enumerate() {
            let fail = |message: String| LessonError::Step {
                source_name: source_name.to_string(),
                step: k + 1,
                title: step.title.clone(),
                message,
            };
            step.scenario().map_err(|e| fail(e.to_string()))?;
            if !PANELS.contains(&step.panel.as_str()) {
                return Err(fail(format!(
                    "panel = \"{}\" is not one of {}",
                    step.panel,
                    PANELS.join(", ")
                )));
            }
            if let Some(expect) = &step.expect
                && step.expected().is_none()
            {
                return Err(fail(format!(
                    "expect = \"{expect}\" is not a classification (period-N, quasi-periodic, aperiodic, chaotic, diverged)"
                )));
            }
        }
        Ok(lesson)
    }

    /// A lesson file.
    ///
    /// # Errors
    /// Unreadable, or as [`Self::parse`].
    pub fn from_file(path: &Path) -> Result<Self, LessonError> {
        let name = path.display().to_string();
        let text =
            crate::files::read_text(path, MAX_LESSON_BYTES).map_err(|e| LessonError::Syntax {
                source_name: name.clone(),
                message: e.to_string(),
            })?;
        Self::parse(&text, &name)
    }

    /// A shipped lesson by name.
    ///
    /// # Errors
    /// An unknown name (with the names there are), or a shipped lesson that does not parse.
    pub fn shipped(name: &str) -> Result<Self, LessonError> {
        let (_, text) =
            LESSONS
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| LessonError::Syntax {
                    source_name: name.to_string(),
                    message: format!(
                        "no such lesson (shipped: {})",
                        LESSONS
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                })?;
        Self::parse(text, &format!("lessons/{name}.toml"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_lesson_reads_and_a_bad_one_is_named() {
        for (name, _) in LESSONS {
            let lesson = Lesson::shipped(name).expect("a shipped lesson");
            assert!(lesson.steps.len() >= 3, "{name}");
        }
        let bad = "title = \"t\"\n[[step]]\ntitle = \"one\"\npreset = \"paper-fig3\"\npanel = \"poincare\"\ntext = \"x\"\n[[step]]\ntitle = \"two\"\npreset = \"paper-fig3\"\nset = [\"speed=-1\"]\npanel = \"poincare\"\ntext = \"x\"\n";
        let error = Lesson::parse(bad, "mine.toml")
            .expect_err("a bad speed")
            .to_string();
        assert!(
            error.starts_with("mine.toml, step 2 (two): ") && error.contains("speed"),
            "{error}"
        );
        let error = Lesson::parse(&bad.replace("\"poincare\"", "\"nowhere\""), "mine.toml")
            .expect_err("a bad panel")
            .to_string();
        assert!(
            error.contains("step 1") && error.contains("nowhere"),
            "{error}"
        );
        assert!(Lesson::shipped("none").is_err());
    }
}
