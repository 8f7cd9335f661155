//! Lane-batched integration: [`LANES`] gear trains of one shape advanced in lock-step by the
//! grid's RK4, one train per SIMD lane. Members may differ in any parameter and in their
//! initial condition: each lane has its own coefficients, its own step size and its own
//! tabulated excitation, all on the same number of steps per excitation period, so the
//! strobes of every member fall on the same step index.
//!
//! The equations and the RK4 step are the scalar path's own ([`Equations`] over [`Lanes`],
//! [`crate::solver::rk4::step`]); lane arithmetic is f64's operation for operation, so each
//! member's trajectory is the scalar path's, number for number. The lanes skip the terms of
//! the model's structural zeros and add the terms of its ±1 ([`structure`]), which changes
//! no value (at most the sign of an exact zero). The backlash is branch-free
//! (x − clamp(x, −b, b)). The loop is compiled for AVX-512, AVX2 + FMA and baseline x86-64
//! and the best the CPU has is chosen at run time (pulp's [`Arch`]).

use pulp::Arch;

mod batch;
pub mod flops;
mod members;

pub use batch::{Batch, Settle, lock_step, settle_batch, with_trains};
pub use members::LaneBatch;

use crate::model::train::{Equations, MAX_COORDINATES};
use crate::model::{GearTrain, MeshForcing, Structure, structure};
use crate::solver::lanes::{Lanes, Real};
use crate::solver::rk4::{Node, StepSize, step};
use crate::solver::{PeriodicForcing, SolverError};

/// Members per batch: 8 f64 lanes fill one AVX-512 register (two AVX2 ones).
pub const LANES: usize = 8;

/// One number per lane.
pub type Lane = Lanes<LANES>;

/// One member of an ensemble: a train, its grid and where it starts.
#[derive(Debug, Clone)]
pub struct Member<const N: usize, const NM: usize> {
    /// The train.
    pub system: GearTrain<N, NM>,
    /// RK4 steps per excitation period (the grid of [`crate::solver::rk4::Rk4Grid`]).
    pub steps: usize,
    /// Its state at grid point `index`.
    pub state: [f64; N],
}

/// Why members cannot share a batch.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnsembleError {
    /// No members, or more than [`LANES`].
    #[error("a batch holds 1 to {LANES} members, not {0}")]
    Size(usize),
    /// A member whose coefficients are not its shape's [`structure`] (its zeros and ±1).
    #[error("member {0}'s coefficients are not of its model's structure")]
    Structure(usize),
    /// Members on different step grids.
    #[error("member {member} has {steps} steps per excitation period where member 0 has {first}")]
    Grid {
        /// The member.
        member: usize,
        /// Its steps.
        steps: usize,
        /// Member 0's.
        first: usize,
    },
}

/// A train's coefficients over the number type `R` with its shape's [`structure`]: for
/// [`LANES`] trains, one per lane (the kernel), or for one train counted ([`flops`]).
#[derive(Debug, Clone)]
struct StructuredTrain<R, const N: usize, const NM: usize> {
    support: [R; MAX_COORDINATES],
    force_map: [[R; NM]; MAX_COORDINATES],
    gap_map: [[R; MAX_COORDINATES]; NM],
    load: [R; MAX_COORDINATES],
    damping: [R; NM],
    backlash: [R; NM],
}

impl<R, const N: usize, const NM: usize> StructuredTrain<R, N, NM> {
    /// Each coefficient as `number` makes it of the coefficient's value in a train.
    fn new(number: impl Fn(&dyn Fn(&GearTrain<N, NM>) -> f64) -> R) -> Self {
        Self {
            support: std::array::from_fn(|j| number(&|s| s.support[j])),
            force_map: std::array::from_fn(|j| {
                std::array::from_fn(|i| number(&|s| s.force_map[j][i]))
            }),
            gap_map: std::array::from_fn(|i| std::array::from_fn(|j| number(&|s| s.gap_map[i][j]))),
            load: std::array::from_fn(|j| number(&|s| s.load[j])),
            damping: std::array::from_fn(|i| number(&|s| s.meshes[i].damping)),
            backlash: std::array::from_fn(|i| number(&|s| s.meshes[i].backlash)),
        }
    }
}

impl<R: Real, const N: usize, const NM: usize> Equations<N, NM> for StructuredTrain<R, N, NM> {
    type Real = R;
    const STRUCTURE: Structure = structure(N / 2, NM);

    #[inline(always)]
    fn support(&self, j: usize) -> R {
        self.support[j]
    }

    #[inline(always)]
    fn force_map(&self, j: usize, i: usize) -> R {
        self.force_map[j][i]
    }

    #[inline(always)]
    fn gap_map(&self, i: usize, j: usize) -> R {
        self.gap_map[i][j]
    }

    #[inline(always)]
    fn load(&self, j: usize) -> R {
        self.load[j]
    }

    #[inline(always)]
    fn damping(&self, i: usize) -> R {
        self.damping[i]
    }

