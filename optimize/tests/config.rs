//! Methods are configurable as data: `method = "..."` beside the parameters, defaults for what is
//! left out, unknown fields rejected, and everything round-trips.

use polyroll_optimize::{
    Budget, CmaesParams, FgaParams, GaParams, HybridParams, Method, NelderMeadParams, ParentPool,
    RunSettings, Selection,
};

#[test]
fn every_method_round_trips_through_json() {
    let methods = [
        Method::Ga(GaParams {
            parents: ParentPool::CurrentPopulationRows,
            ..GaParams::report()
        }),
        Method::Fga(FgaParams {
            selection: Selection::Roulette,
            ..FgaParams::default()
        }),
        Method::Cmaes(CmaesParams {
            population: Some(20),
            initial_mean: Some(vec![0.25, 0.75]),
            ..CmaesParams::default()
        }),
        Method::NelderMead(NelderMeadParams::default()),
        Method::Hybrid(HybridParams::default()),
    ];
    for method in methods {
        let json = serde_json::to_string(&method).unwrap();
        assert!(
            json.contains(&format!("\"method\":\"{}\"", method.name())),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<Method>(&json).unwrap(), method);
    }
}

#[test]
fn left_out_parameters_take_their_defaults() {
    let m: Method = serde_json::from_str(r#"{"method": "fga", "population": 50}"#).unwrap();
    assert_eq!(
        m,
        Method::Fga(FgaParams {
            population: 50,
            ..FgaParams::default()
        })
    );
    let m: Method = serde_json::from_str(
        r#"{"method": "fga", "selection": {"kind": "tournament", "size": 4}}"#,
    )
    .unwrap();
    assert!(matches!(m, Method::Fga(p) if p.selection == Selection::Tournament { size: 4 }));
    let m: Method = serde_json::from_str(r#"{"method": "ga"}"#).unwrap();
    assert_eq!(m, Method::Ga(GaParams::report()));
    let h: Method = serde_json::from_str(
        r#"{"method": "hybrid", "global": {"method": "fga"}, "global_generations": 5,
            "local": {"method": "cmaes", "sigma0": 0.05}}"#,
    )
    .unwrap();
    assert!(matches!(h, Method::Hybrid(p) if p.global_generations == Some(5)));
}

#[test]
fn unknown_fields_and_methods_are_rejected() {
    let typo = serde_json::from_str::<Method>(r#"{"method": "fga", "populaton": 50}"#);
    assert!(typo.unwrap_err().to_string().contains("populaton"));
    let unknown = serde_json::from_str::<Method>(r#"{"method": "simulated-annealing"}"#);
    assert!(unknown.is_err());
}

#[test]
fn settings_round_trip() {
    let s = RunSettings::new(9, Budget::evaluations(1000).with_target(0.2)).with_penalty(-5.0);
    let json = serde_json::to_string(&s).unwrap();
    assert_eq!(serde_json::from_str::<RunSettings>(&json).unwrap(), s);
    let minimal: RunSettings =
        serde_json::from_str(r#"{"seed": 1, "budget": {"max_generations": 50}}"#).unwrap();
    assert_eq!(minimal, RunSettings::new(1, Budget::generations(50)));
}
