//! How a run integrates and analyses: the non-physical part of a scenario, declared once with
//! its schema entries ([`crate::schema`]).

use crate::analysis::{Strobe, Window};
use crate::model::{ObservableName, UnitSystem};

use super::{Key, PlaneAxis};
use crate::schema::{Info, Range, Section, Widget};
use crate::{choice, schema_struct};

choice! {
    /// Which integrator a run uses (docs/model.md §8).
    pub enum Integrator {
        /// Fixed-step RK4 on the excitation grid (Poincaré samples fall on steps).
        #[default]
        Rk4 = "rk4" / "RK4 (fixed step)",
        /// Adaptive Dormand–Prince 5(4) with event location at the backlash boundaries.
        Dopri5 = "dopri5" / "DOPRI5 (adaptive)",
    }
}

const PERIODS: Range = Range::closed(0.0, 1e6);

/// Any value a study range may take (the key's own range is checked with the scenario).
const STUDY: Range = Range::closed(-1e12, 1e12);

schema_struct! {
    /// How a run integrates and analyses. Lengths of stretches count mesh periods of pair 1.
    #[derive(Debug, Clone, PartialEq)]
    pub struct RunSettings {
        /// Integrator.
        integrator: Integrator = Integrator::Rk4,
            Info::new("", "", "fixed-step RK4 or adaptive Dormand-Prince 5(4) with event location")
                .pick(Section::Integration, "Integrator");
        /// Steps per mesh period of pair 1 (RK4 step; output grid for DOPRI5).
        steps_per_period: u32 = 256,
            Info::new("", "", "steps per mesh period (RK4 step, DOPRI5 output grid)")
                .range(Range::closed(16.0, 65_536.0))
                .slider(Section::Integration, "Steps per period", (16.0, 4096.0), true);
        /// Mesh periods discarded before recording.
        transient_periods: u32 = 500,
            Info::new("", "", "mesh periods discarded before recording")
                .range(PERIODS)
                .slider(Section::Integration, "Transient periods", (0.0, 5000.0), true);
        /// Poincaré strobe.
        strobe: Strobe = Strobe::Common,
            Info::new("", "", "Poincaré strobe: pair 1's mesh period or the common period of both meshes")
                .pick(Section::Integration, "Strobe");
        /// Observable of the Poincaré map, spectrum and sweeps (one the model has).
        observable: ObservableName = ObservableName::Y1g,
            Info::new("", "", "observable of the Poincaré map, spectrum and sweeps (one the model has)")
                .widget(Section::Integration, "Observable", Widget::Observable);
        /// Mesh periods recorded (and analysed: period, contact, amplitude, spectrum).
        record_periods: u32 = 200,
            Info::new("", "", "mesh periods recorded").range(Range::closed(1.0, 1e6));
        /// Mesh periods of the Lyapunov-exponent integration after the record (0: none).
        lyapunov_periods: u32 = 1000,
            Info::new("", "", "mesh periods of the Lyapunov integration (0: skip)").range(PERIODS);
        /// Whether a run also computes the whole Lyapunov spectrum, over `lyapunov_periods`
        /// more mesh periods (docs/model.md (L1)).
        lyapunov_spectrum: bool = false,
            Info::new("", "", "also compute the whole Lyapunov spectrum (lyapunov_periods more)")
                .pick(Section::Integration, "Lyapunov spectrum");
        /// DOPRI5 relative tolerance.
        rtol: f64 = 1e-9,
            Info::new("", "", "DOPRI5 relative tolerance").range(Range::closed(1e-14, 1e-2));
        /// DOPRI5 absolute tolerance, b_c.
        atol: f64 = 1e-9,
            Info::new("", "b_c", "DOPRI5 absolute tolerance").range(Range::closed(1e-15, 1.0));
        /// FFT window.
        window: Window = Window::Hann, Info::new("", "", "FFT window");
        /// Units of the exported files.
        units: UnitSystem = UnitSystem::Dimensionless, Info::new("", "", "units of exported files");
        /// Longest period n the classifier looks for, in strobes.
        max_period: u32 = 32,
            Info::new("", "", "longest period n the classifier looks for")
                .range(Range::closed(1.0, 1024.0));
        /// The real-valued key sweeps and continuations vary unless told otherwise.
        study_key: Key = Key::SPEED,
            Info::new("", "", "the real-valued key a sweep or a continuation varies by default");
        /// Where a sweep or a continuation starts unless told otherwise (in study_key's unit).
        study_from: Option<f64> = None,
            Info::new("", "", "where a sweep or a continuation starts by default (study_key's unit)")
                .range(STUDY);
        /// Where it ends unless told otherwise.
        study_to: Option<f64> = None,
            Info::new("", "", "where a sweep or a continuation ends by default (study_key's unit)")
                .range(STUDY);
        /// What a regime map (scenario keys) or a basin picture (state coordinates) varies
        /// along x unless told otherwise.
        plane_x: Option<PlaneAxis> = None,
            Info::new("", "", "the key (map) or state coordinate (basins) a plane varies along x by default");
        /// Where x starts unless told otherwise (plane_x's unit).
        plane_x_from: Option<f64> = None,
            Info::new("", "", "where a plane's x starts by default (plane_x's unit)").range(STUDY);
        /// Where x ends unless told otherwise.
        plane_x_to: Option<f64> = None,
            Info::new("", "", "where a plane's x ends by default (plane_x's unit)").range(STUDY);
        /// What a plane varies along y unless told otherwise.
        plane_y: Option<PlaneAxis> = None,
            Info::new("", "", "the key (map) or state coordinate (basins) a plane varies along y by default");
        /// Where y starts unless told otherwise (plane_y's unit).
        plane_y_from: Option<f64> = None,
            Info::new("", "", "where a plane's y starts by default (plane_y's unit)").range(STUDY);
        /// Where y ends unless told otherwise.
        plane_y_to: Option<f64> = None,
            Info::new("", "", "where a plane's y ends by default (plane_y's unit)").range(STUDY);
        /// A run whose |y|₁ exceeds this (in b_c) has diverged.
        divergence_bound: f64 = 1e6,
            Info::new("", "b_c", "|y|₁ beyond which a run has diverged").range(Range::positive(1e12));
    }
}