    #[inline(always)]
    fn backlash(&self, i: usize) -> R {
        self.backlash[i]
    }
}

/// |y|₁, the magnitude the kernel bounds after every step.
#[inline(always)]
fn magnitude<R: Real, const N: usize>(y: &[R; N]) -> R {
    let mut sum = R::splat(0.0);
    for v in y {
        sum += v.abs();
    }
    sum
}

/// One step of the kernel: RK4 on the tabulated excitation at its three nodes.
#[inline(always)]
fn kernel_step<R: Real, const N: usize, const NM: usize>(
    train: &StructuredTrain<R, N, NM>,
    y: &mut [R; N],
    h: StepSize<R>,
    [start, middle, end]: [&[MeshForcing<R>; NM]; 3],
) {
    step(
        y,
        h,
        #[inline(always)]
        |node, x, dx| {
            let forcing = match node {
                Node::Start => start,
                Node::Middle => middle,
                Node::End => end,
            };
            train.derivative(x, forcing, dx);
        },
    );
}

/// The loop of [`Ensemble::advance`] as pulp runs it: inlined into a function compiled for
/// the chosen instruction set.
struct Advance<'a, const N: usize, const NM: usize, V> {
    ensemble: &'a mut Ensemble<N, NM>,
    count: u64,
    visit: &'a mut V,
}

impl<const N: usize, const NM: usize, V: FnMut(&Ensemble<N, NM>)> pulp::WithSimd
    for Advance<'_, N, NM, V>
{
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        self.ensemble.advance_here(self.count, self.visit);
    }
}

/// Up to [`LANES`] members advanced together on their step grids.
#[derive(Clone)]
pub struct Ensemble<const N: usize, const NM: usize> {
    train: StructuredTrain<Lane, N, NM>,
    /// Excitation of every lane at τ = j·h/2, j = 0 .. 2·steps (one period, wrapping).
    table: Vec<[MeshForcing<Lane>; NM]>,
    /// Every lane's step size (with its halves and sixths, computed once).
    h: StepSize<Lane>,
    state: [Lane; N],
    index: u64,
    bound: f64,
    members: usize,
    /// A diverged member's error and its last bounded state (its lane then runs on from
    /// rest, unread).
    diverged: [Option<(SolverError, [f64; N])>; LANES],
    /// How many members have diverged.
    stopped: usize,
    /// Table index of the current grid point.
    at: usize,
    arch: Arch,
}

impl<const N: usize, const NM: usize> Ensemble<N, NM> {
    /// A batch of `members` at grid point `index`, each diverging beyond |y|₁ = `bound`; the
    /// loop runs on the best instruction set the CPU has.
    ///
    /// # Errors
    /// No members, more than [`LANES`], or members on different step grids.
    pub fn new(members: &[Member<N, NM>], index: u64, bound: f64) -> Result<Self, EnsembleError> {
        Self::with_arch(members, index, bound, Arch::new())
    }

