//! The smallest hardware change that makes the prototype roll: the same search of its open-loop
//! gait (the `prototype` objective, servos in the loop, worst case over `[robust]`) repeated on
//! variants of the hardware, one change at a time: the pulley (string length to horn angle),
//! the supply voltage, the springs, the moving mass and the servo. A last row replaces the
//! servos by ideal ones (the `robust` objective on the same strings: lengths set exactly, no
//! speed or torque limit): no change to the servos can do better than it.
//!
//! (design, variants, method, settings) => per variant: the best worst-case fitness, its drive
//!
//! A run that rolls in the `prototype` sense (at least 10 net faces forward in 30 s with no hop
//! and no slip) scores at least 20 net faces per minute; a design that does not move scores 0.

use crate::error::{OptimizeError, Result};
use crate::methods::Method;
use crate::objectives::{PrototypeHardware, SimObjective, SimScore, default_prototype_genes};
use crate::run::optimize;
use crate::settings::RunSettings;
use polyroll_hardware::{ServoSpec, StringMapping};
use polyroll_model::Config;

/// The fitness from which a worst case rolls: 10 net faces in 30 s = 20 a minute.
pub const ROLLING_FITNESS: f64 = 20.0;

/// One hardware variant: what changes, as configuration overrides and servo hardware.
#[derive(Debug, Clone)]
pub struct HardwareVariant {
    /// Short name (the CSV's key).
    pub name: String,
    /// The change, in words with its figures.
    pub change: String,
    /// Overrides of the design (`key=value`).
    pub overrides: Vec<String>,
    /// The servos and mapping; None: ideal servos (the drive's own string lengths).
    pub hardware: Option<PrototypeHardware>,
}

/// The outcome of one variant's search.
#[derive(Debug, Clone)]
pub struct HardwareRow {
    /// The variant's name.
    pub name: String,
    /// Its change.
    pub change: String,
    /// The best worst-case fitness found.
    pub best_fitness: f64,
    /// Its genes, decoded: (config path, value).
    pub best_params: Vec<(String, f64)>,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Wall time of the search, s.
    pub wall_s: f64,
}

impl HardwareRow {
    /// Whether the best worst case rolls (fitness >= [`ROLLING_FITNESS`]).
    pub fn rolls(&self) -> bool {
        self.best_fitness >= ROLLING_FITNESS
    }
}

/// The prototype's variants for a design whose strings have `stiffness` N/m and whose moving
/// mass is `mass` kg: as built (AX-12+ at 11.1 V, Eq. 13's 0.09 m over the horn's 300 deg, i.e.
/// a 17.2 mm pulley), pulleys of 25, 35 and 50 mm, 12 V, springs twice and half as stiff, the
/// moving mass 20 % lighter, an AX-18A, an MX-28, and ideal servos.
pub fn prototype_variants(stiffness: f64, mass: f64) -> Result<Vec<HardwareVariant>> {
    let hw = |servo: ServoSpec, mapping: StringMapping| {
        Some(PrototypeHardware {
            servo,
            mapping,
            ..PrototypeHardware::default()
        })
    };
    let err = |e: polyroll_hardware::HardwareError| OptimizeError::Run(e.to_string());
    let (ax12, eq13) = (ServoSpec::ax12(), StringMapping::ReportEq13);
    let mut v = vec![HardwareVariant {
        name: "as-built".into(),
        change: "none: AX-12+ at 11.1 V, Eq. 13 (17.2 mm pulley)".into(),
        overrides: vec![],
        hardware: hw(ax12, eq13),
    }];
    for mm in [25.0, 35.0, 50.0] {
        v.push(HardwareVariant {
            name: format!("pulley-{mm:.0}mm"),
            change: format!("pulley radius {mm:.0} mm"),
            overrides: vec![],
            hardware: hw(ax12, StringMapping::pulley(mm / 1000.0).map_err(err)?),
        });
    }
    v.push(HardwareVariant {
        name: "12V".into(),
        change: "supply 12 V (the AX-12+'s highest)".into(),
        overrides: vec![],
        hardware: hw(ax12.with_supply_voltage(12.0).map_err(err)?, eq13),
    });
    for (name, scale) in [("springs-x2", 2.0), ("springs-x0.5", 0.5)] {
        v.push(HardwareVariant {
            name: name.into(),
            change: format!("spring stiffness {:.1} N/m", scale * stiffness),
            overrides: vec![format!(
                "mass.strings.spring_stiffness={}",
                scale * stiffness
            )],
            hardware: hw(ax12, eq13),
        });
    }
    v.push(HardwareVariant {
        name: "mass-0.8".into(),
        change: format!("moving mass {:.3} kg (-20 %)", 0.8 * mass),
        overrides: vec![format!("mass.mass={}", 0.8 * mass)],
        hardware: hw(ax12, eq13),
    });
    for (name, label) in [("ax18a", "AX-18A"), ("mx28", "MX-28")] {
        v.push(HardwareVariant {
            name: name.into(),
            change: format!("servo {label} at 11.1 V"),
            overrides: vec![],
            hardware: hw(ServoSpec::named(name).map_err(err)?, eq13),
        });
    }
    v.push(HardwareVariant {
        name: "ideal-servos".into(),
        change: "ideal servos: string lengths set exactly, no speed or torque limit".into(),
        overrides: vec![],
        hardware: None,
    });
    Ok(v)
}

