//! Scene files: a rod, its ends and the effects that act on it, in TOML
//! (`docs/scene.md`). [`Scene::from_toml_str`] checks every key and value and
//! builds the rod, the end conditions and exactly the effects the scene names;
//! [`Scene::model`] turns them into a [`Model`].
//!
//! ```
//! let scene = spanrod::scene::Scene::from_toml_str(r#"
//!     [rod]
//!     length = 10.0
//!     elements = 20
//!     [section]
//!     bending_stiffness = 100.0
//!     torsional_stiffness = 80.0
//!     [ends.p0]
//!     preset = "clamped"
//!     [ends.pl]
//!     preset = "free"
//!     x = { force = 0.01 }
//! "#)?;
//! let solution = spanrod::solve(scene.model()?)?;
//! let tip = solution.nodes().last().unwrap().r;
//! assert!((tip[0] - 0.01 * 1000.0 / 300.0).abs() < 1e-3 * tip[0]);
//! # Ok::<(), spanrod::Error>(())
//! ```

pub mod error;
pub mod hydro;
pub mod inertia;
pub mod mesh;
pub mod path;
pub mod read;
pub mod seabed;
pub mod section;
pub mod solver;
pub mod sweep;
pub mod wellbore;

pub use error::SceneError;

use error::show;
use hydro::SeaState;
use read::Table;
use rodcore::effects::{Declared, Effect};
use rodcore::ends::{
    Condition, Direction, End, EndConditions, EndInput, LoadFrame, Preset, UNIT_TOLERANCE,
    resolve_resting,
};
use rodcore::error::EndConditionError;
use rodcore::kernel::EffectSpec;
use rodcore::model::Model;
use rodcore::rod::Rod;
use rodcore::scheme::Scheme;
use rodcore::solution::NodeResult;
use section::{Fluids, Pipe, SectionInput, Stress};
use solver::SolverSettings;

use crate::output::table::Solved;

/// A checked scene, ready to build a model.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The parsed file, kept so that `spanrod sweep` can override numbers in it.
    pub source: toml::Value,
    /// The meshed rod: element lengths, sections and joints.
    pub rod: Rod,
    /// The discretisation scheme of every element (the scene key `rod.scheme`).
    pub scheme: Scheme,
    /// Both ends, resolved and checked.
    pub ends: EndConditions,
    /// The effects acting on the rod, in the order the scene gives them.
    pub effects: Vec<Effect>,
    /// The section input of every element, indexed like the element lengths
    /// given to `Rod::new` (joints not counted; `Rod::given_element` maps a
    /// slot to its entry). Pipes give stresses.
    pub sections: Vec<SectionInput>,
    /// The water in and around the rod, when the scene has any.
    pub fluids: Option<Fluids>,
    /// The sea state of the hydro effect, when there is one.
    pub sea: Option<SeaState>,
    /// Newton's tolerances and iteration budget (`[solver]`, optional).
    pub solver: SolverSettings,
    /// Node quantities at given arc lengths that a sweep reports beside its
    /// outputs (`spanrod sweep --output NAME@S`); none from a scene file.
    pub probes: Vec<sweep::Probe>,
    /// Entries of the end stiffness a sweep reports after the probes
    /// (`spanrod sweep --output stiffness:ROW:COLUMN`); none from a scene file.
    pub stiffness_entries: Vec<sweep::StiffnessEntry>,
    /// The seabed plane under the rod (`[seabed]`), rigid or of linear soil,
    /// with or without friction, if any.
    pub seabed: Option<rodcore::contact::Seabed>,
    /// The seabed given as a bathymetry grid (`[seabed] bathymetry =
    /// {...}`), rigid (with or without friction) or of linear soil, if any;
    /// a scene has this or [`Scene::seabed`], never both.
    pub bathymetry: Option<rodcore::contact::Bathymetry>,
    /// Whether a node is put at the seabed's touchdown after the solve
    /// (`[seabed] touchdown = "resolved"`, with its tolerance;
    /// `rodcore::contact::resolve_touchdown`), `None` resolved to a node.
    pub touchdown: Option<rodcore::contact::TouchdownOptions>,
    /// The rigid, frictionless hole the rod is inside (`[wellbore]`), if
    /// any; a scene has this or a seabed, never both.
    pub wellbore: Option<rodcore::contact::Wellbore>,
}

const ROOT_KEYS: [&str; 9] = [
    "rod", "section", "segments", "ends", "effects", "fluids", "solver", "seabed", "wellbore",
];
const ROD_KEYS: [&str; 7] = [
    "length",
    "elements",
    "element_length",
    "end_element_length",
    "growth",
    "graded_toward",
    "scheme",
];

impl Scene {
    /// Parses and checks a scene.
    pub fn from_toml_str(text: &str) -> Result<Scene, SceneError> {
        Scene::from_value(toml::Value::Table(parse_toml(text)?))
    }

