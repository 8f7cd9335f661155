//! The spectrum of a run shows what the motion holds: a periodic response's lines lie at the
//! mesh orders and their combinations, each one bin wide (docs/model.md, spectrum).

use geardyn::analysis::{Classification, Window};
use geardyn::scenario::preset;
use geardyn::simulation::{Quiet, run};

/// paper-fig3, coupled and periodic: 100 recorded mesh periods are 12.5 common periods (8
/// mesh periods, pair 2 at order 7/8), so the transform takes the last 12 whole ones, with no
/// window. Every bin above round-off lies on a multiple of 1/8 order (the combinations
/// a·1 + b·7/8), and each line's neighbours are round-off: one bin wide. Over the whole
/// record, as before, pair 2's order 0.875 leaked into its neighbours.
#[test]
fn a_periodic_runs_spectrum_has_its_lines_at_the_mesh_orders_one_bin_wide() {
    let scenario = preset("paper-fig3")
        .expect("preset")
        .with_assignments(&["lyapunov_periods=0".to_string()])
        .expect("valid");
    let report = run(&scenario, &Quiet).expect("runs");
    assert!(matches!(
        report.classification(),
        Classification::Periodic { period: 1 }
    ));
    let spectrum = &report.spectrum;
    assert_eq!(spectrum.window, Window::Rectangular);
    let speed = report.coefficients.speed;
    let orders: Vec<f64> = spectrum.frequency.iter().map(|w| w / speed).collect();
    let bin = orders[1];
    assert!(
        (1.0 / 8.0 / bin - 12.0).abs() < 1e-9,
        "12 common periods: bin {bin} orders"
    );
    let largest = spectrum.amplitude[1..]
        .iter()
        .fold(0.0, |a: f64, b| a.max(*b));
    let lines: Vec<usize> = (1..spectrum.amplitude.len())
        .filter(|&k| spectrum.amplitude[k] > 1e-9 * largest)
        .collect();
    assert!(lines.len() >= 3, "{} lines", lines.len());
    for &k in &lines {
        let eighths = orders[k] * 8.0;
        assert!(
            (eighths - eighths.round()).abs() < 1e-9,
            "a line at order {}",
            orders[k]
        );
    }
    // Pair 2's mesh order and pair 1's are among them.
    for order in [0.875, 1.0] {
        let k = (order / bin).round() as usize;
        assert!(lines.contains(&k), "no line at order {order}");
    }
}
