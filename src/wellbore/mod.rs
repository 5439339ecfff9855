//! Wellbores for drill strings: a directional survey with its well path by
//! minimum curvature ([`Survey`]), and the soft-string torque-and-drag model
//! of Johancsik, Friesen and Dawson (SPE 11380, 1984) along it
//! ([`SoftString`]). `docs/wellbore.md` states the equations, the
//! conventions and what is not yet implemented (the stiff string in contact
//! with the hole).
//!
//! Units are SI (m, N, N/m, N m) except where a survey is given: measured
//! depth in m, inclination and azimuth in degrees as drilling engineers write
//! them ([`Survey::from_degrees`]); every angle is stored and returned in
//! radians. Positions are north, east and true vertical depth (TVD, down)
//! from the first station's tie-in ([`Nev`]); on spanrod's inertial axes
//! (Z up) they are `x` = east, `y` = north, `z` = −TVD ([`Nev::inertial`]).
//!
//! A well kicked off at 300 m and built at 3°/30 m to 60° towards the east,
//! then held: the hook load picking the string up exceeds the one slacking
//! it off, the string's buoyed weight between them.
//!
//! ```
//! use spanrod::wellbore::{BitLoads, Operation, SoftString, Survey};
//!
//! // [measured depth (m), inclination (deg), azimuth (deg)]
//! let survey = Survey::from_degrees(&[
//!     [0.0, 0.0, 90.0],
//!     [300.0, 0.0, 90.0],
//!     [900.0, 60.0, 90.0],
//!     [1500.0, 60.0, 90.0],
//! ])?
//! .with_hole_diameter(0.216)?;
//! let end = survey.at(900.0)?;
//! // The build's radius is 600 m / (π/3): TVD = 300 + R sin 60°.
//! let radius = 600.0 / (std::f64::consts::PI / 3.0);
//! assert!((end.position.down - (300.0 + radius * 0.75f64.sqrt())).abs() < 1e-9);
//! // A station belongs to the section below it: 900 m starts the hold.
//! assert_eq!(end.curvature, 0.0);
//! assert!((survey.at(600.0)?.dogleg_severity_deg_per_30m() - 3.0).abs() < 1e-12);
//!
//! // 250 N/m buoyed, friction 0.25, tool joints of 0.084 m radius.
//! let string = SoftString::new(250.0, 0.25, 0.084)?;
//! let fine = survey.resampled(10.0)?;
//! let out = string.torque_and_drag(&fine, Operation::PickUp, BitLoads::OFF_BOTTOM)?;
//! let slack = string.torque_and_drag(&fine, Operation::SlackOff, BitLoads::OFF_BOTTOM)?;
//! let rotating = string.torque_and_drag(&fine, Operation::Rotating, BitLoads::OFF_BOTTOM)?;
//! assert!(out.hook_load() > rotating.hook_load());
//! assert!(rotating.hook_load() > slack.hook_load());
//! assert!(rotating.surface_torque() > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod soft_string;
mod stiff;
mod survey;

pub use error::{SoftStringError, StationField, SurveyError};
pub use soft_string::{BitLoads, Operation, SectionForce, SoftString, StationForce, TorqueDrag};
pub use stiff::StringLoads;
pub use survey::{Nev, Station, Survey, SurveyPoint, ratio_factor};