    /// Checks a scene given as a TOML value (a table).
    pub fn from_value(source: toml::Value) -> Result<Scene, SceneError> {
        let toml::Value::Table(root_table) = &source else {
            return Err(SceneError::new("", "a scene must be a TOML table"));
        };
        let root = Table::root(root_table);
        root.allow(&ROOT_KEYS)?;
        let fluids_table = root.table("fluids")?;
        let mut fluids = fluids_table.as_ref().map(Fluids::read).transpose()?;

        // Rod, sections and segments.
        let rod_t = root
            .table("rod")?
            .ok_or_else(|| SceneError::new("rod", "missing table [rod]"))?;
        rod_t.allow(&ROD_KEYS)?;
        let segments = root.tables("segments")?;
        let section_t = root.table("section")?;
        // Each segment: its length, its section, and its own intrinsic
        // curvature when it gives one.
        let mut pieces: Vec<(f64, SectionInput)> = vec![];
        let mut own_curvature: Vec<Option<[f64; 3]>> = vec![];
        let mut own_weight: Vec<Option<[f64; 3]>> = vec![];
        let length = match (section_t, segments.is_empty()) {
            (Some(_), false) => {
                return Err(SceneError::new(
                    "segments",
                    "give either [section] (one section) or [[segments]], not both",
                ));
            }
            (None, true) => {
                return Err(SceneError::new(
                    "section",
                    "missing: give a [section] table or [[segments]]",
                ));
            }
            (Some(s), true) => {
                let length = rod_t.required_positive("length", "m")?;
                pieces.push((length, section::read(&s)?));
                own_curvature.push(None);
                own_weight.push(None);
                length
            }
            (None, false) => {
                for seg in &segments {
                    seg.allow(&[
                        "length",
                        "section",
                        "intrinsic_curvature",
                        "weight_per_length",
                    ])?;
                    let l = seg.required_positive("length", "m")?;
                    let s = seg.table("section")?.ok_or_else(|| {
                        SceneError::new(seg.path("section"), "missing: a segment needs a section")
                    })?;
                    pieces.push((l, section::read(&s)?));
                    own_curvature.push(seg.array::<3>("intrinsic_curvature")?);
                    own_weight.push(seg.array::<3>("weight_per_length")?);
                }
                let total: f64 = pieces.iter().map(|p| p.0).sum();
                if let Some(l) = rod_t.positive("length", "m")?
                    && (l - total).abs() > 1e-9 * total
                {
                    return Err(SceneError::new(
                        "rod.length",
                        format!(
                            "{} m differs from the sum of the segment lengths, {} m",
                            show(l),
                            show(total)
                        ),
                    ));
                }
                total
            }
        };
        let mesh = mesh::Mesh::read(&rod_t, length)?;
        let mut boundaries = vec![];
        let mut acc = 0.0;
        for (l, _) in &pieces[..pieces.len() - 1] {
            acc += l;
            boundaries.push(acc);
        }
        let segment_ends = boundaries.clone();
        // A node at the still water line: the Morison load switches on there, and
        // an element straddling it would be loaded all or nothing by its midpoint.
        if let Some(s_w) = still_water_crossing(&root, fluids_table.as_ref(), length)
            && boundaries.iter().all(|b| (b - s_w).abs() > 1e-9 * length)
        {
            boundaries.push(s_w);
        }
        // A node at each point load, so that it acts where it is given (a
        // load between nodes would otherwise move to the nearest one).
        for s_p in point_load_positions(&root, length) {
            if boundaries.iter().all(|b| (b - s_p).abs() > 1e-9 * length) {
                boundaries.push(s_p);
            }
        }
        let lengths = mesh.lengths(length, &boundaries);
        // The segment of each element, by its midpoint.
        let mut sections = Vec::with_capacity(lengths.len());
        let mut segment_of = Vec::with_capacity(lengths.len());
        let mut s = 0.0;
        for h in &lengths {
            let mid = s + 0.5 * h;
            s += h;
            let i = segment_ends.iter().filter(|&&b| b < mid).count();
            sections.push(pieces[i].1);
            segment_of.push(i);
        }
        // The intrinsic curvature of each element when a segment gives its
        // own (the others take the rod's, from its intrinsic_curvature
        // effect, or none): a joint goes wherever it changes.
        let curvature_profile = own_curvature.iter().any(Option::is_some).then(|| {
            let rod_curvature = intrinsic_curvature_effect(&root).unwrap_or([0.0; 3]);
            segment_of
                .iter()
                .map(|&i| own_curvature[i].unwrap_or(rod_curvature))
                .collect::<Vec<[f64; 3]>>()
        });
        let curvature_changes: Vec<usize> = curvature_profile.as_ref().map_or(vec![], |w| {
            (1..w.len()).filter(|&i| w[i] != w[i - 1]).collect()
        });
        let rod_lengths = lengths.clone();
        let rod = Rod::with_joints_before(
            lengths,
            sections.iter().map(|s| s.section()).collect(),
            &curvature_changes,
        )
        .map_err(|e| SceneError::new("rod", e.to_string()))?;
        let scheme = match rod_t.string("scheme")? {
            None => Scheme::default(),
            Some(name) => name
                .parse::<Scheme>()
                .map_err(|e| SceneError::new("rod.scheme", e.to_string()))?,
        };

        // Effects.
        let effect_tables = root.tables("effects")?;
        let mut sea = None;
        if effect_tables
            .iter()
            .any(|t| matches!(t.value("kind"), Some(toml::Value::String(k)) if k == "hydro"))
            && fluids.is_none()
        {
            // A sea state implies sea water around the rod.
            fluids = Some(Fluids::default());
        }
        let mut effects = vec![];
        let mut extensible = false;
        let mut seen: Vec<(String, String)> = vec![];
        for t in &effect_tables {
            let kind = t.string("kind")?.ok_or_else(|| {
                SceneError::new(
                    t.path("kind"),
                    format!("missing: every effect needs a kind ({})", effect_kinds()),
                )
            })?;
            if matches!(kind, "intrinsic_curvature" | "hydro" | "extensible")
                && let Some((first, _)) = seen.iter().find(|(_, k)| k == kind)
            {
                return Err(SceneError::new(
                    t.key.clone(),
                    format!("a second {kind} effect (the first is {first}); give it once"),
                ));
            }
            seen.push((t.key.clone(), kind.to_string()));
            let effect = match kind {
                "weight" => {
                    t.allow(&["kind", "per_length"])?;
                    // A segment's own weight replaces the effect's on its
                    // elements (a second weight effect would take it twice).
                    let own = |e: usize| own_weight[segment_of[e]];
                    if own_weight.iter().any(Option::is_some)
                        && let Some((first, _)) =
                            seen[..seen.len() - 1].iter().find(|(_, k)| k == "weight")
                    {
                        return Err(SceneError::new(
                            t.key.clone(),
                            format!(
                                "a second weight effect (the first is {first}) with segments of \
                                 their own weight_per_length: give one weight effect"
                            ),
                        ));
                    }
                    let per_length: Vec<[f64; 3]> = match t.array::<3>("per_length")? {
                        Some(w) => (0..sections.len()).map(|e| own(e).unwrap_or(w)).collect(),
                        None => {
                            let fl = fluids.unwrap_or(Fluids {
                                sea_density: 0.0,
                                internal_density: 0.0,
                                ..Fluids::default()
                            });
                            // Each element's weight over its stretch of the
                            // reference line: dry above the still water line,
                            // the internal fluid below its own level.
                            let (z0, tz) = reference_line(&root).unwrap_or((0.0, 1.0));
                            let mut per_length = vec![];
                            let mut s = 0.0;
                            for (e, (sec, h)) in sections.iter().zip(rod_lengths.iter()).enumerate()
                            {
                                let (za, zb) = (z0 + tz * s, z0 + tz * (s + h));
                                s += h;
                                if let Some(w) = own(e) {
                                    per_length.push(w);
                                    continue;
                                }
                                let Some(p) = sec.pipe() else {
                                    return Err(SceneError::new(
                                        t.path("per_length"),
                                        "missing: required unless every section is a pipe \
                                         (then the buoyed weight is used)",
                                    ));
                                };
                                per_length.push([0.0, 0.0, -p.weight_between(&fl, za, zb)]);
                            }
                            per_length
                        }
                    };
                    if per_length.iter().all(|w| *w == per_length[0]) {
                        Effect::Weight {
                            per_length: per_length[0],
                        }
                    } else {
                        Effect::WeightProfile { per_length }
                    }
                }
                "intrinsic_curvature" => {
                    t.allow(&["kind", "curvature"])?;
                    let curvature = t.array::<3>("curvature")?.ok_or_else(|| {
                        SceneError::new(t.path("curvature"), "missing (3 numbers, 1/m)")
                    })?;
                    // With segments of their own curvature, this is the
                    // others' (read again here, checked).
                    match &curvature_profile {
                        Some(profile) => curvature_effect(profile),
                        None => Effect::IntrinsicCurvature { curvature },
                    }
                }
                "hydro" => {
                    let fl = fluids.unwrap_or_default();
                    let state = SeaState::read(t, &fl)?;
                    let diameters: Vec<f64> = match state.diameter {
                        Some(d) => vec![d; sections.len()],
                        None => sections
                            .iter()
                            .map(|s| s.pipe().map(|p| p.outer_diameter))
                            .collect::<Option<Vec<f64>>>()
                            .ok_or_else(|| {
                                SceneError::new(
                                    t.path("diameter"),
                                    "missing: required unless every section is a pipe (then \
                                     its outer diameter is used)",
                                )
                            })?,
                    };
                    let top = top_position(&root)?;
                    let hydro = state.hydro(&fl, diameters[0], top);
                    sea = Some(state);
                    if diameters.iter().all(|d| *d == diameters[0]) {
                        Effect::Hydro(hydro)
                    } else {
                        Effect::HydroProfile { hydro, diameters }
                    }
                }
                "extensible" => {
                    t.allow(&["kind", "axial_stiffness"])?;
                    extensible = true;
                    let axial_stiffness = match t.positive("axial_stiffness", "N")? {
                        Some(v) => v,
                        None => {
                            let ea: Option<Vec<f64>> = sections
                                .iter()
                                .map(|s| s.pipe().map(|p| p.axial_stiffness()))
                                .collect();
                            match ea {
                                Some(v) if v.iter().all(|x| *x == v[0]) => v[0],
                                _ => {
                                    return Err(SceneError::new(
                                        t.path("axial_stiffness"),
                                        "missing: required unless the rod is one pipe (then E S \
                                         is used)",
                                    ));
                                }
                            }
                        }
                    };
                    Effect::Extensible { axial_stiffness }
                }
                "distributed_moment" => {
                    t.allow(&["kind", "per_length", "frame"])?;
                    let per_length = t.array::<3>("per_length")?.ok_or_else(|| {
                        SceneError::new(t.path("per_length"), "missing (3 numbers, N m/m)")
                    })?;
                    Effect::DistributedMoment {
                        per_length,
                        frame: load_frame(t)?,
                    }
                }
                "point_force" | "point_moment" => {
                    let what = if kind == "point_force" {
                        "force"
                    } else {
                        "moment"
                    };
                    t.allow(&["kind", "s", what])?;
                    let s = t.required("s", "m")?;
                    let node_s = rod.node_s();
                    if !(s > 0.0 && s < length) {
                        return Err(SceneError::new(
                            t.path("s"),
                            format!(
                                "{} must lie strictly inside the rod, in (0, {}) m (end loads \
                                 belong in [ends])",
                                show(s),
                                show(length)
                            ),
                        ));
                    }
                    let node = (1..node_s.len() - 1)
                        .min_by(|&a, &b| (node_s[a] - s).abs().total_cmp(&(node_s[b] - s).abs()))
                        .ok_or_else(|| {
                            SceneError::new(
                                t.path("s"),
                                "the rod has a single element and so no interior node",
                            )
                        })?;
                    let v = t.array::<3>(what)?.ok_or_else(|| {
                        SceneError::new(t.path(what), "missing (3 numbers, inertial axes)")
                    })?;
                    if kind == "point_force" {
                        Effect::PointForce { node, force: v }
                    } else {
                        Effect::PointMoment { node, moment: v }
                    }
                }
                other => match EffectSpec::find(other) {
                    Some((_, spec)) => declared_effect(t, spec)?,
                    None => {
                        return Err(SceneError::new(
                            t.path("kind"),
                            format!("unknown effect \"{other}\" (expected {})", effect_kinds()),
                        ));
                    }
                },
            };
            effects.push(effect);
        }
        if let Some(i) = own_weight.iter().position(Option::is_some)
            && !seen.iter().any(|(_, k)| k == "weight")
        {
            return Err(SceneError::new(
                segments[i].path("weight_per_length"),
                "only meaningful with a weight effect ([[effects]] kind = \"weight\"), whose \
                 load it replaces on this segment",
            ));
        }
        // Segments of their own curvature on a rod without the effect: the
        // others are straight.
        if let Some(profile) = &curvature_profile
            && !seen.iter().any(|(_, k)| k == "intrinsic_curvature")
        {
            effects.push(curvature_effect(profile));
        }

        // Ends.
        let ends_t = root
            .table("ends")?
            .ok_or_else(|| SceneError::new("ends", "missing tables [ends.p0] and [ends.pl]"))?;
        ends_t.allow(&["p0", "pl"])?;
        let mut inputs = vec![];
        for end in [End::P0, End::PL] {
            let t = ends_t
                .table(end.name())?
                .ok_or_else(|| SceneError::new(ends_t.path(end.name()), "missing end table"))?;
            inputs.push(read_end(&t)?);
        }
        let surface = root
            .table("seabed")?
            .map(|t| seabed::read_surface(&t, scheme))
            .transpose()?;
        let touchdown = match root.table("seabed")? {
            Some(t) => seabed::read_touchdown(&t)?,
            None => None,
        };
        let (seabed, bathymetry) = match surface {
            Some(rodcore::contact::Surface::Plane(p)) => (Some(p), None),
            Some(rodcore::contact::Surface::Grid(g)) => (None, Some(g)),
            _ => (None, None),
        };
        let wellbore = match root.table("wellbore")? {
            Some(_) if root.has("seabed") => {
                return Err(SceneError::new(
                    "wellbore",
                    "a scene has a seabed or a wellbore, not both (the contact rows take one \
                     surface)",
                ));
            }
            Some(t) => Some(wellbore::read(&t, scheme)?),
            None => None,
        };
        // An end on the seabed is held along its normal there, for the
        // admissibility of the end conditions (`docs/contact.md`).
        let near = |gap: f64| gap.abs() <= seabed::RESTING * length;
        let resting = inputs.iter().map(|input| {
            let r = input.position;
            match (&seabed, &bathymetry) {
                (Some(s), _) => near(s.gap(r)).then(|| s.normal()),
                (None, Some(g)) => near(g.gap(r)).then(|| g.normal_at(r[0], r[1])),
                (None, None) => None,
            }
        });
        let resting: Vec<Option<[f64; 3]>> = resting.collect();
        let ends = resolve_resting(
            &inputs[0],
            &inputs[1],
            !extensible,
            length,
            [resting[0], resting[1]],
        )
        .map_err(end_error)?;
        if let Some(state) = &sea {
            below_mudline(
                &ends_t,
                &ends,
                state,
                fluids.unwrap_or_default().still_water_z,
            )?;
        }
        let solver = match root.table("solver")? {
            Some(t) => SolverSettings::read(&t)?,
            None => SolverSettings::default(),
        };
        Ok(Scene {
            seabed,
            bathymetry,
            touchdown,
            wellbore,
            source,
            solver,
            rod,
            scheme,
            ends,
            effects,
            sections,
            fluids,
            sea,
            probes: vec![],
            stiffness_entries: vec![],
        })
    }

