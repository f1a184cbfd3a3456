//! The corrected analytical model against the closed forms of `docs/physics.md`, and the
//! faithful port against the corrected physics in consistent units.
//!
//! Prisms of edge l: e_x = l/2, r_i = l/(2 tan(pi/n)), R = l/(2 sin(pi/n)).

use std::f64::consts::PI;

use polyroll_model::analytic::closed_form::{
    critical_acceleration_centred, critical_amplitude_horizontal, energy_barrier,
    eq7b_printed_normal_force, linear_moment_back, linear_moment_front, min_normal_force,
    no_slip_normal_force, onset_friction, static_tip_limit_x,
};
use polyroll_model::analytic::faithful::G_LISTING;
use polyroll_model::analytic::{
    CorrectedInputs, CorrectedModel, NormalForceModel, SingleValueInputs, TipGeometry,
    evaluate_corrected, find_vars, rolling_check_general, series_csv, single_value,
};

const EDGE: f64 = 0.25;
const MF: f64 = 0.69;
const MM: f64 = 1.0;

fn prism(n: u32, l: f64) -> TipGeometry {
    let a = PI / f64::from(n);
    TipGeometry::new(l / 2.0, -l / 2.0, l / (2.0 * a.tan()), l / (2.0 * a.sin())).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

/// (a) M_E(t) from Eq. 1c (corrected) equals the affine closed form in q at every t, with and
/// without the sag, for a general ellipse and an off-centre rest point; M_B likewise.
#[test]
fn moment_about_each_edge_is_affine_in_the_oscillation() {
    for n in [4, 6, 8] {
        let geometry = prism(n, EDGE);
        for include_sag in [true, false] {
            let inputs = CorrectedInputs {
                r1: 0.05,
                r2: 0.02,
                phi: 0.4,
                include_sag,
                ..CorrectedInputs::new(MF, MM, [0.012, -0.03], 12.0, 0.7)
            };
            let model = CorrectedModel::new(geometry, inputs).unwrap();
            for k in 0..17 {
                let t = model.period() * f64::from(k) / 17.0 + 0.003;
                let st = model.instant(t);
                let front = linear_moment_front(&geometry, &inputs, st.q);
                let back = linear_moment_back(&geometry, &inputs, st.q);
                assert!(
                    close(st.moment_front, front, 1e-13),
                    "n={n} t={t}: {} vs {front}",
                    st.moment_front
                );
                assert!(close(st.moment_back, back, 1e-13));
            }
            // Affine: the moment at the mean of two states is the mean of their moments.
            let (s1, s2) = (model.instant(0.01), model.instant(0.2));
            let mid = [(s1.q[0] + s2.q[0]) / 2.0, (s1.q[1] + s2.q[1]) / 2.0];
            let m_mid = linear_moment_front(&geometry, &inputs, mid);
            assert!(close(
                m_mid,
                (s1.moment_front + s2.moment_front) / 2.0,
                1e-13
            ));
        }
    }
}

/// (b) A horizontal drive just below A_f never tips the frame (min M_E > 0), just above it does
/// (min M_E < 0), for n = 4, 6, 8, several w and rest points.
#[test]
fn horizontal_drive_tips_exactly_above_the_critical_amplitude() {
    let rest_points = [[0.0, 0.0], [0.01, -0.02], [-0.015, 0.01]];
    for n in [4, 6, 8] {
        let geometry = prism(n, EDGE);
        for omega in [9.0, 11.5, 15.0, 20.0] {
            for rest in rest_points {
                let base = CorrectedInputs::new(MF, MM, rest, omega, 0.7);
                let a_f = critical_amplitude_horizontal(&geometry, &base);
                let expected = 9.81 * ((MF + MM) * geometry.front_x - MM * rest[0])
                    / (MM * omega * omega * (geometry.inradius + rest[1]));
                assert!(close(a_f, expected, 1e-14));
                for (factor, tips) in [(1.0 - 1e-6, false), (1.0 + 1e-6, true)] {
                    let inputs = CorrectedInputs {
                        r1: a_f * factor,
                        ..base
                    };
                    let r = evaluate_corrected(geometry, inputs).unwrap();
                    assert_eq!(
                        r.min_moment_front < 0.0,
                        tips,
                        "n={n} w={omega} d={rest:?} A={factor} A_f: min M_E = {}",
                        r.min_moment_front
                    );
                    assert_eq!(r.tips_forward, tips);
                    assert_eq!(r.onset_index.is_some(), tips);
                    assert_eq!(r.critical_amplitude_horizontal, a_f);
                }
            }
        }
    }
}

/// (c) At the onset of a centred horizontal drive (A = A_f, t = 0) the moment vanishes and the
/// friction needed is e_x / r_i = tan(pi/n); with a little less friction the frame slides.
#[test]
fn friction_needed_at_onset_is_tan_pi_over_n() {
    for n in [4, 6, 8] {
        let geometry = prism(n, EDGE);
        for omega in [9.0, 11.5, 15.0] {
            let base = CorrectedInputs::new(MF, MM, [0.0, 0.0], omega, 0.7);
            let a_f = critical_amplitude_horizontal(&geometry, &base);
            let inputs = CorrectedInputs { r1: a_f, ..base };
            let model = CorrectedModel::new(geometry, inputs).unwrap();
            let onset = model.instant(0.0);
            let mu_star = (PI / f64::from(n)).tan();
            assert!(close(onset_friction(&geometry), mu_star, 1e-14));
            assert!(
                close(onset.mu_needed, mu_star, 1e-13),
                "{}",
                onset.mu_needed
            );
            assert!(onset.moment_front.abs() < 1e-12, "{}", onset.moment_front);
            // The critical acceleration is independent of w.
            let a_crit = critical_acceleration_centred(&geometry, &inputs);
            assert!(close(-onset.a[0], a_crit, 1e-13));
            assert!(close(a_crit, 9.81 * (1.0 + MF / MM) * mu_star, 1e-14));
            // Just above onset with mu slightly below mu*: tips, but the edge slides first.
            let above = CorrectedInputs {
                r1: a_f * 1.001,
                mu: mu_star * 0.99,
                ..base
            };
            let r = evaluate_corrected(geometry, above).unwrap();
            assert!(r.tips_forward && r.slips && r.friction_check < 0.0);
            // A centred horizontal drive is symmetric: above A_f it tips the frame backward as
            // much as forward, so Eq. 9 scores it 0.
            assert!(r.tips_backward);
            assert!(r.tip_check.abs() < 1e-9, "{}", r.tip_check);
        }
    }
}

/// (d) A mass held still tips the frame iff p_x > e_x M / m_m.
#[test]
fn static_tip_limit() {
    for n in [4, 6, 8] {
        let geometry = prism(n, EDGE);
        for (mf, mm) in [(0.69, 1.0), (1.0, 0.5), (0.3, 1.5)] {
            let limit = static_tip_limit_x(geometry.front_x, mf, mm);
            assert!(close(limit, geometry.front_x * (mf + mm) / mm, 1e-15));
            for (factor, tips) in [(1.0 - 1e-9, false), (1.0 + 1e-9, true)] {
                for y in [-0.05, 0.0, 0.04] {
                    let inputs = CorrectedInputs::new(mf, mm, [limit * factor, y], 11.5, 0.7);
                    let r = evaluate_corrected(geometry, inputs).unwrap();
                    assert_eq!(r.tips_forward, tips, "n={n} mf={mf} mm={mm} y={y}");
                    assert_eq!(r.static_tip_limit_x, limit);
                    // Held still: the centre of pressure sits at the combined centre of mass.
                    let com_x = mm * limit * factor / (mf + mm);
                    assert!(close(r.series.centre_of_pressure_x[0], com_x, 1e-12));
                }
            }
        }
    }
}

/// (e) The printed Eq. 7b differs from the corrected one; the MATLAB listing computes the
/// corrected one. Compared in the listing's units (unit edge): the faithful single-value
/// `mu_needed` (unclipped), `mef` and `meb` against the corrected model at the same instants.
#[test]
fn printed_eq7b_is_wrong_and_the_listing_computes_the_corrected_physics() {
    // The numbers: the report's masses, the mass accelerating up at 5 m/s^2, then down.
    let (g, mf, mm) = (9.81, 0.69, 1.0);
    let up = no_slip_normal_force(mf, mm, g, 5.0);
    let printed_up = eq7b_printed_normal_force(mm, g, 5.0);
    assert!(close(up, 1.69 * 9.81 + 5.0, 1e-15)); // 21.5789 N
    assert!(close(printed_up, 2.0 * 9.81 - 5.0, 1e-15)); // 14.62 N
    let down = no_slip_normal_force(mf, mm, g, -5.0);
    let printed_down = eq7b_printed_normal_force(mm, g, -5.0);
    assert!(close(down, 11.5789, 1e-12) && close(printed_down, 24.62, 1e-12));
    eprintln!(
        "Eq. 7b normal force, a_y = +5: corrected {up:.4} N, printed {printed_up:.4} N; \
         a_y = -5: corrected {down:.4} N, printed {printed_down:.4} N"
    );

    // The listing's single-value case in consistent units.
    let f = single_value(&SingleValueInputs::report()).unwrap();
    let e = f.geometry.ef;
    let geometry = TipGeometry::new(e[0], f.geometry.eb[0], -e[1], e[0].hypot(e[1])).unwrap();
    let inputs = CorrectedInputs {
        r1: f.r1,
        r2: f.r2,
        phi: 0.17,
        // The listing's po already includes the sag (po = po*ri - g/omega^2).
        include_sag: false,
        ..CorrectedInputs::new(0.69, 1.0, [f.po[0], f.po[1]], 11.5, 0.5)
    };
    assert_eq!(G_LISTING[1], inputs.gravity);
    let model = CorrectedModel::new(geometry, inputs).unwrap();
    let mut largest_printed_gap: f64 = 0.0;
    for (i, &t) in f.series.t.iter().enumerate() {
        let st = model.instant(t);
        assert!(close(st.mu_needed, f.series.mu_needed[i], 1e-12), "t = {t}");
        assert!(close(-st.moment_front, f.series.mef[i], 1e-12));
        assert!(close(st.moment_back, f.series.meb[i], 1e-12));
        assert!(close(st.f_up, f.series.f_up[i], 1e-12));
        let printed_mu = st.f_side / eq7b_printed_normal_force(MM, 9.81, st.a[1]);
        largest_printed_gap = largest_printed_gap.max((printed_mu - st.mu_needed).abs());
    }
    assert!(largest_printed_gap > 0.5, "{largest_printed_gap}");

    // rolling_check_general (Eq. 10a at 1 % of the weight) against the Eq. 10a option.
    let genes = [0.5; 12];
    let v = find_vars(&genes);
    let r = rolling_check_general(&genes).unwrap();
    let geometry = TipGeometry::new(0.5, -0.5, v.ri, 0.5_f64.hypot(v.ri)).unwrap();
    let inputs = CorrectedInputs {
        r1: v.r[0],
        r2: v.r[1],
        phi: v.phi,
        include_sag: false,
        normal_force: NormalForceModel::LISTING_EQ10A,
        ..CorrectedInputs::new(v.mf, v.mm, [v.po[0], v.po[1]], v.omega, v.mu)
    };
    let model = CorrectedModel::new(geometry, inputs).unwrap();
    for (i, &t) in r.series.t.iter().enumerate() {
        let st = model.instant(t);
        assert!(close(st.mu_needed, r.series.mu_needed[i], 1e-12), "t = {t}");
    }
    // On the corrected model's own grid the checks agree to the grid resolution.
    let c = model.evaluate();
    assert!(close(c.max_forward_tip_moment, r.maxf, 1e-4));
    assert!(close(c.max_mu_needed, r.mu_needed_max, 1e-3));
}

/// (f) The energy barrier of an octagon, M g (R - r_i) = M g (l/2) tan(pi/16), against the
/// listing's m_f g (ro - ri) with mixed units.
#[test]
fn octagon_energy_barrier() {
    let geometry = prism(8, EDGE);
    let inputs = CorrectedInputs::new(MF, MM, [0.0, 0.0], 11.5, 0.7);
    let r = evaluate_corrected(geometry, inputs).unwrap();
    let closed = (MF + MM) * 9.81 * EDGE / 2.0 * (PI / 16.0).tan();
    assert!(
        close(r.energy_barrier, closed, 1e-14),
        "{}",
        r.energy_barrier
    );
    assert!(close(
        energy_barrier(&geometry, MF + MM, 9.81),
        closed,
        1e-14
    ));
    assert!((closed - 0.41222).abs() < 1e-4, "{closed}");
    // Unit edge, the listing's frame: 1.649 J against the listing's 0.0437 J.
    let unit = prism(8, 1.0);
    let unit_barrier = energy_barrier(&unit, MF + MM, 9.81);
    let listing = single_value(&SingleValueInputs::report()).unwrap().delta_ef;
    assert!(close(unit_barrier, 4.0 * closed, 1e-14));
    assert!(unit_barrier / listing > 37.0);
    eprintln!(
        "octagon barrier: l = 0.25 m: {closed:.5} J, unit edge: {unit_barrier:.5} J; listing deltaEf {listing:.5} J"
    );
}

/// No hop while M g - m_m w^2 A_y > 0, against the sampled minimum of N.
#[test]
fn normal_force_minimum_matches_closed_form() {
    let geometry = prism(6, EDGE);
    for phi in [0.0, 0.3, PI / 2.0, 2.0] {
        let inputs = CorrectedInputs {
            r1: 0.05,
            r2: 0.03,
            phi,
            samples_per_period: 20_000,
            ..CorrectedInputs::new(MF, MM, [0.0, 0.0], 14.0, 0.7)
        };
        let r = evaluate_corrected(geometry, inputs).unwrap();
        let closed = min_normal_force(&inputs);
        assert!((r.min_normal_force - closed).abs() < 1e-6 * closed.abs().max(1.0));
        assert_eq!(r.lifts_off, closed <= 0.0);
    }
}

/// The corrected report's CSV has the listing's column convention.
#[test]
fn corrected_series_csv_uses_the_listing_signs() {
    let geometry = prism(8, EDGE);
    let inputs = CorrectedInputs {
        r1: 0.04,
        ..CorrectedInputs::new(MF, MM, [0.0, 0.0], 11.5, 0.7)
    };
    let r = evaluate_corrected(geometry, inputs).unwrap();
    let text = series_csv(&r);
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first[1], -r.series.moment_front[0]);
    assert_eq!(first[2], r.series.moment_back[0]);
    assert_eq!(text.lines().count(), 721);
}
