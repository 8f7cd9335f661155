//! How every output words a Lyapunov exponent: the window's status strip and map tooltips,
//! `geardyn run`'s line and the docs say the same.

use crate::analysis::{Classification, ContactRegime};
use crate::simulation::RunReport;

/// The unit of λ as every output words it: "per strobe period (8 mesh periods)".
#[must_use]
pub fn lyapunov_unit(strobe_meshes: u32) -> String {
    match strobe_meshes {
        1 => "per strobe period (1 mesh period)".to_string(),
        n => format!("per strobe period ({n} mesh periods)"),
    }
}

/// Largest count of decimals before an estimate goes over to a power of ten.
const MAX_DECIMALS: i32 = 4;

/// λ ± its standard error, the error to two significant digits and λ to the same decimal place
/// ("3.74 ± 0.13", "-0.0421 ± 0.0032"); an error below 10⁻³ puts both over a shared power of
/// ten ("(-2.3 ± 1.5)e-6"), so a small exponent never reads as zero; an error below 10⁻⁴ of λ
/// leaves λ to four significant digits and the error apart ("-2.690 ± 6.7e-11"). Without an
/// error (0): four significant digits.
#[must_use]
pub fn lyapunov_estimate(lambda: f64, error: f64) -> String {
    if !lambda.is_finite() || !error.is_finite() {
        return format!("{lambda} ± {error}");
    }
    let leading = |x: f64| x.abs().log10().floor() as i32;
    if error <= 0.0 {
        return if lambda == 0.0 {
            "0".to_string()
        } else {
            let decimals = (3 - leading(lambda)).clamp(0, MAX_DECIMALS) as usize;
            format!("{lambda:.decimals$}")
        };
    }
    let decimals = 1 - leading(error);
    if decimals <= MAX_DECIMALS {
        let decimals = decimals.max(0) as usize;
        return format!("{lambda:.decimals$} ± {error:.decimals$}");
    }
    if error < 1e-4 * lambda.abs() {
        // Far below λ's fourth digit: λ to four digits, the error apart.
        return format!("{} ± {error:.1e}", lyapunov_estimate(lambda, 0.0));
    }
    let exponent = leading(lambda.abs().max(error));
    let scale = 10f64.powi(exponent);
    let decimals = (1 - leading(error / scale)).max(0) as usize;
    format!(
        "({:.decimals$} ± {:.decimals$})e{exponent}",
        lambda / scale,
        error / scale
    )
}

/// The mesh (1-based) that never touches, if one does: its gear floats in the backlash and
/// the orbit has a neutral direction (docs/model.md, "Neutral directions"). `contact` has an entry per mesh, `None` where a mesh is not known (an uncoupled map cell).
#[must_use]
pub fn floating_mesh(
    contact: impl IntoIterator<Item = impl Into<Option<ContactRegime>>>,
) -> Option<usize> {
    contact
        .into_iter()
        .position(|r| r.into() == Some(ContactRegime::NoContact))
        .map(|i| i + 1)
}

/// "λ = 3.74 ± 0.13 per strobe period (8 mesh periods)"; when a mesh floats (`floating`,
/// from [`floating_mesh`]) and the estimate is zero within three errors, it says why: the
/// exponent of the free gear's neutral direction is exactly zero.
#[must_use]
pub fn lyapunov_words(
    lambda: f64,
    error: f64,
    strobe_meshes: u32,
    floating: Option<usize>,
) -> String {
    let mut words = format!(
        "λ = {} {}",
        lyapunov_estimate(lambda, error),
        lyapunov_unit(strobe_meshes)
    );
    if let Some(mesh) = floating.filter(|_| lambda.abs() <= 3.0 * error + 1e-4) {
        words.push_str(&format!(
            ", zero: mesh {mesh} never touches, its gear floats in the backlash (a neutral direction)"
        ));
    }
    words
}

/// A run in one line, as `geardyn run` prints it and the Python package's `Run` shows itself:
/// "coupled (Lagrange), elastic supports: chaotic, λ = 3.74 ± 0.13 per strobe period (8 mesh
/// periods)".
#[must_use]
pub fn run_headline(report: &RunReport) -> String {
    let floating = floating_mesh(report.contact().iter().map(|c| c.regime));
    let lambda = report
        .lyapunov_per_period()
        .map(|(l, e)| {
            format!(
                ", {}",
                lyapunov_words(l, e, report.strobe_meshes(), floating)
            )
        })
        .unwrap_or_default();
    format!(
        "{}: {}{lambda}",
        report.coefficients.model.describe(),
        report.classification().label()
    )
}

/// A run's whole Lyapunov spectrum in one line, if it has one ([`spectrum_line`]).
#[must_use]
pub fn spectrum_words(report: &RunReport) -> Option<String> {
    super::SpectrumSummary::of(report).map(|s| spectrum_line(&s, report.strobe_meshes()))
}