    /// [`Self::new`] on the instruction set `arch` (for comparing them).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn with_arch(
        members: &[Member<N, NM>],
        index: u64,
        bound: f64,
        arch: Arch,
    ) -> Result<Self, EnsembleError> {
        let Some(first) = members.first().filter(|_| members.len() <= LANES) else {
            return Err(EnsembleError::Size(members.len()));
        };
        if let Some((member, m)) = members
            .iter()
            .enumerate()
            .find(|(_, m)| m.steps != first.steps)
        {
            return Err(EnsembleError::Grid {
                member,
                steps: m.steps,
                first: first.steps,
            });
        }
        if let Some(member) = members
            .iter()
            .position(|m| !structure(N / 2, NM).admits(&m.system))
        {
            return Err(EnsembleError::Structure(member));
        }
        // Lanes past the members repeat member 0 (and are never read).
        let lane_member = |k: usize| &members[if k < members.len() { k } else { 0 }];
        let systems: [&GearTrain<N, NM>; LANES] = std::array::from_fn(|k| &lane_member(k).system);
        let steps = first.steps.max(1);
        // The grid of Rk4Grid: h = T / steps, the excitation at every half step.
        let steps_of = |s: &GearTrain<N, NM>| s.forcing_period() / steps as f64;
        let h = Lane::from_fn(|k| steps_of(systems[k]));
        let table = (0..2 * steps)
            .map(|j| {
                let at: [[MeshForcing; NM]; LANES] =
                    std::array::from_fn(|k| systems[k].forcing(j as f64 * 0.5 * h.lane(k)));
                std::array::from_fn(|i| MeshForcing {
                    stiffness: Lane::from_fn(|k| at[k][i].stiffness),
                    error: Lane::from_fn(|k| at[k][i].error),
                    error_rate: Lane::from_fn(|k| at[k][i].error_rate),
                })
            })
            .collect();
        Ok(Self {
            train: StructuredTrain::new(|f| Lane::from_fn(|k| f(systems[k]))),
            table,
            h: StepSize::new(h),
            state: std::array::from_fn(|c| Lane::from_fn(|k| lane_member(k).state[c])),
            index,
            bound,
            members: members.len(),
            diverged: std::array::from_fn(|_| None),
            stopped: 0,
            at: (2 * (index % steps as u64)) as usize,
            arch,
        })
    }

    /// Number of members.
    #[must_use]
    pub fn members(&self) -> usize {
        self.members
    }

    /// Current grid index (the same for every member).
    #[must_use]
    pub fn index(&self) -> u64 {
        self.index
    }

    /// Member `k`'s step size h (τ).
    #[must_use]
    pub fn step_size(&self, k: usize) -> f64 {
        self.h.h().lane(k)
    }

    /// Member `k`'s state (its last bounded one, if it diverged).
    #[must_use]
    pub fn state(&self, k: usize) -> [f64; N] {
        match &self.diverged[k] {
            Some((_, last)) => *last,
            None => std::array::from_fn(|c| self.state[c].lane(k)),
        }
    }

    /// Every lane's state now.
    #[must_use]
    pub fn lanes(&self) -> &[Lane; N] {
        &self.state
    }

    /// Every lane's excitation now.
    #[must_use]
    pub fn forcing(&self) -> &[MeshForcing<Lane>; NM] {
        &self.table[self.at]
    }

    /// Mesh `i`'s deflection δ_i in every lane now.
    #[must_use]
    #[inline(always)]
    pub fn deflection(&self, i: usize) -> Lane {
        self.train
            .mesh(i, &self.state, &self.forcing()[i])
            .deflection
    }

    /// Whether member `k` is still running (has not diverged).
    #[must_use]
    pub fn alive(&self, k: usize) -> bool {
        self.diverged[k].is_none()
    }

    /// Member `k`'s excitation now.
    #[must_use]
    pub fn member_forcing(&self, k: usize) -> [MeshForcing; NM] {
        std::array::from_fn(|i| {
            let f = &self.forcing()[i];
            MeshForcing {
                stiffness: f.stiffness.lane(k),
                error: f.error.lane(k),
                error_rate: f.error_rate.lane(k),
            }
        })
    }

    /// How many members have diverged so far (a cheap test for a change of [`Self::alive`]).
    #[must_use]
    pub fn stopped(&self) -> usize {
        self.stopped
    }

    /// Why member `k` stopped, if it diverged.
    #[must_use]
    pub fn diverged(&self, k: usize) -> Option<&SolverError> {
        self.diverged[k].as_ref().map(|(e, _)| e)
    }

    /// Advances every member `count` grid points, calling `visit(self)` at each new grid
    /// point (read [`Self::index`], [`Self::lanes`], [`Self::forcing`], [`Self::alive`]). A member that leaves the
    /// bound (or turns non-finite) is stopped at its last bounded state and reported by
    /// [`Self::diverged`]; the others go on (its lane's values are then meaningless).
    pub fn advance(&mut self, count: u64, mut visit: impl FnMut(&Self)) {
        let arch = self.arch;
        arch.dispatch(Advance {
            ensemble: self,
            count,
            visit: &mut visit,
        });
    }

    #[inline(always)]
    fn advance_here(&mut self, count: u64, visit: &mut impl FnMut(&Self)) {
        let first = self.index;
        let len = self.table.len();
        let mut y = self.state;
        // The table index of grid point n, advanced by two half steps a step (no division).
        let mut j = self.at;
        for n in first..first + count {
            let after = if j + 2 == len { 0 } else { j + 2 };
            let nodes = [&self.table[j], &self.table[j + 1], &self.table[after]];
            j = after;
            kernel_step(&self.train, &mut y, self.h, nodes);
            let magnitude = magnitude(&y);
            let mut bounded = true;
            for m in magnitude.0 {
                bounded &= m <= self.bound;
            }
            if !bounded {
                self.stop_diverged(n + 1, &mut y, magnitude);
            }
            self.state = y;
            self.index = n + 1;
            self.at = j;
            visit(self);
        }
    }

    /// Stops the members whose lanes left the bound at grid point `n`: keeps their last
    /// bounded state and lets their lanes run on from rest (zero), which stays bounded.
    #[cold]
    fn stop_diverged(&mut self, n: u64, y: &mut [Lane; N], magnitude: Lane) {
        for k in 0..LANES {
            if !(magnitude.lane(k) <= self.bound) {
                if self.diverged[k].is_none() {
                    let error = SolverError::Diverged {
                        t: n as f64 * self.h.h().lane(k),
                        magnitude: magnitude.lane(k),
                        bound: self.bound,
                    };
                    let last = std::array::from_fn(|c| self.state[c].lane(k));
                    self.diverged[k] = Some((error, last));
                    self.stopped += 1;
                }
                for lane in y.iter_mut() {
                    lane.0[k] = 0.0;
                }
            }
        }
    }
}
