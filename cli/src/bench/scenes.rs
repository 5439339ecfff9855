//! The problems the benchmarks solve, SI units: the paper's helix, a proxy for
//! the landing string, and the tip-loaded cantilever of the scipy baseline.

use rodcore::effects::{Effect, Hydro};
use rodcore::ends::{Condition, EndConditions, EndSpec, LoadFrame};
use rodcore::model::Model;
use rodcore::newton::{Options, Strategy};
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;
use rodcore::start::{self, quat_from_axes};

use crate::verify::cases::Case;

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A model with the state a solve starts from and how it is solved.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: &'static str,
    pub model: Model,
    pub start: Vec<f64>,
    pub options: Options,
}

fn spec(position: [f64; 3], attitude: [f64; 4], conditions: [Condition; 6]) -> EndSpec {
    EndSpec {
        position,
        attitude,
        axes: I3,
        conditions,
        preset: None,
    }
}

fn dead(value: f64) -> Condition {
    Condition::Load {
        value,
        frame: LoadFrame::Dead,
    }
}

/// The paper's helix (`docs/theory.md` section 8, R = 5 m, 60°, A = B = 100, C = 80
/// N m², L = 40 m): the helix case of `spanrod verify`, clamped at P0, the
/// exact end force and moment at PL, started from its exact continuum field
/// (moved 1 µm off it) and solved by plain Newton at full load, as in
/// `tests/solver.rs`.
pub fn helix(elements: usize) -> Scene {
    let case = Case::Helix {
        radius: 5.0,
        nutation_deg: 60.0,
    };
    let model = case
        .model(Scheme::Midpoint, elements)
        .expect("a valid helix on a positive number of elements");
    let start = case.warm_start(&model);
    Scene {
        name: "helix",
        model,
        start,
        options: Options::default().with_strategy(Strategy::Direct),
    }
}

/// Bottom lateral offset of the landing-string proxy (m), the sweep's variable.
pub const LANDING_OFFSET: f64 = 10.0;

/// A proxy for the landing string (the real scene is built on another branch):
/// 1500 m of 5.5 in drill pipe (EI = 1.93e6 N m², GJ = 1.48e6 N m²) hanging
/// from a clamped top at z = 0, buoyed weight 250 N/m, Morison drag on a sheared
/// current (1 m/s at the surface, 0.2 m/s at the mudline, along y, 2000 m of
/// water); at the bottom the position is held `offset` m off along x and 0 along
/// y, with a 100 kN axial pull (dead, along -z) and no moment. Solved along the
/// load path from the straight hanging string.
pub fn landing_string(elements: usize, offset: f64) -> Scene {
    let (l, ei, gj) = (1500.0, 1.93e6, 1.48e6);
    // d3 points down the string.
    let q0 = quat_from_axes([1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]);
    let mut cl = [dead(0.0); 6];
    cl[0] = Condition::Displacement(offset);
    cl[1] = Condition::Displacement(0.0);
    cl[2] = dead(-1.0e5);
    let ends = EndConditions {
        p0: EndSpec::clamped([0.0; 3], q0),
        pl: spec([offset, 0.0, -l], q0, cl),
        gauge: false,
    };
    let hydro = Hydro {
        rho: 1025.0,
        drag_coefficient: 1.2,
        inertia_coefficient: 2.0,
        diameter: 0.1397,
        current_surface: 1.0,
        current_mudline: 0.2,
        current_table: None,
        superposition: Default::default(),
        current_direction: [0.0, 1.0, 0.0],
        depth: 2000.0,
        still_water_z: 0.0,
        wave_height: 0.0,
        wave_period: 10.0,
        wavenumber: 0.04,
        wave_direction: [1.0, 0.0],
        phase: 0.0,
    };
    let effects = vec![
        Effect::Weight {
            per_length: [0.0, 0.0, -250.0],
        },
        Effect::Hydro(hydro),
    ];
    let rod = Rod::uniform(l, elements, Section::isotropic(ei, gj)).expect("valid rod");
    let model = Model::new(rod, ends, effects).expect("the bench scene's effects are valid");
    let (start, _) = start::strategy(&model);
    Scene {
        name: "landing_string",
        model,
        start,
        options: Options::default(),
    }
}

/// The cantilever of the scipy baseline: L = 1 m, EI = 1 N m² (GJ = 1 N m²),
/// clamped at the origin along x, a dead tip force perpendicular to the axis
/// (along -z) with `P L² / EI = load`. Solved along the load path.
pub fn cantilever(elements: usize, load: f64) -> Scene {
    let (l, ei) = (1.0, 1.0);
    let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let mut cl = [dead(0.0); 6];
    cl[2] = dead(-load * ei / (l * l));
    let ends = EndConditions {
        p0: EndSpec::clamped([0.0; 3], q0),
        pl: spec([l, 0.0, 0.0], q0, cl),
        gauge: false,
    };
    let rod = Rod::uniform(l, elements, Section::isotropic(ei, ei)).expect("valid rod");
    let model = Model::new(rod, ends, vec![]).expect("a bench scene with no effects");
    let (start, _) = start::strategy(&model);
    Scene {
        name: "cantilever",
        model,
        start,
        options: Options::default(),
    }
}

/// [`cantilever`] with the elements of `scheme`.
pub fn cantilever_scheme(elements: usize, load: f64, scheme: Scheme) -> Result<Scene, String> {
    let c = cantilever(elements, load);
    let m = c.model;
    let model = Model::with_scheme(
        m.rod().clone(),
        m.ends().clone(),
        m.effects().to_vec(),
        scheme,
    )
    .map_err(|e| e.to_string())?;
    let (start, _) = start::strategy(&model);
    Ok(Scene { model, start, ..c })
}

/// The landing string of `examples/landing_string.toml` (`docs/landing-string.md`)
/// on a uniform mesh of about `elements` elements (the scene adds a node at the
/// still water line), in place of its graded mesh; solved by `rodcore::solution::solve`'s
/// start strategy along the load path.
pub fn landing_string_scene(elements: usize) -> Result<Scene, String> {
    let text = include_str!("../../../examples/landing_string.toml");
    let mut source: toml::Value = text
        .parse::<toml::Table>()
        .map(toml::Value::Table)
        .map_err(|e| format!("examples/landing_string.toml: {e}"))?;
    let rod = source
        .get_mut("rod")
        .and_then(|r| r.as_table_mut())
        .ok_or("examples/landing_string.toml: no [rod]")?;
    for key in [
        "element_length",
        "end_element_length",
        "growth",
        "graded_toward",
    ] {
        rod.remove(key);
    }
    rod.insert("elements".into(), toml::Value::Integer(elements as i64));
    let scene = spanrod::scene::Scene::from_value(source).map_err(|e| e.to_string())?;
    let model = scene.model().map_err(|e| e.to_string())?;
    let (start, _) = start::strategy(&model);
    Ok(Scene {
        name: "landing_string_scene",
        model,
        start,
        options: Options::default(),
    })
}
