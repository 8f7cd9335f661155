//! The record window's tally (docs/model.md §8), written once over the number type: what every
//! step of the record adds up, for one member (`f64`) or for one member per SIMD lane
//! ([`crate::solver::lanes::Lanes`]), each lane exactly as the `f64` tally of its member.

use crate::analysis::{ContactCounter, RunningStats};
use crate::solver::lanes::Real;

/// What the record window adds up, step by step: each state component's range (the spread the
/// period's tolerance scales with), the statistics of δ1 (the dynamic transmission error) and,
/// per mesh, the steps in drive-side (δ_i > b_i) and back-side (δ_i < −b_i) contact, the others
/// separated, as [`crate::analysis::ContactState::of`] tells them.
#[derive(Debug, Clone, Copy)]
pub struct Tally<R, const N: usize, const NM: usize> {
    low: [R; N],
    high: [R; N],
    dte: RunningStats<R>,
    drive: [R; NM],
    back: [R; NM],
}

impl<R: Real, const N: usize, const NM: usize> Default for Tally<R, N, NM> {
    fn default() -> Self {
        Self {
            low: [R::splat(f64::INFINITY); N],
            high: [R::splat(f64::NEG_INFINITY); N],
            dte: RunningStats::default(),
            drive: [R::splat(0.0); NM],
            back: [R::splat(0.0); NM],
        }
    }
}

impl<R: Real, const N: usize, const NM: usize> Tally<R, N, NM> {
    /// Adds one step: the state `y`, each mesh's deflection δ_i and half backlash b_i.
    #[inline(always)]
    pub fn push(&mut self, y: &[R; N], deflections: &[R; NM], backlash: &[R; NM]) {
        // Two loops of one operation each: one loop of both was vectorised across the
        // state's components instead of across the lanes (gathers and scatters, a tallied
        // AVX-512 step 4 × a plain one), as `Real::rk4_combine` says.
        for c in 0..N {
            self.low[c] = self.low[c].min(y[c]);
        }
        for c in 0..N {
            self.high[c] = self.high[c].max(y[c]);
        }
        self.dte.push(deflections[0]);
        for i in 0..NM {
            let (d, b) = (deflections[i], backlash[i]);
            self.drive[i] += d.one_if_greater(b);
            self.back[i] += (-b).one_if_greater(d);
        }
    }

    /// What member `k` (lane `k`; 0 for `f64`) has seen.
    #[must_use]
    pub fn member(&self, k: usize) -> Record {
        let steps = self.dte.count();
        Record {
            dte: self.dte.lane(k),
            contact: (0..NM)
                .map(|i| {
                    let (drive, back) = (self.drive[i].lane(k) as u64, self.back[i].lane(k) as u64);
                    ContactCounter::from_counts(drive, steps - drive - back, back)
                })
                .collect(),
            spread: (0..N)
                .map(|c| self.high[c].lane(k) - self.low[c].lane(k))
                .fold(0.0, f64::max),
        }
    }
}

/// One member's record window, as its [`Tally`] found it.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// δ1 over the window (dimensionless).
    pub dte: RunningStats,
    /// Contact states of each mesh.
    pub contact: Vec<ContactCounter>,
    /// The largest peak-to-peak motion of any state component (0 for an empty window).
    pub spread: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::ContactState;
    use crate::solver::lanes::Lanes;

    /// A lane's tally is the `f64` tally of the same steps: counts, statistics and spread.
    #[test]
    fn each_lane_tallies_what_its_member_would_alone() {
        let steps: Vec<([f64; 2], [f64; 2])> = (0..200)
            .map(|n| {
                let t = n as f64 * 0.1;
                (
                    [t.sin(), 2.0 * t.cos()],
                    [1.5 * t.sin(), 0.3 * (3.0 * t).cos()],
                )
            })
            .collect();
        let backlash = [1.0, 0.2];
        let mut lanes = Tally::<Lanes<3>, 2, 2>::default();
        let mut alone: [Tally<f64, 2, 2>; 3] = [Tally::default(); 3];
        for (y, d) in &steps {
            for (k, tally) in alone.iter_mut().enumerate() {
                let scale = 1.0 + k as f64;
                tally.push(&y.map(|v| v * scale), &d.map(|v| v * scale), &backlash);
            }
            let spread = |v: f64| Lanes::from_fn(|k| v * (1.0 + k as f64));
            lanes.push(&y.map(spread), &d.map(spread), &backlash.map(Lanes::splat));
        }
        for (k, tally) in alone.iter().enumerate() {
            assert_eq!(lanes.member(k), tally.member(0), "lane {k}");
        }
        // The counts are ContactState's.
        let mut counter = ContactCounter::default();
        for (_, d) in &steps {
            counter.push(ContactState::of(d[0], backlash[0]));
        }
        assert_eq!(alone[0].member(0).contact[0], counter);
    }

    #[test]
    fn an_empty_window_has_no_spread_and_no_contact() {
        let record = Tally::<f64, 4, 2>::default().member(0);
        assert_eq!(record.spread, 0.0);
        assert_eq!(record.dte.count(), 0);
        assert!(
            record
                .contact
                .iter()
                .all(|c| *c == ContactCounter::default())
        );
    }
}
