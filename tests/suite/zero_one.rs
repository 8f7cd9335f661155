//! The 0–1 test for chaos on the presets (docs/model.md (L2)): K against λ's classification.

use geardyn::analysis::Classification;
use geardyn::export::ZeroOneSummary;
use geardyn::scenario::{PRESETS, preset};
use geardyn::simulation::{Quiet, run};

/// Every periodic preset reads K < 0.1 and every chaotic one K > 0.9, at the preset's own
/// settings (its record and Lyapunov stretch once a mesh period), and the summary says the two
/// tests agree.
#[test]
fn periodic_presets_read_zero_and_chaotic_ones_one() {
    let (mut periodic, mut chaotic) = (0, 0);
    for (name, _) in PRESETS {
        let report = run(&preset(name).expect("preset"), &Quiet).expect("run");
        let test = report
            .zero_one
            .expect("a series of at least 100 mesh periods");
        let mesh_periods =
            report.scenario.run.record_periods + report.scenario.run.lyapunov_periods;
        assert_eq!(test.samples, (mesh_periods as usize).min(2000), "{name}");
        match report.classification() {
            Classification::Periodic { .. } => {
                periodic += 1;
                assert!(test.k < 0.1, "{name}: periodic, K = {}", test.k);
            }
            Classification::Chaotic => {
                chaotic += 1;
                assert!(test.k > 0.9, "{name}: chaotic, K = {}", test.k);
            }
            other => panic!("{name}: {other:?}"),
        }
        let summary = ZeroOneSummary::of(&report).expect("a test");
        assert_eq!(summary.agrees_with_lambda, Some(true), "{name}");
        assert_eq!(geardyn::export::zero_one_disagreement(&report), None);
    }
    assert!(
        periodic >= 5 && chaotic >= 3,
        "{periodic} periodic, {chaotic} chaotic"
    );
}

/// Too short a series is no test: a record and Lyapunov stretch under 100 mesh periods leave
/// the summary's `zero_one` empty, and a diverged run has none.
#[test]
fn short_or_diverged_runs_have_no_zero_one_test() {
    let short = preset("paper-fig4")
        .and_then(|s| s.with_assignments(&["record_periods=40", "lyapunov_periods=40"]))
        .expect("scenario");
    let report = run(&short, &Quiet).expect("run");
    assert_eq!(report.zero_one, None);
    assert!(ZeroOneSummary::of(&report).is_none());
    let diverging = preset("paper-fig4")
        .and_then(|s| s.with_assignments(&["divergence_bound=1e-3"]))
        .expect("scenario");
    assert_eq!(run(&diverging, &Quiet).expect("run").zero_one, None);
}
