//! Classification of a response: periodic (period n), quasi-periodic, chaotic, aperiodic (λ not
//! computed) or diverged.

use serde::Serialize;

/// The kind of a steady response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Classification {
    /// The Poincaré points repeat every `period` strobes.
    Periodic {
        /// n of period-n.
        period: usize,
    },
    /// Not periodic within the window, λ not positive beyond its error.
    QuasiPeriodic,
    /// Not periodic within the window, and λ was not computed (`lyapunov_periods = 0`):
    /// quasi-periodic or chaotic, the run cannot tell.
    Aperiodic,
    /// λ > 0 beyond its error.
    Chaotic,
    /// The integration left the bound or produced non-finite values.
    Diverged,
}

impl Classification {
    /// The name used in summaries: `periodic`, `quasi-periodic`, `chaotic`, `diverged`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Periodic { .. } => "periodic",
            Self::QuasiPeriodic => "quasi-periodic",
            Self::Aperiodic => "aperiodic",
            Self::Chaotic => "chaotic",
            Self::Diverged => "diverged",
        }
    }

    /// A label such as "period-2" or "chaotic".
    #[must_use]
    pub fn label(self) -> String {
        match self {
            Self::Periodic { period } => format!("period-{period}"),
            other => other.name().to_string(),
        }
    }

    /// The classification whose [`Self::label`] is `label`.
    #[must_use]
    pub fn from_label(label: &str) -> Option<Self> {
        match label {
            "quasi-periodic" => Some(Self::QuasiPeriodic),
            "aperiodic" => Some(Self::Aperiodic),
            "chaotic" => Some(Self::Chaotic),
            "diverged" => Some(Self::Diverged),
            other => other
                .strip_prefix("period-")
                .and_then(|n| n.parse().ok())
                .filter(|&period| period > 0)
                .map(|period| Self::Periodic { period }),
        }
    }

    /// The period n, for a periodic response.
    #[must_use]
    pub fn period(self) -> Option<usize> {
        match self {
            Self::Periodic { period } => Some(period),
            _ => None,
        }
    }
}

/// Thresholds of [`classify`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChaosCriterion {
    /// λ must exceed this many standard errors.
    pub sigmas: f64,
    /// and this much per strobe period (guards against the slowly decaying log(t)/t bias of
    /// neutral directions, such as an idle gear floating in its backlash).
    pub min_exponent_per_period: f64,
}

impl Default for ChaosCriterion {
    fn default() -> Self {
        Self {
            sigmas: 3.0,
            min_exponent_per_period: 0.01,
        }
    }
}

/// Classifies a response from its detected period and its largest Lyapunov exponent per strobe
/// period with error (if computed).
#[must_use]
pub fn classify(
    period: Option<usize>,
    lyapunov_per_period: Option<(f64, f64)>,
    criterion: &ChaosCriterion,
) -> Classification {
    if let Some(period) = period {
        return Classification::Periodic { period };
    }
    match lyapunov_per_period {
        None => Classification::Aperiodic,
        Some((lambda, error))
            if lambda > criterion.sigmas * error && lambda > criterion.min_exponent_per_period =>
        {
            Classification::Chaotic
        }
        _ => Classification::QuasiPeriodic,
    }
}
