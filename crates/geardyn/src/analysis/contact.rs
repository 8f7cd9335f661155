//! Contact state of a mesh and the impact regime of a response (Kahraman & Singh's
//! classification of gear-pair responses: no impact, single-sided, double-sided impact).

use serde::Serialize;

/// Where a mesh is at an instant: δ > b drive-side contact, |δ| ≤ b separated, δ < −b back side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactState {
    /// δ > b: the drive flanks are in contact.
    Drive,
    /// |δ| ≤ b: the teeth float inside the backlash.
    Separated,
    /// δ < −b: the back flanks are in contact.
    Back,
}

impl ContactState {
    /// State of deflection `delta` for half backlash `b`.
    #[inline]
    #[must_use]
    pub fn of(delta: f64, b: f64) -> Self {
        if delta > b {
            Self::Drive
        } else if delta < -b {
            Self::Back
        } else {
            Self::Separated
        }
    }
}

/// The impact regime of a mesh over a recorded window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactRegime {
    /// Always in contact on one flank: no impacts.
    NoImpact,
    /// Never in contact: the teeth float inside the backlash (an unloaded idle mesh).
    NoContact,
    /// Separates and re-engages on the same flank.
    SingleSidedImpact,
    /// Strikes both flanks (rattle).
    DoubleSidedImpact,
}

impl ContactRegime {
    /// Human-readable name.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::NoImpact => "no impact",
            Self::NoContact => "no contact",
            Self::SingleSidedImpact => "single-sided impact",
            Self::DoubleSidedImpact => "double-sided impact",
        }
    }

    /// Every regime.
    pub const ALL: [Self; 4] = [
        Self::NoImpact,
        Self::NoContact,
        Self::SingleSidedImpact,
        Self::DoubleSidedImpact,
    ];

    /// The regime whose [`Self::label`] is `label`.
    #[must_use]
    pub fn from_label(label: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.label() == label)
    }
}

/// Fractions of time in each contact state of one mesh.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactCounter {
    counts: [u64; 3],
}

/// Summary of a [`ContactCounter`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactSummary {
    /// Fraction of samples with drive-side contact.
    pub drive: f64,
    /// Fraction of samples separated.
    pub separated: f64,
    /// Fraction of samples with back-side contact.
    pub back: f64,
    /// The impact regime.
    pub regime: ContactRegime,
}

impl ContactCounter {
    /// The counter of `drive`, `separated` and `back` samples.
    #[must_use]
    pub fn from_counts(drive: u64, separated: u64, back: u64) -> Self {
        Self {
            counts: [drive, separated, back],
        }
    }

    /// Counts one sample.
    #[inline]
    pub fn push(&mut self, state: ContactState) {
        self.counts[state as usize] += 1;
    }

    /// Fractions and regime.
    #[must_use]
    pub fn summary(&self) -> ContactSummary {
        let total = self.counts.iter().sum::<u64>().max(1) as f64;
        let [drive, separated, back] = self.counts.map(|c| c as f64 / total);
        let regime = match (self.counts[0] > 0, self.counts[1] > 0, self.counts[2] > 0) {
            (true, _, true) => ContactRegime::DoubleSidedImpact,
            (false, true, false) => ContactRegime::NoContact,
            (_, true, _) => ContactRegime::SingleSidedImpact,
            _ => ContactRegime::NoImpact,
        };
        ContactSummary {
            drive,
            separated,
            back,
            regime,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn regime(deltas: &[f64]) -> ContactRegime {
        let mut c = ContactCounter::default();
        deltas
            .iter()
            .for_each(|d| c.push(ContactState::of(*d, 1.0)));
        c.summary().regime
    }

    #[test]
    fn regimes_follow_the_states_visited() {
        assert_eq!(regime(&[2.0, 3.0]), ContactRegime::NoImpact);
        assert_eq!(regime(&[-2.0, -3.0]), ContactRegime::NoImpact);
        assert_eq!(regime(&[0.5, -0.5]), ContactRegime::NoContact);
        assert_eq!(regime(&[2.0, 0.5]), ContactRegime::SingleSidedImpact);
        assert_eq!(regime(&[-2.0, 0.0]), ContactRegime::SingleSidedImpact);
        assert_eq!(regime(&[2.0, 0.0, -2.0]), ContactRegime::DoubleSidedImpact);
    }

    #[test]
    fn fractions_add_to_one() {
        let mut c = ContactCounter::default();
        for d in [2.0, 2.0, 0.0, -2.0] {
            c.push(ContactState::of(d, 1.0));
        }
        let s = c.summary();
        assert_eq!((s.drive, s.separated, s.back), (0.5, 0.25, 0.25));
    }
}
