//! Linearised natural frequencies and mode shapes (docs/model.md §3, (M9), "Linearised natural
//! frequencies"): b = 0, ε = 0, no damping, so `q'' = −D q` with `D = diag(s) + B·diag(κ)·G`.

use nalgebra::DMatrix;

use super::{GearTrain, Model};
use crate::with_model;

/// One linear mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Natural frequency over ω_n.
    pub frequency: f64,
    /// Mode shape over the coordinates, scaled to a largest entry of +1.
    pub shape: Vec<f64>,
}

impl<const N: usize, const NM: usize> GearTrain<N, NM> {
    /// The linear stiffness operator `D` (n × n, n = N/2).
    #[must_use]
    pub fn linear_operator(&self) -> DMatrix<f64> {
        let n = N / 2;
        DMatrix::from_fn(n, n, |j, k| {
            let meshes: f64 = (0..NM)
                .map(|i| self.force_map[j][i] * self.meshes[i].stiffness * self.gap_map[i][k])
                .sum();
            meshes + if j == k { self.support[j] } else { 0.0 }
        })
    }
}

/// Modes of `d` (eigenvalues λ = ω² with real part > 0), sorted by frequency.
#[must_use]
pub fn modes_of(d: &DMatrix<f64>) -> Vec<Mode> {
    let n = d.nrows();
    let mut modes: Vec<Mode> = d
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.re > 0.0 && l.im.abs() <= 1e-9 * l.re)
        .map(|l| {
            let shifted = d - DMatrix::identity(n, n) * l.re;
            let svd = shifted.svd(false, true);
            let smallest = svd.singular_values.argmin().0;
            let shape: Vec<f64> = svd
                .v_t
                .map_or_else(Vec::new, |v_t| v_t.row(smallest).iter().copied().collect());
            let largest = shape
                .iter()
                .copied()
                .fold(0.0_f64, |m, v| if v.abs() > m.abs() { v } else { m });
            Mode {
                frequency: l.re.sqrt(),
                shape: shape.iter().map(|v| v / largest).collect(),
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency.total_cmp(&b.frequency));
    modes
}

impl Model {
    /// Linearised natural frequencies (over ω_n) and mode shapes.
    #[must_use]
    pub fn modes(&self) -> Vec<Mode> {
        with_model!(self, sys => modes_of(&sys.linear_operator()))
    }
}