/// A spectrum in one line, as `geardyn run` prints it and the window's status strip shows it:
/// "Lyapunov spectrum per strobe period (8 mesh periods): 3.83 ± 0.13, 2.47 ± 0.10, …; sum
/// -0.779565 (trace × T -0.779564); Kaplan–Yorke dimension 7.810".
#[must_use]
pub fn spectrum_line(s: &super::SpectrumSummary, strobe_meshes: u32) -> String {
    let exponents: Vec<String> = s
        .per_period
        .iter()
        .zip(&s.errors)
        .map(|(l, e)| lyapunov_estimate(*l, *e))
        .collect();
    format!(
        "Lyapunov spectrum {}: {}; sum {:.6} (trace × T {:.6}); Kaplan–Yorke dimension {:.3}",
        lyapunov_unit(strobe_meshes),
        exponents.join(", "),
        s.sum_per_period,
        s.trace_per_period,
        s.kaplan_yorke_dimension
    )
}

/// The 0–1 test in a phrase, as the window's status strip shows it and `geardyn run` notes a
/// disagreement: "0–1 test: K = 0.99 over 1200 mesh periods, chaotic", and where λ's
/// `classification` says otherwise ", where λ says period-1".
#[must_use]
pub fn zero_one_line(test: &super::ZeroOneSummary, classification: Classification) -> String {
    let mut line = format!(
        "0–1 test: K = {:.2} over {} mesh periods, {}",
        test.k, test.samples, test.verdict
    );
    if test.agrees_with_lambda == Some(false) {
        line.push_str(&format!(", where λ says {}", classification.label()));
    }
    line
}

/// Where the 0–1 test and λ disagree, its [`zero_one_line`] (the classification keeps λ).
#[must_use]
pub fn zero_one_disagreement(report: &RunReport) -> Option<String> {
    super::ZeroOneSummary::of(report)
        .filter(|test| test.agrees_with_lambda == Some(false))
        .map(|test| zero_one_line(&test, report.classification()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_error_has_two_significant_digits_and_lambda_its_decimal_place() {
        assert_eq!(lyapunov_estimate(3.7376, 0.1262), "3.74 ± 0.13");
        assert_eq!(lyapunov_estimate(-0.0421, 0.0032), "-0.0421 ± 0.0032");
        assert_eq!(lyapunov_estimate(341.2, 12.0), "341 ± 12");
        assert_eq!(lyapunov_estimate(0.5, 0.0), "0.5000");
    }

    #[test]
    fn a_small_exponent_goes_over_to_a_power_of_ten_and_never_reads_as_zero() {
        // paper-fig3 coupled: −2.3·10⁻⁶ ± 1.5·10⁻⁶ (the status strip used to say -0.0000).
        assert_eq!(
            lyapunov_estimate(-2.3074869978041736e-06, 1.53700114862925e-06),
            "(-2.3 ± 1.5)e-6"
        );
        assert_eq!(lyapunov_estimate(-4.0e-3, 2.0e-4), "(-4.00 ± 0.20)e-3");
        assert_eq!(
            lyapunov_estimate(-2.690375810617, 6.7e-11),
            "-2.690 ± 6.7e-11"
        );
    }

    /// The 0–1 test's phrase, and where λ says otherwise.
    #[test]
    fn the_zero_one_line_says_where_lambda_disagrees() {
        let test = crate::analysis::ZeroOne {
            k: 0.123,
            samples: 200,
        };
        let periodic = Classification::Periodic { period: 1 };
        let agreeing = super::super::ZeroOneSummary::new(test, periodic, true);
        assert_eq!(
            zero_one_line(&agreeing, periodic),
            "0–1 test: K = 0.12 over 200 mesh periods, regular"
        );
        let chaotic = Classification::Chaotic;
        let disagreeing = super::super::ZeroOneSummary::new(test, chaotic, true);
        assert_eq!(
            zero_one_line(&disagreeing, chaotic),
            "0–1 test: K = 0.12 over 200 mesh periods, regular, where λ says chaotic"
        );
        let unknown = super::super::ZeroOneSummary::new(test, Classification::Aperiodic, false);
        assert_eq!(unknown.agrees_with_lambda, None);
    }

    #[test]
    fn a_floating_mesh_is_said_in_words_only_where_lambda_is_zero() {
        let contact = [ContactRegime::NoImpact, ContactRegime::NoContact];
        let floating = floating_mesh(contact);
        assert_eq!(floating, Some(2));
        let zero = lyapunov_words(-2.3e-6, 1.5e-6, 8, floating);
        assert!(
            zero.ends_with(
                "mesh 2 never touches, its gear floats in the backlash (a neutral direction)"
            ),
            "{zero}"
        );
        assert!(
            zero.starts_with("λ = (-2.3 ± 1.5)e-6 per strobe period (8 mesh periods)"),
            "{zero}"
        );
        let chaotic = lyapunov_words(0.3241, 0.02, 1, floating);
        assert_eq!(
            chaotic,
            "λ = 0.324 ± 0.020 per strobe period (1 mesh period)"
        );
        assert_eq!(floating_mesh([ContactRegime::NoImpact]), None);
        assert_eq!(
            floating_mesh([None, Some(ContactRegime::NoContact)]),
            Some(2)
        );
    }
}
