//! The 729 combinations and the 7 types.

use super::*;

impl Combination {
    /// 3^6: each direction restrained at P0 only, at PL only, or at both.
    pub const COUNT: usize = 729;

    /// The 729 admissible combinations, in the order of [`Combination::index`]:
    /// first clamped-free (P0 everywhere), last clamped-clamped.
    pub fn all() -> impl Iterator<Item = Combination> {
        (0..Self::COUNT).filter_map(Self::from_index)
    }

    /// Base-3 numbering with x the most significant digit; per direction
    /// 0 = P0 only, 1 = PL only, 2 = both. `None` beyond 728.
    pub fn from_index(index: usize) -> Option<Combination> {
        if index >= Self::COUNT {
            return None;
        }
        let mut p0 = [false; 6];
        let mut pl = [false; 6];
        let mut rest = index;
        for (a, b) in p0.iter_mut().zip(pl.iter_mut()).rev() {
            (*a, *b) = match rest % 3 {
                0 => (true, false),
                1 => (false, true),
                _ => (true, true),
            };
            rest /= 3;
        }
        Some(Combination { p0, pl })
    }

    /// The inverse of [`Combination::from_index`]; `None` when some direction is
    /// restrained at neither end (necessity broken, e.g. pinned-pinned).
    pub fn index(&self) -> Option<usize> {
        self.p0
            .iter()
            .zip(self.pl.iter())
            .try_fold(0, |acc, (a, b)| {
                let digit = match (a, b) {
                    (true, false) => 0,
                    (false, true) => 1,
                    (true, true) => 2,
                    (false, false) => return None,
                };
                Some(acc * 3 + digit)
            })
    }

    /// Every direction restrained at one end at least (the necessity rule).
    pub fn is_admissible(&self) -> bool {
        self.index().is_some()
    }

    /// The type: the number of displacement directions at P0.
    pub fn bc_type(&self) -> BcType {
        // At most 6, so the cast is exact.
        BcType(self.p0.iter().filter(|r| **r).count() as u8)
    }

    /// The restrained directions at each end, e.g. `p0[x y z rx ry rz] pl[-]`.
    pub fn label(&self) -> String {
        fn list(restrained: &[bool; 6]) -> String {
            let names: Vec<&str> = Direction::ALL
                .iter()
                .zip(restrained.iter())
                .filter(|(_, r)| **r)
                .map(|(d, _)| d.name())
                .collect();
            if names.is_empty() {
                "-".to_string()
            } else {
                names.join(" ")
            }
        }
        format!("p0[{}] pl[{}]", list(&self.p0), list(&self.pl))
    }
}

impl fmt::Display for Combination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label())
    }
}

impl BcType {
    /// The seven types 0 to 6, in order.
    pub const ALL: [BcType; 7] = [
        BcType(0),
        BcType(1),
        BcType(2),
        BcType(3),
        BcType(4),
        BcType(5),
        BcType(6),
    ];

    /// Combinations of this type: C(6, i) 2^i (choose the i directions held at
    /// P0; each must also be held or not at PL, while the other 6 - i must be
    /// held at PL). 0 for i > 6.
    pub fn count(self) -> usize {
        let i = usize::from(self.0);
        if i > 6 {
            return 0;
        }
        let binomial = (0..i).fold(1, |acc, k| acc * (6 - k) / (k + 1));
        binomial << i
    }

    /// One familiar member of the type (each checked by a test to resolve into
    /// this type).
    pub fn familiar(self) -> &'static str {
        match self.0 {
            0 => "free-clamped (P0 free, PL clamped)",
            1 => "P0 on a frictionless floor (only z held), PL clamped",
            2 => {
                "P0 in a guide ring (x and y held; free to slide along z and to rotate), PL clamped"
            }
            3 => "pinned at P0, clamped at PL",
            4 => "cylindrical joint at P0 (slides along z and spins about it), PL clamped",
            5 => "swivel at P0 (position and tangent held, free to spin about z), PL clamped",
            6 => "clamped-free cantilever (P0 clamped, PL free)",
            _ => "not a type (types are 0 to 6)",
        }
    }
}

impl fmt::Display for BcType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "type {}", self.0)
    }
}
