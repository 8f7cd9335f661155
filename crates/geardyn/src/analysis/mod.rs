//! Analyses of trajectories and systems, each a pure function (or a one-pass accumulator):
//! spectra, Poincaré sections and periods, Lyapunov exponents, contact regimes, classification,
//! running statistics and per-pixel decimation for plots.

pub mod classify;
pub mod contact;
pub mod decimate;
pub mod lyapunov;
pub mod poincare;
pub mod spectrum;
pub mod stats;

pub use classify::{ChaosCriterion, Classification, classify};
pub use contact::{ContactCounter, ContactRegime, ContactState, ContactSummary};
pub use lyapunov::{LyapunovEstimate, LyapunovSettings, largest_lyapunov};
pub use poincare::{Strobe, detect_period};
pub use spectrum::{Peak, ROUND_OFF_FLOOR, Spectrum, Window, amplitude_spectrum, record_spectrum};
pub use stats::RunningStats;
