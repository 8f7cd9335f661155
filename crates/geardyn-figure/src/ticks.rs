//! Tick marks and their labels, the same in the window and in a figure: nested levels of 1, 2
//! or 5 × 10^k, at least [`MIN_TICK_LABELS`] labelled where the axis has room, and labels
//! that share their decimals ("4.98, 5.00, 5.02").

/// Fewest labelled ticks an axis gets where its length allows.
pub const MIN_TICK_LABELS: i64 = 3;

/// A tick: its value, and the step of the coarsest level it lies on (a mark at 10 of a chain
/// 1, 5, 10 has step 10; at 5, step 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mark {
    /// Where it is, in the axis's unit.
    pub value: f64,
    /// The step of its level.
    pub step: f64,
}

/// How many multiples of `step` lie in `[low, high]`.
#[must_use]
pub fn marks_in(low: f64, high: f64, step: f64) -> f64 {
    (high / step).floor() - (low / step).ceil() + 1.0
}

/// Marks on nested levels of 1, 2 or 5 × 10^k over `[low, high]`: each level is 2 or 5 times
/// the one below and within a decade the intermediate step is 5 (1, 5, 10, 50), or 2 (1, 2,
/// 10, 20) where that gives the axis [`MIN_TICK_LABELS`]. Coarser marks land on finer ones and
/// never crowd them (a mixed 1–2–5 would put 0.6 next to 0.5); a range such as ±90 µm gets
/// marks every 50, a ripple on a large mean (5 µm ± 0.03) three, not one.
///
/// `lines` is the finest step wanted (the closest lines); where that leaves fewer than three
/// marks, the chain starts from the coarsest 1–2–5 step with three, no finer than `labels`
/// (the closest labels may be). Empty for an empty range or more than 2000 marks.
#[must_use]
pub fn nested(low: f64, high: f64, lines: f64, labels: f64) -> Vec<Mark> {
    if !(high > low) || !lines.is_finite() || !(lines > 0.0) {
        return Vec::new();
    }
    let count = |step: f64| marks_in(low, high, step);
    let mut chain = Chain::from(lines, None);
    if count(chain.step()) < MIN_TICK_LABELS as f64
        && let Some(three) = Chain::largest_with(&count, high - low, labels)
    {
        chain = Chain::from(three.step(), three.twos);
    }
    let finest = chain.step();
    // Each level's step in units of the finest one.
    let mut ratios = vec![1_i64];
    while ratios.len() < 5 {
        chain.up();
        ratios.push((chain.step() / finest).round() as i64);
    }
    let first = (low / finest).ceil() as i64;
    let last = (high / finest).floor() as i64;
    if last - first > 2000 {
        return Vec::new();
    }
    (first..=last)
        .map(|k| {
            let ratio = ratios
                .iter()
                .rev()
                .find(|r| k % **r == 0)
                .copied()
                .unwrap_or(1);
            Mark {
                value: k as f64 * finest,
                step: ratio as f64 * finest,
            }
        })
        .collect()
}

/// The decimals of a label on a level of step `step` of an axis over `[low, high]`: as many
/// as the step needs (0.5 ms steps read 12992.5), and no fewer than the finest step with
/// three labels in the range needs, so that the labels of one axis share their decimals.
#[must_use]
pub fn decimals(step: f64, low: f64, high: f64) -> usize {
    let needed = |step: f64| (-step.log10().floor()).clamp(0.0, 12.0) as usize;
    let count = |step: f64| marks_in(low, high, step);
    let shared = if high > low && (high - low).is_finite() {
        Chain::largest_with(&count, high - low, 0.0).map_or(0, |c| needed(c.step()))
    } else {
        0
    };
    needed(step).max(shared)
}

/// A tick label: `mark` with its [`decimals`] on an axis over `[low, high]`.
#[must_use]
pub fn label(mark: Mark, low: f64, high: f64) -> String {
    let decimals = decimals(mark.step, low, high);
    format!("{:.decimals$}", mark.value)
}

/// A step of the nested chain: mantissa × 10^exponent, the mantissa 1, 2 or 5; from a 2 the
/// chain goes on to 10, from a 5 to 10, from a 1 to 5 unless `twos` asks for 2 in that decade.
#[derive(Debug, Clone, Copy)]
struct Chain {
    mantissa: u8,
    exponent: i32,
    /// The decade whose intermediate step is 2 (else 5).
    twos: Option<i32>,
}

impl Chain {
    fn step(self) -> f64 {
        f64::from(self.mantissa) * 10f64.powi(self.exponent)
    }

    /// The first step at or above `base` of the chain whose intermediate step is 2 in the
    /// decade `twos` (5 elsewhere).
    fn from(base: f64, twos: Option<i32>) -> Self {
        let mut chain = Self {
            mantissa: 1,
            exponent: base.log10().floor() as i32,
            twos,
        };
        while chain.step() < base * (1.0 - 1e-9) {
            chain.up();
        }
        chain
    }

    /// The coarsest 1–2–5 step with [`MIN_TICK_LABELS`] marks in view (`count` of a step),
    /// no finer than `finest` (the closest labels may be), as the start of a chain through it.
    fn largest_with(count: &impl Fn(f64) -> f64, span: f64, finest: f64) -> Option<Self> {
        let top = (span / 2.0).log10().floor() as i32;
        (top - 3..=top)
            .rev()
            .flat_map(|e| [5u8, 2, 1].map(|m| (m, e)))
            .map(|(mantissa, exponent)| Self {
                mantissa,
                exponent,
                twos: (mantissa == 2).then_some(exponent),
            })
            .find(|c| count(c.step()) >= MIN_TICK_LABELS as f64)
            .filter(|c| c.step() >= finest * (1.0 - 1e-9))
    }

    /// The next coarser step.
    fn up(&mut self) {
        match self.mantissa {
            1 if self.twos == Some(self.exponent) => self.mantissa = 2,
            1 => self.mantissa = 5,
            _ => {
                self.mantissa = 1;
                self.exponent += 1;
            }
        }
    }
}