    /// The model of the scene, with its scheme's elements.
    pub fn model(&self) -> Result<Model, SceneError> {
        // The effects are checked again by the model (a scene builds only valid
        // ones): a slip there is an error naming the effect, never a panic.
        let model = Model::with_scheme(
            self.rod.clone(),
            self.ends.clone(),
            self.effects.clone(),
            self.scheme,
        )
        .map_err(|e| match e {
            rodcore::error::ModelError::Scheme(e) => SceneError::new("rod.scheme", e.to_string()),
            other => SceneError::new("effects", other.to_string()),
        })?;
        let model = match self.seabed {
            None => model,
            Some(seabed) => model
                .with_seabed(seabed)
                .map_err(|e| SceneError::new("seabed", e.to_string()))?,
        };
        let model = match &self.bathymetry {
            None => model,
            Some(grid) => model
                .with_bathymetry(grid.clone())
                .map_err(|e| SceneError::new("seabed", e.to_string()))?,
        };
        match &self.wellbore {
            None => Ok(model),
            Some(hole) => model
                .with_wellbore(hole.clone())
                .map_err(|e| SceneError::new("wellbore", e.to_string())),
        }
    }

    /// Solves the scene with the generated kernels from its type's starting
    /// strategy along the load path, with `options` (threads, ...) and the
    /// scene's `[solver]` settings over them: what `spanrod solve` runs and
    /// writes, timed from the model to the solution.
    pub fn solve(&self, options: rodcore::newton::Options) -> Result<Solved, crate::Error> {
        self.solve_with(options, None)
    }