/// The objective of `variant` on `base` over the prototype's default genes.
pub fn variant_objective(base: &Config, variant: &HardwareVariant) -> Result<SimObjective> {
    let config = polyroll_model::config::from_toml_str(&base.to_toml(), &variant.overrides)
        .map_err(|e| OptimizeError::Run(format!("variant {}: {e}", variant.name)))?;
    let robust = config.robust.clone().unwrap_or_default();
    let score = match &variant.hardware {
        Some(hw) => SimScore::Prototype(robust, hw.clone()),
        None => SimScore::Robust(robust),
    };
    Ok(SimObjective::new(config, default_prototype_genes(), score))
}

/// Runs the search of every variant (`method`, `settings`: the same seed and budget each),
/// calling `done` after each with its index and row.
pub fn sweep(
    base: &Config,
    variants: &[HardwareVariant],
    method: &Method,
    settings: &RunSettings,
    mut done: impl FnMut(usize, &HardwareRow),
) -> Result<Vec<HardwareRow>> {
    let mut rows = Vec::with_capacity(variants.len());
    for (i, variant) in variants.iter().enumerate() {
        let objective = variant_objective(base, variant)?;
        let result = optimize(&objective, method.clone(), settings.clone())?;
        let best_params = objective.params(&result.best_genes);
        let row = HardwareRow {
            name: variant.name.clone(),
            change: variant.change.clone(),
            best_fitness: result.best_fitness,
            best_params,
            evaluations: result.evaluations,
            wall_s: result.wall_s,
        };
        done(i, &row);
        rows.push(row);
    }
    Ok(rows)
}

/// The rows as CSV: name, change, best worst-case fitness, rolls, evaluations, wall s, then the
/// best drive's values (one column per gene).
pub fn rows_csv(rows: &[HardwareRow]) -> String {
    let genes: Vec<&str> = rows
        .first()
        .map(|r| r.best_params.iter().map(|(k, _)| k.as_str()).collect())
        .unwrap_or_default();
    let mut out = format!(
        "variant,change,best_worst_case_fitness,rolls,evaluations,wall_s,{}\n",
        genes.join(",")
    );
    for r in rows {
        let values: Vec<String> = r.best_params.iter().map(|(_, v)| v.to_string()).collect();
        out.push_str(&format!(
            "{},\"{}\",{},{},{},{},{}\n",
            r.name,
            r.change.replace('"', "'"),
            r.best_fitness,
            r.rolls(),
            r.evaluations,
            r.wall_s,
            values.join(",")
        ));
    }
    out
}
