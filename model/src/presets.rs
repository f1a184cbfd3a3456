//! Built-in presets, embedded in the binary: TOML files in `model/presets/`.

use crate::config::{Config, from_toml_str};
use crate::error::ModelError;

/// (name, one-line description, TOML text) of every preset.
pub const PRESETS: [(&str, &str, &str); 7] = [
    (
        "seed-octagon-table4",
        "the report's fittest octagon (Table 4) as its C++ listing decodes it",
        include_str!("../presets/seed-octagon-table4.toml"),
    ),
    (
        "seed-icosahedron-manual",
        "the report's manual icosahedron test (C++ listing values)",
        include_str!("../presets/seed-icosahedron-manual.toml"),
    ),
    (
        "seed-matlab-single",
        "the inputs of the report's single-value MATLAB listing",
        include_str!("../presets/seed-matlab-single.toml"),
    ),
    (
        "prototype-icosahedron",
        "the report's prototype: 12 strings with 0.7 lb/in springs, 12 AX-12+ servos",
        include_str!("../presets/prototype-icosahedron.toml"),
    ),
    (
        "octagon-rolling",
        "an octagon gait that rolls forward (face-referenced drive)",
        include_str!("../presets/octagon-rolling.toml"),
    ),
    (
        "icosahedron-rolling",
        "an icosahedron gait that rolls along +x (heading-referenced drive)",
        include_str!("../presets/icosahedron-rolling.toml"),
    ),
    (
        "prototype-rolling",
        "the prototype rolling open loop: AX-18A servos, 95 mm pulleys, damped strings",
        include_str!("../presets/prototype-rolling.toml"),
    ),
];

/// The TOML text of preset `name`.
pub fn preset_text(name: &str) -> Result<&'static str, ModelError> {
    PRESETS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, t)| *t)
        .ok_or_else(|| {
            let names: Vec<&str> = PRESETS.iter().map(|(n, _, _)| *n).collect();
            ModelError::range("--preset", name, names.join(" | "))
        })
}

/// Preset `name` with `overrides` applied, validated.
pub fn preset(name: &str, overrides: &[String]) -> Result<Config, ModelError> {
    from_toml_str(preset_text(name)?, overrides)
        .map_err(|e| ModelError::Config(format!("preset {name}: {e}")))
}
