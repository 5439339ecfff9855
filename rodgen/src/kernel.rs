//! A kernel: a named set of residual outputs over named inputs and parameters,
//! with its structurally sparse Jacobian, ready to schedule and emit.

use crate::diff::Differentiator;
use crate::expr::{self, Ex, Graph, Id};

/// Which calling convention a kernel follows (`docs/discretisation.md`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// 28 inputs (node a, node b), 14 residual rows, added to.
    Element,
    /// 15 inputs (the end node, then `tau`), one residual row, returned.
    End,
}

impl Family {
    pub fn inputs(self) -> usize {
        match self {
            Family::Element => 28,
            Family::End => 15,
        }
    }

    pub fn rows(self) -> usize {
        match self {
            Family::Element => 14,
            Family::End => 1,
        }
    }
}

/// One Jacobian entry: row, column and the node holding its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Entry {
    pub row: u8,
    pub col: u8,
    pub value: Id,
}

/// The extra copies of an element kernel the emitter writes besides `eval`,
/// `add_block` and `residual` (the model chooses them per kernel).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Copies {
    /// `set_block`: the block entries stored, not added, for a kernel that
    /// is the first term of an element (its block is zero on entry).
    pub set_block: bool,
    /// Lane copies: four elements at once in 256-bit vector lanes
    /// (`set_block_lanes` with `set_block`, else `add_block_lanes`; and
    /// `residual_lanes`).
    pub lanes: bool,
}

/// One parameter of a kernel: its name (the emitted code's binding) and its
/// SI unit (`"1"` for a dimensionless one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Param {
    pub name: &'static str,
    pub unit: &'static str,
}

/// How a declared effect's key is checked before a model is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Every component finite.
    Finite,
    /// Positive and finite.
    Positive,
    /// Zero or positive, and finite.
    NonNegative,
    /// Three finite components of length 1 (within 1e-9).
    UnitVector,
}

/// Whether a key's value ramps with the load factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ramp {
    /// Present from the start of the load path (a stiffness, a shape).
    Fixed,
    /// Ramped with the load factor from zero (a load).
    Load,
}

/// One key of a declared effect: what a scene writes under `[[effects]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    /// The scene key.
    pub name: &'static str,
    /// Its SI unit.
    pub unit: &'static str,
    /// The kernel parameters it fills, in order: one for a number, three for
    /// a vector.
    pub params: Vec<&'static str>,
    /// The rule its value must keep.
    pub rule: Rule,
    /// Whether it ramps with the load factor.
    pub ramp: Ramp,
    /// The range the kernel check draws each component from.
    pub sample: (f64, f64),
}

impl Key {
    /// A number filling the parameter `param`.
    pub fn number(name: &'static str, unit: &'static str, param: &'static str, rule: Rule) -> Key {
        Key {
            name,
            unit,
            params: vec![param],
            rule,
            ramp: Ramp::Fixed,
            sample: (-1.0, 1.0),
        }
    }

