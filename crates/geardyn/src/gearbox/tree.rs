//! The rotors of a gearbox and the tree its meshes make of them (docs/model.md (G12)): a
//! shaft with its fixed and engaged gears is one rotor, a free gear one of its own; each pair
//! joins two rotors, and the rigid rotation gives every rotor its speed per unit input speed.

use super::{Gearbox, GearboxError, Mounting};
use crate::model::gcd;

/// The rotors and their mesh tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotors {
    /// The rotor of each gear (in [`Gearbox::gears`] order): its shaft's, or its own when free.
    pub of_gear: Vec<usize>,
    /// Each rotor's name: its shaft's, or its free gear's.
    pub names: Vec<String>,
    /// Each rotor's speed per unit speed of the input shaft (rotor 0), as a magnitude: along
    /// the tree, a mesh of gears a and b turns b at z_a / z_b of a (each external mesh also
    /// reverses the sense, which the mesh coordinates' signs take up).
    pub speed: Vec<f64>,
    /// The same speeds as reduced fractions (numerator, denominator) of teeth products.
    pub speed_fraction: Vec<(u64, u64)>,
}

impl Rotors {
    /// The rotors of `gearbox`, with the speeds of its rigid rotation.
    ///
    /// # Errors
    /// A pair that closes a loop of meshes, or a rotor no chain of pairs joins to the input.
    pub fn of(gearbox: &Gearbox) -> Result<Self, GearboxError> {
        let mut names: Vec<String> = gearbox.shafts.iter().map(|s| s.name.clone()).collect();
        let of_gear: Vec<usize> = gearbox
            .gears
            .iter()
            .map(|g| {
                if g.mounting == Mounting::Free {
                    names.push(g.name.clone());
                    names.len() - 1
                } else {
                    g.shaft
                }
            })
            .collect();
        // Union-find over the rotors: a pair joining two of one set closes a loop.
        let mut set: Vec<usize> = (0..names.len()).collect();
        fn root(set: &mut [usize], mut r: usize) -> usize {
            while set[r] != r {
                set[r] = set[set[r]];
                r = set[r];
            }
            r
        }
        for (k, pair) in gearbox.pairs.iter().enumerate() {
            let (a, b) = (of_gear[pair.gears[0]], of_gear[pair.gears[1]]);
            let (ra, rb) = (root(&mut set, a), root(&mut set, b));
            if ra == rb {
                return Err(GearboxError::Loop { pair: k });
            }
            set[ra] = rb;
        }
        // Speeds outward from the input, a tree's edge at a time.
        let mut fraction: Vec<Option<(u64, u64)>> = vec![None; names.len()];
        fraction[0] = Some((1, 1));
        let mut reached = 1;
        while reached < names.len() {
            let before = reached;
            for pair in &gearbox.pairs {
                let [ga, gb] = pair.gears;
                let (a, b) = (of_gear[ga], of_gear[gb]);
                let teeth = |g: usize| u64::from(gearbox.gears[g].teeth);
                for (from, to, driver, driven) in [(a, b, ga, gb), (b, a, gb, ga)] {
                    if let (Some((n, d)), None) = (fraction[from], fraction[to]) {
                        let (n, d) = (n * teeth(driver), d * teeth(driven));
                        let g = gcd(n, d);
                        fraction[to] = Some((n / g, d / g));
                        reached += 1;
                    }
                }
            }
            if reached == before {
                let apart = fraction.iter().position(Option::is_none).unwrap_or(0);
                return Err(GearboxError::Apart {
                    name: names[apart].clone(),
                    input: names[0].clone(),
                });
            }
        }
        let speed_fraction: Vec<(u64, u64)> = fraction.into_iter().flatten().collect();
        Ok(Self {
            of_gear,
            names,
            speed: speed_fraction
                .iter()
                .map(|&(n, d)| n as f64 / d as f64)
                .collect(),
            speed_fraction,
        })
    }
}
