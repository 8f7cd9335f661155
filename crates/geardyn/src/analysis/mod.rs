//! Analyses of trajectories and systems, each a pure function (or a one-pass accumulator):
//! spectra, Poincaré sections and periods, Lyapunov exponents, contact regimes, classification,
//! running statistics and per-pixel decimation for plots.

pub(crate) mod classify;
pub(crate) mod contact;
pub(crate) mod decimate;
pub(crate) mod exponents;
pub(crate) mod lyapunov;
pub(crate) mod poincare;
pub(crate) mod spectrum;
pub(crate) mod stats;
pub(crate) mod zero_one;

pub use decimate::{Decimated, Envelope, per_column, simplify_polyline};

pub use classify::{ChaosCriterion, Classification, classify};
pub use contact::{ContactCounter, ContactRegime, ContactState, ContactSummary};
pub use exponents::{
    LyapunovSpectrum, Orthonormaliser, kaplan_yorke, lyapunov_spectrum, spectrum_along,
};
pub use lyapunov::{LyapunovEstimate, LyapunovSettings, largest_lyapunov};
pub use poincare::{Strobe, detect_period};
pub use spectrum::{Peak, ROUND_OFF_FLOOR, Spectrum, Window, amplitude_spectrum, record_spectrum};
pub use stats::RunningStats;
pub use zero_one::{ZeroOne, zero_one_test};
