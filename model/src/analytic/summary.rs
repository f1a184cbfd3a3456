//! The analytical model's results as the JSON objects `polyroll analyze --json` prints (and
//! `polyroll.analyze` returns): the figures of each report, units in the keys.

use super::corrected::CorrectedReport;
use super::faithful::{GeneralReport, SingleValueReport};
use serde_json::{Value, json};

/// `rolling_check_general` of 12 genes (`analyze --seed-genes`).
pub fn general_json(r: &GeneralReport) -> Value {
    json!({
        "work": r.work, "idealness": r.idealness, "fitness": r.fitness,
        "tip_check": r.tip_check, "friction_check": r.friction_check,
        "mu_needed_max": r.mu_needed_max, "maxf": r.maxf, "maxb": r.maxb, "ampf": r.ampf,
    })
}

/// The single-value MATLAB listing on a design (`analyze --faithful`).
pub fn single_value_json(r: &SingleValueReport) -> Value {
    json!({
        "mode": "faithful",
        "forward_moment_max": r.forward_moment_max,
        "backward_moment_max": r.backward_moment_max,
        "tip_check": r.tip_check,
        "max_mu_needed": r.max_mu_needed,
        "friction_check": r.friction_check,
        "work": r.work,
        "delta_em_j": r.delta_em,
        "delta_ef_j": r.delta_ef,
        "energy_check": if r.energy_check_works { "works" } else { "does not work" },
        "ro": r.ro, "po": r.po, "r1": r.r1, "r2": r.r2, "k": r.k,
    })
}

/// The corrected model on a design (`analyze`).
pub fn corrected_json(r: &CorrectedReport) -> Value {
    json!({
        "mode": "corrected",
        "min_moment_front_nm": r.min_moment_front,
        "max_moment_back_nm": r.max_moment_back,
        "tip_check": r.tip_check,
        "max_mu_needed": r.max_mu_needed,
        "friction_check": r.friction_check,
        "work": r.work,
        "min_normal_force_n": r.min_normal_force,
        "lifts_off": r.lifts_off,
        "tips_forward": r.tips_forward,
        "tips_backward": r.tips_backward,
        "slips": r.slips,
        "energy_barrier_j": r.energy_barrier,
        "delta_em_j": r.delta_em,
        "oscillator_energy_j": r.oscillator_energy,
        "energy_check_works": r.energy_check_works,
        "static_tip_limit_x_m": r.static_tip_limit_x,
        "critical_amplitude_horizontal_m": r.critical_amplitude_horizontal,
        "onset_friction": r.onset_friction,
        "idealness": r.idealness,
        "fitness": r.fitness,
    })
}