    /// [`Scene::solve`], calling `observer` after every Newton iteration
    /// ([`rodcore::solution::solve_observed`]): what `spanrod solve` shows its
    /// progress line from.
    pub fn solve_observed(
        &self,
        options: rodcore::newton::Options,
        observer: &dyn Fn(&rodcore::newton::Progress),
    ) -> Result<Solved, crate::Error> {
        self.solve_with(options, Some(observer))
    }

    fn solve_with(
        &self,
        options: rodcore::newton::Options,
        observer: Option<&dyn Fn(&rodcore::newton::Progress)>,
    ) -> Result<Solved, crate::Error> {
        let model = self.model()?;
        let t0 = std::time::Instant::now();
        let options = self.solver.apply(options);
        let set = &crate::kernels::Generated;
        // The end stiffness is not computed here: `Solved::stiffness` takes
        // it the first time it is asked for, outside `seconds`.
        let solution = match observer {
            Some(o) => rodcore::solution::solve_observed(model, set, options, o)?,
            None => rodcore::solution::solve(model, set, options)?,
        };
        let (solution, touchdowns) = match self.touchdown {
            None => (solution, vec![]),
            Some(settle) => {
                let resolved = rodcore::contact::resolve_touchdown(solution, set, options, settle)?;
                (resolved.solution, resolved.touchdowns)
            }
        };
        let seconds = t0.elapsed().as_secs_f64();
        let nodes = solution.nodes();
        let stresses = self.stresses(&nodes);
        let contact = solution
            .model
            .surface()
            .map(|_| rodcore::contact::Summary::of(&solution.model, &solution.x, set));
        if let (Some(grid), Some(contact)) = (solution.model.bathymetry(), &contact) {
            off_grid(grid, contact, &nodes)?;
        }
        let wellbore = contact.as_ref().and_then(|c| {
            crate::wellbore::StringLoads::of(&solution.model, &solution.end_values(), c)
        });
        Ok(Solved {
            touchdowns,
            wellbore,
            contact,
            solution,
            nodes,
            stresses,
            seconds,
            pressures: self.fluids.is_some(),
            tolerance: self.solver.tolerance,
            scheme: self.scheme,
            stiffness: std::sync::OnceLock::new(),
        })
    }

