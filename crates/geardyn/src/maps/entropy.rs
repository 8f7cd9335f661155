//! How unpredictable a basin picture's final state is: the basin entropy S_b and the boundary
//! basin entropy S_bb of Daza, Wagemakers, Georgeot, Guéry-Odelin and Sanjuán, "Basin entropy:
//! a new tool to analyze uncertainty in dynamical systems", Sci. Rep. 6, 31416 (2016)
//! (docs/model.md §11, (B1)).
//!
//! The picture is covered with boxes of `box_cells` × `box_cells` cells (ε, in cells of the
//! grid); box i, with the share p_ij of its cells on each final state j (each attractor,
//! diverged, unsettled), has the Gibbs entropy S_i = Σ_j p_ij ln(1/p_ij). S_b is the mean of
//! S_i over the N boxes, S_bb its mean over the N_b boxes with S_i > 0 (those a boundary runs
//! through); S_bb > ln 2 is a sufficient condition for a fractal boundary. Only whole boxes
//! count (a picture's edge rows and columns past the last whole box are left out, as are cells
//! not computed).

use serde::Serialize;

use super::{Grid, Label};

/// The box side ε, in cells, of Daza et al.'s examples.
pub const DEFAULT_BOX_CELLS: usize = 5;

/// A basin picture's entropies (B1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BasinEntropy {
    /// Box side ε, cells.
    pub box_cells: usize,
    /// Boxes N (whole, with a computed cell).
    pub boxes: usize,
    /// Boxes N_b a boundary runs through (S_i > 0).
    pub boundary_boxes: usize,
    /// S_b = Σ S_i / N, nats.
    pub basin_entropy: f64,
    /// S_bb = Σ S_i / N_b, nats (0 without a boundary).
    pub boundary_basin_entropy: f64,
    /// S_bb > ln 2: the boundary is fractal (a sufficient condition, not a necessary one).
    pub fractal_boundary: bool,
}

impl BasinEntropy {
    /// "basin entropy S_b = 0.123, S_bb = 0.456 (boxes of 5 × 5 cells)", with "; the boundary
    /// is fractal (S_bb > ln 2)" where it is: the words of the command line and the window.
    #[must_use]
    pub fn words(&self) -> String {
        format!(
            "basin entropy S_b = {:.3}, S_bb = {:.3} (boxes of {} × {} cells){}",
            self.basin_entropy,
            self.boundary_basin_entropy,
            self.box_cells,
            self.box_cells,
            if self.fractal_boundary {
                "; the boundary is fractal (S_bb > ln 2)"
            } else {
                ""
            }
        )
    }
}

/// The entropies of the picture `labels` on `grid` with boxes of `box_cells` cells a side;
/// `None` when no whole box fits (or `box_cells` is 0).
#[must_use]
pub fn basin_entropy(
    grid: &Grid,
    labels: &[Option<Label>],
    box_cells: usize,
) -> Option<BasinEntropy> {
    let (nx, ny) = (grid.x.steps, grid.y.steps);
    if box_cells == 0 || box_cells > nx || box_cells > ny {
        return None;
    }
    let (mut boxes, mut boundary_boxes, mut total) = (0, 0, 0.0);
    for by in 0..ny / box_cells {
        for bx in 0..nx / box_cells {
            let cells = (0..box_cells).flat_map(|j| {
                (0..box_cells).map(move |i| (by * box_cells + j) * nx + bx * box_cells + i)
            });
            let Some(entropy) = gibbs(cells.filter_map(|index| labels[index])) else {
                continue;
            };
            boxes += 1;
            if entropy > 0.0 {
                boundary_boxes += 1;
                total += entropy;
            }
        }
    }
    let mean = |n: usize| if n == 0 { 0.0 } else { total / n as f64 };
    let boundary_basin_entropy = mean(boundary_boxes);
    Some(BasinEntropy {
        box_cells,
        boxes,
        boundary_boxes,
        basin_entropy: mean(boxes),
        boundary_basin_entropy,
        fractal_boundary: boundary_basin_entropy > std::f64::consts::LN_2,
    })
}

