//! A problem stated in the library's terms: a rod, its two ends, its effects
//! and a scheme; what follows from them (whether the rod is inextensible, the
//! kernel instances, the scales) is derived when the model is built.

use crate::Error;
use crate::kernels::Generated;
use rodcore::effects::Effect;
use rodcore::ends::{End, EndInput, resolve};
use rodcore::model::Model;
use rodcore::newton::Options;
use rodcore::rod::Rod;
use rodcore::scheme::Scheme;
use rodcore::solution::Solution;

/// A rod problem, built up with its setters and solved with the generated
/// kernels.
///
/// A cantilever, clamped at the origin along `e_z`, with a dead tip force of
/// 0.01 N along `x`: the tip deflection is close to `P L³ / 3 EI`.
///
/// ```
/// use spanrod::{Condition, Direction, EndInput, LoadFrame, Preset, Problem, Rod, Section};
/// let rod = Rod::uniform(10.0, 40, Section::isotropic(100.0, 80.0))?; // m, N m²
/// let identity = [1.0, 0.0, 0.0, 0.0];
/// let tip = Condition::Load { value: 0.01, frame: LoadFrame::Dead }; // N
/// let solution = Problem::new(rod)
///     .p0(EndInput::new([0.0; 3], identity, Some(Preset::Clamped)))
///     .pl(EndInput::new([0.0; 3], identity, Some(Preset::Free)).with(Direction::X, tip))
///     .solve()?;
/// let deflection = solution.nodes().last().unwrap().r[0];
/// assert!((deflection - 0.01 * 1000.0 / 300.0).abs() < 1e-3 * deflection);
/// # Ok::<(), spanrod::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Problem {
    rod: Rod,
    ends: [Option<EndInput>; 2],
    effects: Vec<Effect>,
    scheme: Scheme,
    options: Options,
}

impl Problem {
    /// A problem on `rod`, with no end conditions yet, no effects, the default
    /// scheme and the default solver options.
    pub fn new(rod: Rod) -> Problem {
        Problem {
            rod,
            ends: [None, None],
            effects: vec![],
            scheme: Scheme::default(),
            options: Options::default(),
        }
    }

    /// The conditions at P0 (`s = 0`).
    pub fn p0(mut self, end: EndInput) -> Problem {
        self.ends[0] = Some(end);
        self
    }

    /// The conditions at PL (`s = L`).
    pub fn pl(mut self, end: EndInput) -> Problem {
        self.ends[1] = Some(end);
        self
    }

    /// Adds an effect (weight, current, intrinsic curvature, extensibility, ...).
    pub fn effect(mut self, effect: Effect) -> Problem {
        self.effects.push(effect);
        self
    }

    /// The discretisation scheme of every element.
    pub fn scheme(mut self, scheme: Scheme) -> Problem {
        self.scheme = scheme;
        self
    }

    /// The solver's options (built with their validating setters).
    pub fn options(mut self, options: Options) -> Problem {
        self.options = options;
        self
    }

    /// The model: the end conditions resolved and checked (the rod is
    /// inextensible unless an [`Effect::Extensible`] is given, so the chord
    /// check follows the effects), the effects checked, the kernel instances
    /// of the scheme built.
    pub fn model(&self) -> Result<Model, Error> {
        let [Some(p0), Some(pl)] = &self.ends else {
            let missing = if self.ends[0].is_none() {
                End::P0
            } else {
                End::PL
            };
            return Err(Error::MissingEnd(missing));
        };
        let inextensible = !self
            .effects
            .iter()
            .any(|e| matches!(e, Effect::Extensible { .. }));
        let ends = resolve(p0, pl, inextensible, self.rod.length())?;
        Ok(Model::with_scheme(
            self.rod.clone(),
            ends,
            self.effects.clone(),
            self.scheme,
        )?)
    }

    /// Solves the problem from the stress-free start along the load path
    /// ([`rodcore::solution::solve`]) with the generated kernels.
    pub fn solve(&self) -> Result<Solution, Error> {
        Ok(rodcore::solution::solve(
            self.model()?,
            &Generated,
            self.options,
        )?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rodcore::ends::{Condition, Direction, Preset};
    use rodcore::rod::Section;

    const Q: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

    fn rod() -> Rod {
        Rod::uniform(10.0, 8, Section::isotropic(100.0, 80.0)).unwrap()
    }

    /// Two clamped ends 10.5 m apart: too far for an inextensible rod of
    /// 10 m, reachable once the rod is extensible; the builder derives which
    /// from the effects, where `resolve` takes a flag the caller had to keep
    /// in step with them.
    #[test]
    fn extensibility_follows_from_the_effects() {
        let p0 = EndInput::new([0.0; 3], Q, Some(Preset::Clamped));
        let pl = EndInput::new([0.0, 0.0, 10.5], Q, Some(Preset::Clamped));
        let problem = Problem::new(rod()).p0(p0).pl(pl);
        assert!(matches!(problem.model(), Err(Error::EndConditions(_))));
        let stretched = problem
            .clone()
            .effect(Effect::Extensible {
                axial_stiffness: 1e6,
            })
            .solve()
            .expect("an extensible rod reaches");
        let tip = solution_tip(&stretched);
        assert!((tip[2] - 10.5).abs() < 1e-9, "{tip:?}");
    }

    #[test]
    fn a_missing_end_is_named() {
        let p0 = EndInput::new([0.0; 3], Q, Some(Preset::Clamped));
        let e = Problem::new(rod()).p0(p0).model().unwrap_err();
        assert!(matches!(e, Error::MissingEnd(End::PL)));
        assert!(std::error::Error::source(&e).is_none());
        assert_eq!(
            e.to_string(),
            "the problem has no conditions at pl: give both ends (Problem::p0, Problem::pl)"
        );
    }

    #[test]
    fn errors_keep_their_source() {
        let p0 = EndInput::new([0.0; 3], Q, Some(Preset::Clamped))
            .with(Direction::X, Condition::Displacement(f64::NAN));
        let pl = EndInput::new([0.0; 3], Q, Some(Preset::Free));
        let e = Problem::new(rod()).p0(p0).pl(pl).model().unwrap_err();
        let source = std::error::Error::source(&e).expect("the end-condition error");
        assert_eq!(source.to_string(), e.to_string());
    }

    fn solution_tip(s: &Solution) -> [f64; 3] {
        s.nodes().last().unwrap().r
    }
}