    /// Whether every element is a pipe (stresses are defined).
    pub fn is_pipe(&self) -> bool {
        self.sections.iter().all(|s| s.pipe().is_some())
    }

    /// The pipe of the element node `i` belongs to (P0 side first: node `i`
    /// starts slot `i`; the two nodes of a joint take the pipe on their side).
    pub fn node_pipe(&self, i: usize) -> Option<Pipe> {
        let slot = i.min(self.rod.elements() - 1);
        self.sections
            .get(self.rod.given_element(slot))
            .and_then(|s| s.pipe())
    }

    /// Stresses at every node, for pipes.
    pub fn stresses(&self, nodes: &[NodeResult]) -> Option<Vec<Stress>> {
        if !self.is_pipe() {
            return None;
        }
        nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let pipe = self.node_pipe(i)?;
                let pressures = self.fluids.map(|f| f.pressures(n.r[2]));
                Some(section::stress(
                    &pipe,
                    n.force_body,
                    n.moment_body,
                    pressures,
                ))
            })
            .collect()
    }
}

/// The curvature of the scene's `intrinsic_curvature` effect, read ahead of
/// the effects (the default of the segments that give none); `None` without
/// the effect or with a malformed one (the effects' own checks report it).
fn intrinsic_curvature_effect(root: &Table) -> Option<[f64; 3]> {
    root.tables("effects")
        .ok()?
        .iter()
        .find(|t| {
            matches!(t.value("kind"), Some(toml::Value::String(k)) if k == "intrinsic_curvature")
        })
        .and_then(|t| t.array::<3>("curvature").ok().flatten())
}

/// The intrinsic curvature of every element as one effect: uniform when the
/// elements agree, else a profile (the rod has a joint at every change).
fn curvature_effect(profile: &[[f64; 3]]) -> Effect {
    if profile.iter().all(|w| *w == profile[0]) {
        Effect::IntrinsicCurvature {
            curvature: profile[0],
        }
    } else {
        Effect::IntrinsicCurvatureProfile {
            curvature: profile.to_vec(),
        }
    }
}

