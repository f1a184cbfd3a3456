//! The energy ledger of a passive prism rolling down a slope (the rimless wheel), split per
//! face into the smooth pivot phases, the impacts and the integrator's remainder, at several
//! steps, against the closed forms:
//!
//!     cargo run --release -p polyroll-model --example pivot_ledger -- [sides] [slope_deg] [scheme]
//!
//! Columns: the steady speed's error against l / T; the impact ratio w+/w- = sqrt(T+/T-) of
//! the localised impacts against eta; per face (J): the contact work at the impacts (for the
//! Euler scheme, which does not localise them: in the steps whose normal impulse exceeds
//! 2 m g h), the
//! plastic-impact closed form T- (1 - eta^2) for the same pre-impact energy, the contact work
//! in the smooth phases, and the remainder (energy change not explained by any work).
use polyroll_model::Robot;
use polyroll_model::validate::closed_form::RimlessWheel;
use polyroll_model::validate::probe::Probe;
use polyroll_model::validate::scenes::{self, Frame};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let sides: usize = args.get(1).map_or(Ok(8), |s| s.parse())?;
    let slope: f64 = args.get(2).map_or(Ok(10.0), |s| s.parse())?;
    let scheme = args.get(3).cloned().unwrap_or_else(|| "midpoint".into());
    let edge = 0.2;
    let wheel = RimlessWheel {
        sides,
        edge_length: edge,
    };
    let cycle = wheel
        .steady_cycle(slope.to_radians())
        .ok_or("no steady cycle")?;
    let eta = wheel.impact_ratio();
    println!(
        "n = {sides}, slope {slope} deg, {scheme}: v = {:.5} m/s, eta = {eta:.5} (closed forms)",
        cycle.speed
    );
    println!("h (s)     speed err %   eta_sim   impact J   closed J   smooth J   remainder J");
    for h in [4e-3, 2e-3, 1e-3, 5e-4, 1.0 / 60.0] {
        let frame = Frame::prism(sides, edge);
        let mut c = scenes::passive(frame, 1.0, slope, 1.2, 30.0);
        scenes::set_pivoting(&mut c, &frame.geometry()?, cycle.w_after);
        c.sim.dt = h;
        c.sim.scheme = scheme.clone();
        let robot = Robot::build(&c)?;
        let probe = Probe::new(&robot);
        let mut world = Probe::world(&robot)?;
        let mut face = robot.geometry.bottom_face();
        let mut changes: Vec<(f64, f64)> = Vec::new();
        let (mut impact, mut closed, mut smooth, mut remainder) = (0.0, 0.0, 0.0, 0.0);
        let mut ratios = Vec::new();
        let mut e_prev = world.energy().total();
        let mut in_impact = false;
        let mut t_before = 0.0;
        while changes.len() < 26 && world.state().time < 30.0 {
            let kinetic_before = world.energy().kinetic;
            let st = *world.step(h)?;
            let e = world.energy().total();
            if changes.len() >= 6 {
                // Without localisation (the Euler scheme) an impact is a step whose normal
                // impulse exceeds twice the weight's, 2 m g h.
                let unlocalised = st.impacts == 0 && world.step_normal_impulse() > 2.0 * 9.81 * h;
                let at_impact = if unlocalised {
                    st.contact_work
                } else {
                    st.impact_work
                };
                impact += at_impact;
                smooth += st.contact_work - at_impact;
                // An unlocalised impact may spread over consecutive steps: T- is the kinetic
                // energy before the first, T+ after the last.
                if unlocalised && !in_impact {
                    t_before = kinetic_before;
                }
                if !unlocalised && in_impact {
                    ratios.push((kinetic_before / t_before).sqrt());
                    closed -= t_before * (1.0 - eta * eta);
                }
                in_impact = unlocalised;
                if st.impacts > 0 {
                    let [before, after] = st.impact_kinetic;
                    ratios.push((after / before).sqrt());
                    closed -= before * (1.0 - eta * eta);
                }
                remainder += e - e_prev - st.contact_work - st.applied_work;
            }
            e_prev = e;
            let s = world.state();
            let f = robot
                .geometry
                .face_index(s.bodies[robot.frame.0].orientation, robot.ground_normal);
            if f != face {
                face = f;
                changes.push((s.time, probe.along_slope(s).0));
            }
        }
        let faces = changes.len().saturating_sub(7).max(1) as f64;
        let (t0, x0) = changes[6];
        let (t1, x1) = changes[changes.len() - 1];
        let speed = (x1 - x0) / (t1 - t0);
        let eta_sim = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
        println!(
            "{h:.5}  {:>11.2e}   {eta_sim:.5}   {:>8.5}   {:>8.5}   {:>8.5}   {:>10.2e}",
            100.0 * (speed / cycle.speed - 1.0),
            impact / faces,
            closed / faces,
            smooth / faces,
            remainder / faces
        );
    }
    Ok(())
}
