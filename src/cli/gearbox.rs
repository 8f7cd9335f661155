//! `geardyn info --gearbox FILE`: a gearbox's meshes (geometry and ISO 6336-1 stiffness) and
//! its rotors with their speeds (docs/model.md §13–§14), or the same as JSON.

use std::path::Path;

use geardyn::gearbox::{Gearbox, Report, Rotors};

use super::{Failure, out};

/// Prints the report of the gearbox in `path`.
///
/// # Errors
/// An unreadable file or a fault of the gearbox (one line naming the file and the key), a
/// closed standard output.
pub fn info(path: &Path, json: bool) -> Result<(), Failure> {
    let fault = |e: &dyn std::fmt::Display| Failure::Input(format!("{}: {e}", path.display()));
    let text = std::fs::read_to_string(path).map_err(|e| fault(&e))?;
    let gearbox = Gearbox::from_toml(&text).map_err(|e| fault(&e))?;
    let rotors = Rotors::of(&gearbox).map_err(|e| fault(&e))?;
    let report = Report::of(&gearbox, &rotors);
    if json {
        let text = serde_json::to_string_pretty(&report).map_err(anyhow::Error::from)?;
        return out::line(format_args!("{text}"));
    }
    let mm = |pair: [f64; 2]| format!("{:.3}, {:.3} mm", pair[0] * 1e3, pair[1] * 1e3);
    for (k, m) in report.meshes.iter().enumerate() {
        out::line(format_args!(
            "mesh {k}: {} ({} teeth) with {} ({} teeth): a_w = {:.3} mm, ε_α = {:.4}, ε_β = {:.4}",
            m.gears[0],
            m.teeth[0],
            m.gears[1],
            m.teeth[1],
            m.centre_distance_m * 1e3,
            m.transverse_contact_ratio,
            m.overlap_ratio
        ))?;
        out::line(format_args!(
            "  d = {}; d_b = {}; d_a = {}",
            mm(m.reference_diameter_m),
            mm(m.base_diameter_m),
            mm(m.tip_diameter_m)
        ))?;
        let harmonics: Vec<String> = m
            .stiffness_harmonics_n_per_m
            .iter()
            .map(|k| format!("{k:.3e}"))
            .collect();
        out::line(format_args!(
            "  c′ = {:.3} N/(mm µm), c_γα = {:.3} N/(mm µm){}; k_m = {:.4e} N/m, k_1…k_{} = {} N/m",
            m.single_stiffness,
            m.mesh_stiffness,
            if m.in_fit {
                ""
            } else {
                " (outside the fit of ISO 6336-1's q′)"
            },
            m.mean_stiffness_n_per_m,
            harmonics.len(),
            harmonics.join(", ")
        ))?;
    }
    let speeds: Vec<String> = report
        .rotors
        .iter()
        .map(|r| format!("{} {:.5}", r.name, r.speed_ratio))
        .collect();
    out::line(format_args!(
        "rotors, speed per input speed: {}",
        speeds.join(", ")
    ))?;
    let modes: Vec<String> = (report.modes.iter())
        .map(|m| {
            format!(
                "{:.1} Hz ({})",
                m.frequency_hz,
                report.coordinates[m.dominant()]
            )
        })
        .collect();
    out::line(format_args!(
        "natural frequencies (the coordinate moving most): {}",
        modes.join(", ")
    ))
}