/// Parses TOML text; a syntax error gives its line and column and shows the
/// line ([`error::toml_syntax`]).
pub fn parse_toml(text: &str) -> Result<toml::Table, SceneError> {
    text.parse()
        .map_err(|e: toml::de::Error| error::toml_syntax(text, &e))
}

/// Where the straight reference line from P0 along its reference tangent
/// crosses the still water line, for scenes with a hydro effect; `None` when it
/// does not cross inside the rod (errors are left to the full checks).
fn still_water_crossing(root: &Table, fluids: Option<&Table>, length: f64) -> Option<f64> {
    let hydro = root
        .tables("effects")
        .ok()?
        .iter()
        .any(|t| matches!(t.value("kind"), Some(toml::Value::String(k)) if k == "hydro"));
    if !hydro {
        return None;
    }
    let zs = fluids
        .and_then(|f| f.real("still_water_z").ok().flatten())
        .unwrap_or(0.0);
    let (z0, tz) = reference_line(root)?;
    let s = (zs - z0) / tz;
    (s.is_finite() && s > 1e-9 * length && s < length * (1.0 - 1e-9)).then_some(s)
}

/// A solved state resting on the seabed beyond its bathymetry grid, where
/// the surface is only the edge value held (`rodcore::bathymetry`): an error
/// naming the first such node, its position and the grid's extent, so that
/// no answer is written that rests on heights the scene did not give.
fn off_grid(
    grid: &rodcore::contact::Bathymetry,
    contact: &rodcore::contact::Summary,
    nodes: &[rodcore::NodeResult],
) -> Result<(), crate::Error> {
    let outside = contact
        .grounded
        .iter()
        .zip(&contact.node_force)
        .zip(nodes)
        .position(|((&g, &p), n)| (g || p > 0.0) && !grid.contains(n.r[0], n.r[1]));
    let Some(i) = outside else { return Ok(()) };
    let (x, y) = (grid.x(), grid.y());
    Err(SceneError::new(
        "seabed.bathymetry",
        format!(
            "node {i} (s = {} m) rests on the seabed at (x, y) = ({}, {}) m, outside the grid \
             (x in [{}, {}] m, y in [{}, {}] m), where its heights are not given: extend the grid \
             under the rod",
            nodes[i].s,
            nodes[i].r[0],
            nodes[i].r[1],
            x[0],
            x[x.len() - 1],
            y[0],
            y[y.len() - 1]
        ),
    )
    .into())
}

/// The arc lengths of the scene's point loads strictly inside the rod (the
/// effects' own checks report the others).
fn point_load_positions(root: &Table, length: f64) -> Vec<f64> {
    let Ok(tables) = root.tables("effects") else {
        return vec![];
    };
    tables
        .iter()
        .filter(|t| {
            matches!(t.value("kind"), Some(toml::Value::String(k))
                if k == "point_force" || k == "point_moment")
        })
        .filter_map(|t| t.real("s").ok().flatten())
        .filter(|&s| s > 1e-9 * length && s < length * (1.0 - 1e-9))
        .collect()
}

