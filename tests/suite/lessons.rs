//! The shipped lessons: every step loads, and what a step's text says the motion is
//! (`expect`) is what `geardyn run` finds for its scenario.

use geardyn::lessons::{LESSONS, Lesson};
use geardyn::simulation::{Quiet, run};

#[test]
fn what_each_lesson_step_says_is_what_the_engine_finds() {
    let mut checked = 0;
    for (name, _) in LESSONS {
        let lesson = Lesson::shipped(name).expect("a shipped lesson");
        for (k, step) in lesson.steps.iter().enumerate() {
            let scenario = step.scenario().expect("a valid scenario");
            let Some(expected) = step.expected() else {
                continue;
            };
            let report = run(&scenario, &Quiet).expect("runs");
            assert_eq!(
                report.classification(),
                expected,
                "lesson {name}, step {} ({})",
                k + 1,
                step.title
            );
            checked += 1;
        }
    }
    assert!(checked >= 8, "{checked} steps checked");
}

#[test]
fn the_lessons_the_issue_asks_for_are_shipped() {
    let titles: Vec<String> = LESSONS
        .iter()
        .map(|(n, _)| Lesson::shipped(n).expect("lesson").title)
        .collect();
    for words in ["Fig. 3", "period doubling", "rattle"] {
        assert!(
            titles
                .iter()
                .any(|t| t.to_lowercase().contains(&words.to_lowercase())),
            "{words} in {titles:?}"
        );
    }
}