/// S = Σ_j p_j ln(1/p_j) of the labels' shares; `None` for no labels.
fn gibbs(labels: impl Iterator<Item = Label>) -> Option<f64> {
    let mut counts: Vec<(Label, usize)> = Vec::new();
    for label in labels {
        match counts.iter_mut().find(|(l, _)| *l == label) {
            Some((_, n)) => *n += 1,
            None => counts.push((label, 1)),
        }
    }
    let total: usize = counts.iter().map(|(_, n)| n).sum();
    (total > 0).then(|| {
        counts
            .iter()
            .map(|&(_, n)| {
                let p = n as f64 / total as f64;
                -p * p.ln()
            })
            .sum::<f64>()
            .max(0.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::Axis;

    fn grid(nx: usize, ny: usize) -> Grid {
        let axis = |name: &str, steps| Axis {
            name: crate::scenario::PlaneAxis::named(name).expect("key"),
            from: 0.0,
            to: 1.0,
            steps,
        };
        Grid::new(axis("speed", nx), axis("backlash", ny)).expect("grid")
    }

    /// Two basins split by the straight line x = 2 cells into every box column's first box
    /// column: each box on it holds shares 2/5 and 3/5, so S_b = H(0.4)/(columns of boxes) and
    /// S_bb = H(0.4) = 0.4 ln 2.5 + 0.6 ln(5/3); a split on a box edge gives S_b = 0.
    #[test]
    fn a_straight_boundary_has_the_entropy_of_its_boxes_shares() {
        let g = grid(40, 30);
        for (split, expected) in [(2, 0.4_f64), (5, 0.0)] {
            let labels: Vec<Option<Label>> = (0..g.len())
                .map(|k| {
                    let (i, _) = g.position(k);
                    Some(Label::Attractor(if i < split { 1 } else { 2 }))
                })
                .collect();
            let e = basin_entropy(&g, &labels, 5).expect("boxes");
            let h = if expected == 0.0 {
                0.0
            } else {
                -(expected * expected.ln() + (1.0 - expected) * (1.0 - expected).ln())
            };
            assert_eq!(e.boxes, 8 * 6);
            assert!((e.basin_entropy - h / 8.0).abs() < 1e-15, "{e:?}");
            assert!((e.boundary_basin_entropy - h).abs() < 1e-15, "{e:?}");
            assert_eq!(e.boundary_boxes, if h > 0.0 { 6 } else { 0 });
            assert!(!e.fractal_boundary);
        }
    }

    /// Random labels of two attractors: every box a boundary box, S_b → ln 2 (here within
    /// 1 %: the plug-in estimate's bias −1/(2n) is 0.18 % at n = 400 cells a box), and the
    /// boundary "fractal" (S_bb > ln 2 does not hold exactly at ln 2, but three attractors
    /// give ln 3 > ln 2).
    #[test]
    fn random_labels_have_the_entropy_of_a_coin() {
        let g = grid(400, 400);
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = |n: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n) as usize + 1
        };
        let two: Vec<Option<Label>> = (0..g.len())
            .map(|_| Some(Label::Attractor(next(2))))
            .collect();
        let e = basin_entropy(&g, &two, 20).expect("boxes");
        assert_eq!(e.boundary_boxes, e.boxes);
        assert!(
            (e.basin_entropy / std::f64::consts::LN_2 - 1.0).abs() < 0.01,
            "{e:?}"
        );
        let three: Vec<Option<Label>> = (0..g.len())
            .map(|_| Some(Label::Attractor(next(3))))
            .collect();
        let e = basin_entropy(&g, &three, 20).expect("boxes");
        assert!((e.basin_entropy / 3f64.ln() - 1.0).abs() < 0.01, "{e:?}");
        assert!(e.fractal_boundary);
    }

    /// Cells not computed are left out; no whole box, no entropy.
    #[test]
    fn cells_not_computed_and_pictures_smaller_than_a_box_are_left_out() {
        let g = grid(10, 10);
        let mut labels = vec![Some(Label::Attractor(1)); g.len()];
        labels[0] = None;
        labels[1] = Some(Label::Diverged);
        let e = basin_entropy(&g, &labels, 5).expect("boxes");
        assert_eq!((e.boxes, e.boundary_boxes), (4, 1));
        let p = 1.0_f64 / 24.0;
        let h = -(p * p.ln() + (1.0 - p) * (1.0 - p).ln());
        assert!((e.boundary_basin_entropy - h).abs() < 1e-15);
        assert!(basin_entropy(&grid(4, 10), &labels[..40], 5).is_none());
        assert!(basin_entropy(&g, &vec![None; g.len()], 5).is_some_and(|e| e.boxes == 0));
    }
}
