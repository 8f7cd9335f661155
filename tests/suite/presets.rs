//! The shipped presets show what their files say: the paper's findings and the teaching cases.

use geardyn::analysis::{Classification, ContactRegime, detect_period};
use geardyn::scenario::{Key, PRESETS, preset};
use geardyn::simulation::{Quiet, RunReport, run};
use geardyn::sweep::{Direction, Start, SweepSpec, sweep};

fn report(name: &str) -> RunReport {
    run(&preset(name).expect("preset loads"), &Quiet).expect("runs")
}

fn amplitude(report: &RunReport, key: &str) -> f64 {
    let index = report
        .observables
        .iter()
        .position(|o| o.key.to_string() == key)
        .expect("observable");
    report.amplitudes[index].peak_to_peak()
}

#[test]
fn every_file_in_presets_is_shipped_and_loads() {
    let tomls = |dir: &str| -> Vec<std::path::PathBuf> {
        std::fs::read_dir(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir))
            .expect("a presets folder")
            .filter_map(|e| Some(e.ok()?.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect()
    };
    let mut files: Vec<String> = tomls("presets")
        .iter()
        .filter_map(|p| p.file_stem()?.to_str().map(str::to_string))
        .collect();
    files.sort();
    let mut shipped: Vec<String> = PRESETS.iter().map(|(n, _)| (*n).to_string()).collect();
    shipped.sort();
    assert_eq!(files, shipped);
    for name in shipped {
        let scenario = preset(&name).expect("loads");
        assert!(
            !scenario.description.is_empty(),
            "{name} has no description"
        );
    }
    // The gearbox files (shipped as files, /usr/share/geardyn/gearbox): each a gearbox.
    let gearboxes = tomls("presets/gearbox");
    assert!(!gearboxes.is_empty());
    for path in gearboxes {
        let text = std::fs::read_to_string(&path).expect("readable");
        geardyn::gearbox::Gearbox::from_toml(&text)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

#[test]
fn paper_fig3_both_models_are_periodic_with_different_amplitudes() {
    let (coupled, single) = (report("paper-fig3"), report("paper-fig3-uncoupled"));
    assert!(
        matches!(coupled.classification(), Classification::Periodic { .. }),
        "{:?}",
        coupled.classification()
    );
    assert!(
        matches!(single.classification(), Classification::Periodic { .. }),
        "{:?}",
        single.classification()
    );
    let (a, b) = (amplitude(&coupled, "y1g"), amplitude(&single, "y1g"));
    assert!(
        (a - b).abs() > 0.05 * b,
        "y1g amplitude coupled {a} vs uncoupled {b}"
    );
}

#[test]
fn paper_fig4_both_models_are_chaotic_with_different_amplitudes() {
    let (coupled, single) = (report("paper-fig4"), report("paper-fig4-uncoupled"));
    for r in [&coupled, &single] {
        assert_eq!(
            r.classification(),
            Classification::Chaotic,
            "{}",
            r.coefficients.model.describe()
        );
        let (lambda, error) = r.lyapunov_per_period().expect("λ computed");
        assert!(
            lambda > 3.0 * error && lambda > 0.0,
            "λ = {lambda} ± {error}"
        );
        assert_eq!(r.contact()[0].regime, ContactRegime::DoubleSidedImpact);
    }
    let (a, b) = (amplitude(&coupled, "y1g"), amplitude(&single, "y1g"));
    assert!(
        (a - b).abs() > 0.05 * b,
        "y1g amplitude coupled {a} vs uncoupled {b}"
    );
    // Chaos is far larger than the periodic response (the paper: "the amplitude increases").
    assert!(b > 100.0 * amplitude(&report("paper-fig3-uncoupled"), "y1g"));
}

#[test]
fn idle_rattle_has_pair_two_in_double_sided_impacts_and_pair_one_in_contact() {
    let r = report("idle-rattle");
    assert_eq!(r.contact()[0].regime, ContactRegime::NoImpact);
    assert_eq!(r.contact()[1].regime, ContactRegime::DoubleSidedImpact);
}

fn spec(from: f64, to: f64, steps: usize, direction: Direction) -> SweepSpec {
    SweepSpec {
        key: Key::named("speed").expect("the speed key"),
        from,
        to,
        steps,
        direction,
        start: Start::Continuation,
    }
}

#[test]
fn jump_phenomenon_up_and_down_sweeps_differ() {
    let points = sweep(
        &preset("jump-phenomenon").expect("preset"),
        &spec(0.6, 1.3, 71, Direction::Both),
        &Quiet,
    )
    .expect("sweeps");
    let at = |downward: bool, value: f64| {
        points
            .iter()
            .find(|p| p.downward == downward && (p.value - value).abs() < 1e-9)
            .expect("value")
            .dte_rms
    };
    let (up, down) = (at(false, 0.65), at(true, 0.65));
    assert!(
        down > 3.0 * up,
        "at Ω = 0.65 the down sweep ({down}) should stay on the large branch (up: {up})"
    );
}

#[test]
fn period_doubling_cascade_goes_one_two_four_chaos() {
    let scenario = preset("period-doubling").expect("preset");
    let points = sweep(&scenario, &spec(0.56, 0.70, 29, Direction::Up), &Quiet).expect("sweeps");
    let periods: Vec<Option<usize>> = points
        .iter()
        .map(|p| {
            let section: Vec<Vec<f64>> = p.poincare.iter().map(|v| vec![*v]).collect();
            let spread = p.poincare.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            detect_period(&section, 16, 1e-4 * spread.max(1.0))
        })
        .collect();
    let first = |n: Option<usize>| periods.iter().position(|p| *p == n);
    let (one, two, four, chaos) = (first(Some(1)), first(Some(2)), first(Some(4)), first(None));
    assert!(
        one.is_some() && two.is_some() && four.is_some() && chaos.is_some(),
        "periods {periods:?}"
    );
    assert!(
        one < two && two < four && four < chaos,
        "order of the cascade: {periods:?}"
    );
}

#[test]
fn linear_resonance_peaks_sit_at_the_natural_frequencies() {
    let scenario = preset("linear-resonance")
        .expect("preset")
        .with_assignments(&["transient_periods=3000"])
        .expect("valid");
    let model = geardyn::model::build(&geardyn::model::Coefficients::new(&scenario.params));
    let modes: Vec<f64> = model.modes().iter().map(|m| m.frequency).collect();
    let points = sweep(
        &scenario,
        &SweepSpec {
            start: Start::Equilibrium,
            ..spec(0.70, 0.90, 41, Direction::Up)
        },
        &Quiet,
    )
    .expect("sweeps");
    let peak = points
        .iter()
        .max_by(|a, b| a.dte_rms.total_cmp(&b.dte_rms))
        .expect("points");
    assert!(
        (peak.value - modes[1]).abs() <= 0.005 + 1e-9,
        "peak at {} vs mode {}",
        peak.value,
        modes[1]
    );
}