    /// Three numbers filling the parameters `params`.
    pub fn vector(
        name: &'static str,
        unit: &'static str,
        params: [&'static str; 3],
        rule: Rule,
    ) -> Key {
        Key {
            params: params.to_vec(),
            ..Key::number(name, unit, params[0], rule)
        }
    }

    /// The key as a load, ramped with the load factor.
    pub fn load(mut self) -> Key {
        self.ramp = Ramp::Load;
        self
    }

    /// The kernel check's range for each component.
    pub fn sample(mut self, lo: f64, hi: f64) -> Key {
        self.sample = (lo, hi);
        self
    }
}

/// A user-facing effect declared with its kernel: the scene kind, its keys
/// and how each kernel parameter is filled. rodcore builds, checks and scales
/// such an effect from this declaration alone (`docs/extending.md`).
#[derive(Clone, Debug, PartialEq)]
pub struct EffectDecl {
    /// The scene's `kind`.
    pub kind: &'static str,
    /// The kernel parameter that receives the element length, if any.
    pub length: Option<&'static str>,
    /// The keys, in the order of the effect's values.
    pub keys: Vec<Key>,
    /// Whether the effect keeps `m · d3` a first integral, so that the roll
    /// of two pinned ends stays a gauge (no distributed moment about the axis).
    pub keeps_roll_gauge: bool,
    /// Whether the effect restrains the rigid spin about the chord of two
    /// pinned ends.
    pub restrains_spin: bool,
}

/// A kernel after differentiation.
#[derive(Clone, Debug)]
pub struct Kernel {
    pub name: &'static str,
    pub family: Family,
    pub doc: &'static str,
    /// In the order the model reads them (`p[i]`).
    pub params: Vec<Param>,
    /// The discretisation schemes whose elements run this kernel, by name
    /// (`"midpoint"` unless the model says otherwise; none for an end row,
    /// which every scheme shares).
    pub schemes: Vec<&'static str>,
    pub graph: Graph,
    /// One node per residual row (a constant 0 where the kernel does not contribute).
    pub residual: Vec<Id>,
    /// Structural nonzeros, sorted row-major.
    pub jacobian: Vec<Entry>,
    /// The extra copies emitted (none unless the model asks).
    pub copies: Copies,
    /// Whether its force and moment rows are loads applied to the rod (summed
    /// by the global balance), rather than internal or constitutive terms.
    pub applies_loads: bool,
    /// The effect a scene names to get this term, where it is declared here.
    pub effect: Option<EffectDecl>,
}

impl Kernel {
    /// Builds a kernel from model code: `model` receives the input and parameter
    /// handles and returns the residual rows. `params` are `(name, unit)`.
    pub fn new(
        name: &'static str,
        family: Family,
        doc: &'static str,
        params: &[(&'static str, &'static str)],
        model: impl FnOnce(&[Ex], &[Ex]) -> Vec<Ex>,
    ) -> Kernel {
        let (mut graph, rows) = expr::build(|| {
            let x: Vec<Ex> = (0..family.inputs()).map(|i| expr::var(i as u16)).collect();
            let p: Vec<Ex> = (0..params.len()).map(|i| expr::param(i as u16)).collect();
            model(&x, &p)
        });
        assert_eq!(
            rows.len(),
            family.rows(),
            "kernel {name}: wrong number of rows"
        );
        let residual: Vec<Id> = rows.iter().map(|e| e.id()).collect();
        let mut diff = Differentiator::new();
        let mut jacobian = Vec::new();
        for (row, &r) in residual.iter().enumerate() {
            let mask = graph.deps(r);
            for col in 0..family.inputs() as u16 {
                if mask & (1u64 << col) == 0 {
                    continue;
                }
                let value = diff.d(&mut graph, r, col);
                // A derivative that simplified to an exact 0 is not a structural nonzero.
                if graph.as_const(value) == Some(0.0) {
                    continue;
                }
                jacobian.push(Entry {
                    row: row as u8,
                    col: col as u8,
                    value,
                });
            }
        }
        // Shared denominators become one reciprocal each (after the
        // derivatives are taken, so they are those of the model as written).
        let roots: Vec<Id> = residual
            .iter()
            .copied()
            .chain(jacobian.iter().map(|e| e.value))
            .collect();
        let (graph, map) = graph.with_shared_reciprocals(&roots);
        let residual = residual.iter().map(|r| map[r.index()]).collect();
        for e in &mut jacobian {
            e.value = map[e.value.index()];
        }
        Kernel {
            name,
            family,
            doc,
            params: params
                .iter()
                .map(|&(name, unit)| Param { name, unit })
                .collect(),
            schemes: match family {
                Family::Element => vec!["midpoint"],
                Family::End => Vec::new(),
            },
            graph,
            residual,
            jacobian,
            copies: Copies::default(),
            applies_loads: false,
            effect: None,
        }
    }

    /// The kernel as an applied load: its force rows (8..11) are a force on
    /// the element and its moment rows (11..14) the moment about the element's
    /// midpoint, summed by the global balance.
    pub fn applies_loads(mut self) -> Kernel {
        self.applies_loads = true;
        self
    }

    /// The kernel as a user-facing effect (`docs/extending.md`). Every
    /// parameter must be the element length or a component of exactly one
    /// key; a load key's unit is one the load-aware scales know (`N/m`,
    /// `N`, `N m/m`, `N m`).
    pub fn as_effect(mut self, effect: EffectDecl) -> Kernel {
        assert_eq!(
            self.family,
            Family::Element,
            "{}: only element terms are effects",
            self.name
        );
        for p in &self.params {
            let uses = effect
                .keys
                .iter()
                .filter(|k| k.params.contains(&p.name))
                .count()
                + usize::from(effect.length == Some(p.name));
            assert_eq!(
                uses, 1,
                "{}: parameter {} must be filled exactly once",
                self.name, p.name
            );
        }
        for k in &effect.keys {
            assert!(
                k.params.len() == 1 || k.params.len() == 3,
                "{}: key {} fills {} parameters (1 or 3)",
                self.name,
                k.name,
                k.params.len()
            );
            for q in &k.params {
                assert!(
                    self.params.iter().any(|p| p.name == *q),
                    "{}: key {} fills an unknown parameter {q}",
                    self.name,
                    k.name
                );
            }
            assert!(
                k.rule != Rule::UnitVector || k.params.len() == 3,
                "{}: key {} is a unit vector of {} components",
                self.name,
                k.name,
                k.params.len()
            );
            assert!(
                k.ramp == Ramp::Fixed || ["N/m", "N", "N m/m", "N m"].contains(&k.unit),
                "{}: load key {} in {} (the scales know N/m, N, N m/m, N m)",
                self.name,
                k.name,
                k.unit
            );
        }
        self.effect = Some(effect);
        self
    }

    /// The kernel with a `set_block` copy.
    pub fn with_set_block(mut self) -> Kernel {
        self.copies.set_block = true;
        self
    }

    /// The kernel as the element of these schemes (instead of `midpoint`).
    pub fn in_schemes(mut self, schemes: &[&'static str]) -> Kernel {
        assert_eq!(
            self.family,
            Family::Element,
            "{}: only elements have schemes",
            self.name
        );
        self.schemes = schemes.to_vec();
        self
    }

    /// The kernel with lane copies.
    pub fn with_lanes(mut self) -> Kernel {
        self.copies.lanes = true;
        self
    }

    /// Residual rows that are not identically zero.
    pub fn active_rows(&self) -> impl Iterator<Item = (usize, Id)> + '_ {
        self.residual
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, id)| self.graph.as_const(id) != Some(0.0))
    }
}