/// The height of the rod's straight reference line, `z(s) = z0 + tz s`: from
/// P0's position along its reference tangent (`docs/scene.md`, "kind =
/// \"weight\""); `None` when P0's keys are malformed (the full checks report
/// them).
fn reference_line(root: &Table) -> Option<(f64, f64)> {
    let p0 = match root.table("ends").ok()? {
        Some(ends) => ends.table("p0").ok()?,
        None => None,
    };
    let Some(p0) = p0 else {
        return Some((0.0, 1.0));
    };
    let z0 = p0.array::<3>("position").ok()?.unwrap_or([0.0; 3])[2];
    let tz = match (
        p0.array::<3>("tangent").ok()?,
        p0.array::<4>("attitude").ok()?,
    ) {
        (Some(t), _) => t[2] / (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt(),
        (None, Some(q)) => rodcore::quat::director(rodcore::quat::normalised(q), 2)[2],
        (None, None) => 1.0,
    };
    (z0.is_finite() && tz.is_finite()).then_some((z0, tz))
}

/// Refuses an end whose position is prescribed below the mudline, at
/// `still_water_z - water_depth`: the sea has no water there.
fn below_mudline(
    ends_t: &Table,
    ends: &EndConditions,
    sea: &SeaState,
    still_water_z: f64,
) -> Result<(), SceneError> {
    let mudline = still_water_z - sea.water_depth;
    for (end, spec) in [(End::P0, &ends.p0), (End::PL, &ends.pl)] {
        // The end's height when the conditions fix it: all three positions, or
        // a z position along the inertial Z axis.
        let z = match (spec.prescribed_position(), spec.conditions[2]) {
            (Some(p), _) => p[2],
            (None, Condition::Displacement(z)) if spec.axes[2] == [0.0, 0.0, 1.0] => z,
            _ => continue,
        };
        if z >= mudline - 1e-9 * sea.water_depth {
            continue;
        }
        let key = match ends_t.table(end.name())? {
            Some(t) if t.has("z") => t.path("z"),
            Some(t) => t.path("position"),
            None => ends_t.path(end.name()),
        };
        return Err(SceneError::new(
            key,
            format!(
                "the end is at z = {} m, below the mudline at z = {} m (still_water_z {} m - water_depth {} m of the hydro effect); a rod end must lie at or above the mudline",
                show(z),
                show(mudline),
                show(still_water_z),
                show(sea.water_depth)
            ),
        ));
    }
    Ok(())
}

/// The horizontal position of P0 as written (for a wave phase given at the top).
fn top_position(root: &Table) -> Result<[f64; 2], SceneError> {
    let p = match root.table("ends")? {
        Some(ends) => match ends.table("p0")? {
            Some(p0) => p0.array::<3>("position")?.unwrap_or([0.0; 3]),
            None => [0.0; 3],
        },
        None => [0.0; 3],
    };
    Ok([p[0], p[1]])
}

fn load_frame(t: &Table) -> Result<LoadFrame, SceneError> {
    match t.string("frame")? {
        None | Some("dead") | Some("inertial") => Ok(LoadFrame::Dead),
        Some("body") => Ok(LoadFrame::Follower),
        Some(other) => Err(SceneError::new(
            t.path("frame"),
            format!(
                "\"{other}\" is not a load frame: expected inertial (dead, the default) or body"
            ),
        )),
    }
}

/// The scene key an end-condition error points at, and its message.
fn end_error(e: EndConditionError) -> SceneError {
    use EndConditionError as E;
    let key = match &e {
        E::Exclusion { end, direction, .. }
        | E::Incomplete { end, direction }
        | E::NonFinite {
            end,
            direction: Some(direction),
            ..
        } => format!("ends.{end}.{direction}"),
        E::NegativeStiffness { end, direction, .. } => {
            format!("ends.{end}.{direction}.stiffness")
        }
        E::MixedFrames { end, follower, .. } => format!("ends.{end}.{follower}.frame"),
        E::NotUnit { end, .. } => format!("ends.{end}.attitude"),
        E::BadAxis { end, .. } => format!("ends.{end}.axis"),
        E::NonFinite { end, .. } => format!("ends.{end}"),
        E::Necessity { .. } | E::Unreachable { .. } | E::Taut { .. } => "ends".to_string(),
        E::BadLength { .. } => "rod.length".to_string(),
    };
    SceneError::new(key, e.to_string())
}

const END_KEYS: [&str; 14] = [
    "preset", "axis", "torque", "position", "attitude", "tangent", "roll", "axes", "x", "y", "z",
    "rx", "ry", "rz",
];

fn read_end(t: &Table) -> Result<EndInput, SceneError> {
    t.allow(&END_KEYS)?;
    let position = t.array::<3>("position")?.unwrap_or([0.0; 3]);
    let attitude = match (t.array::<4>("attitude")?, t.array::<3>("tangent")?) {
        (Some(_), Some(_)) => {
            return Err(SceneError::new(
                t.path("tangent"),
                "give attitude or tangent (with roll), not both",
            ));
        }
        (Some(q), None) => {
            if t.has("roll") {
                return Err(SceneError::new(
                    t.path("roll"),
                    "roll goes with tangent, not with attitude",
                ));
            }
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm == 0.0 || (norm - 1.0).abs() > UNIT_TOLERANCE {
                return Err(SceneError::new(
                    t.path("attitude"),
                    format!(
                        "norm {} is not 1: a unit quaternion (w, x, y, z) within 1e-6 is required",
                        show(norm)
                    ),
                ));
            }
            q.map(|v| v / norm)
        }
        (None, Some(tangent)) => {
            let roll = t.real("roll")?.unwrap_or(0.0);
            rodcore::quat::from_tangent_roll(tangent, roll)
                .ok_or_else(|| SceneError::new(t.path("tangent"), "must be a nonzero vector"))?
        }
        (None, None) => {
            if t.has("roll") {
                return Err(SceneError::new(
                    t.path("roll"),
                    "roll goes with tangent, which is missing",
                ));
            }
            [1.0, 0.0, 0.0, 0.0]
        }
    };
    let axis_or = |what: &str| -> Result<[f64; 3], SceneError> {
        t.array::<3>("axis")?.ok_or_else(|| {
            SceneError::new(
                t.path("axis"),
                format!("missing: the {what} preset needs an axis (3 numbers)"),
            )
        })
    };
    let preset = match t.string("preset")? {
        None => None,
        Some("clamped") => Some(Preset::Clamped),
        Some("free") => Some(Preset::Free),
        Some("pinned") => Some(Preset::Pinned),
        Some("hinge") => Some(Preset::Hinge {
            axis: axis_or("hinge")?,
        }),
        Some("sliding_sleeve") => Some(Preset::SlidingSleeve {
            axis: axis_or("sliding_sleeve")?,
        }),
        Some("swivel") => Some(Preset::Swivel {
            axis: axis_or("swivel")?,
            torque: t.real("torque")?.unwrap_or(0.0),
        }),
        Some(other) => {
            return Err(SceneError::new(
                t.path("preset"),
                format!(
                    "unknown preset \"{other}\" (expected clamped, free, pinned, hinge, \
                     sliding_sleeve or swivel)"
                ),
            ));
        }
    };
    for (k, needs) in [
        ("axis", "hinge, sliding_sleeve or swivel"),
        ("torque", "swivel"),
    ] {
        let ok = match (k, &preset) {
            ("axis", Some(p)) => p.axis().is_some(),
            ("torque", Some(Preset::Swivel { .. })) => true,
            _ => false,
        };
        if t.has(k) && !ok {
            return Err(SceneError::new(
                t.path(k),
                format!("only meaningful with the {needs} preset"),
            ));
        }
    }
    let mut input = EndInput::new(position, attitude, preset);
    if let Some(v) = t.value("axes") {
        let key = t.path("axes");
        let rows = match v {
            toml::Value::Array(rows) if rows.len() == 3 => rows,
            _ => {
                return Err(SceneError::new(
                    key,
                    "expected three rows of three numbers (the end frame's axes)",
                ));
            }
        };
        let mut frame = [[0.0; 3]; 3];
        for (i, row) in rows.iter().enumerate() {
            let toml::Value::Array(items) = row else {
                return Err(SceneError::new(
                    format!("{key}.{i}"),
                    format!("expected 3 numbers, found {}", read::kind(row)),
                ));
            };
            if items.len() != 3 {
                return Err(SceneError::new(
                    format!("{key}.{i}"),
                    format!("expected 3 numbers, found {}", items.len()),
                ));
            }
            for (j, item) in items.iter().enumerate() {
                frame[i][j] = read::number(&format!("{key}.{i}.{j}"), item)?;
            }
        }
        input.frame = Some(frame);
    }
    for d in Direction::ALL {
        if let Some(e) = t.table(d.name())? {
            input = input.with(d, read_entry(&e, d)?);
        }
    }
    Ok(input)
}

/// One direction's entry: exactly one quantity that belongs to the direction.
fn read_entry(t: &Table, d: Direction) -> Result<Condition, SceneError> {
    t.allow(&[
        "position",
        "rotation",
        "force",
        "moment",
        "frame",
        "stiffness",
        "rest",
    ])?;
    let (disp, load, kinds) = if d.is_rotation() {
        (
            "rotation",
            "moment",
            "rx, ry, rz take rotation, moment or stiffness",
        )
    } else {
        (
            "position",
            "force",
            "x, y, z take position, force or stiffness",
        )
    };
    for wrong in ["position", "rotation", "force", "moment"] {
        if wrong != disp && wrong != load && t.has(wrong) {
            return Err(SceneError::new(
                t.path(wrong),
                format!("a {wrong} does not belong to direction {d} ({kinds})"),
            ));
        }
    }
    let given: Vec<&str> = [disp, load, "stiffness"]
        .into_iter()
        .filter(|k| t.has(k))
        .collect();
    if given.len() != 1 {
        return Err(SceneError::new(
            t.key.clone(),
            format!(
                "exactly one quantity per direction is allowed ({kinds}); {} given",
                if given.is_empty() {
                    "none".to_string()
                } else {
                    given.join(" and ")
                }
            ),
        ));
    }
    if t.has("frame") && given[0] != load {
        return Err(SceneError::new(
            t.path("frame"),
            format!("only meaningful with a {load}"),
        ));
    }
    if t.has("rest") && given[0] != "stiffness" {
        return Err(SceneError::new(
            t.path("rest"),
            "only meaningful with a stiffness",
        ));
    }
    let k = given[0];
    Ok(if k == disp {
        Condition::Displacement(t.required(k, "m or rad")?)
    } else if k == load {
        Condition::Load {
            value: t.required(k, "N or N m")?,
            frame: load_frame(t)?,
        }
    } else {
        let stiffness = t.required_positive("stiffness", "N/m or N m/rad")?;
        Condition::Spring {
            stiffness,
            rest: t.real("rest")?.unwrap_or(0.0),
        }
    })
}

/// The effect kinds a scene may name: the built-in ones, then those declared
/// with their kernels (`docs/extending.md`).
fn effect_kinds() -> String {
    let mut kinds = vec![
        "weight",
        "intrinsic_curvature",
        "hydro",
        "extensible",
        "distributed_moment",
        "point_force",
        "point_moment",
    ];
    kinds.extend(EffectSpec::all().map(|(_, spec)| spec.kind));
    let (last, init) = kinds.split_last().expect("built-in kinds");
    format!("{} or {last}", init.join(", "))
}

/// A declared effect's `[[effects]]` table, read as its declaration says:
/// every key required, a number or three numbers, each under its rule.
fn declared_effect(t: &Table, spec: &'static EffectSpec) -> Result<Effect, SceneError> {
    let mut allowed = vec!["kind"];
    allowed.extend(spec.keys.iter().map(|k| k.name));
    t.allow(&allowed)?;
    let mut values = Vec::with_capacity(spec.keys.len());
    for key in spec.keys {
        let missing = || {
            let what = if key.len == 1 {
                "a number".to_string()
            } else {
                format!("{} numbers", key.len)
            };
            SceneError::new(
                t.path(key.name),
                format!("missing ({what}, {}, {})", key.unit, key.rule.text()),
            )
        };
        let v: Vec<f64> = if key.len == 1 {
            vec![t.real(key.name)?.ok_or_else(missing)?]
        } else {
            t.array::<3>(key.name)?.ok_or_else(missing)?.to_vec()
        };
        if let Some(x) = key.rule.broken_by(&v) {
            return Err(SceneError::new(
                t.path(key.name),
                format!("{} {} ({})", show(x), key.rule.text(), key.unit),
            ));
        }
        values.push(v);
    }
    let pairs: Vec<(&str, &[f64])> = spec
        .keys
        .iter()
        .zip(&values)
        .map(|(k, v)| (k.name, v.as_slice()))
        .collect();
    Declared::new(spec.kind, &pairs)
        .map(Effect::Declared)
        .map_err(|e| SceneError::new(t.key.clone(), e.to_string()))
}
