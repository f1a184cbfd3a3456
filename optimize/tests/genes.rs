//! Genes map [0, 1] onto physical values linearly (the report's `find_vars`), integers by equal
//! bins, fixed parameters by lo = hi; the mapping round-trips.

use polyroll_optimize::{Bounds, GeneKind, GeneSpec};

fn report_like() -> Bounds {
    // A few of the report's analytical ranges (MATLAB find_vars, last column of Table 3).
    Bounds::new(vec![
        GeneSpec::new("mf", 0.7, 0.74, "kg"),
        GeneSpec::new("l", 0.25, 0.25, "m"),
        GeneSpec::integer("n", 6, 10),
        GeneSpec::new("omega", 11.5, 13.0, "rad/s"),
    ])
    .unwrap()
}

#[test]
fn decode_is_linear_and_fixed_genes_stay_fixed() {
    let b = report_like();
    let x = b.decode(&[0.5, 0.3, 0.0, 1.0]).unwrap();
    assert!((x[0] - 0.72).abs() < 1e-15);
    assert_eq!(x[1], 0.25);
    assert_eq!(x[2], 6.0);
    assert_eq!(x[3], 13.0);
    assert!(b.genes()[1].is_fixed());
    assert_eq!(b.index_of("omega"), Some(3));
    let named = b.decode_named(&[0.0, 0.0, 0.0, 0.0]).unwrap();
    assert_eq!(named[3], ("omega", 11.5));
}

#[test]
fn integer_genes_have_equal_bins() {
    let n = GeneSpec::integer("n", 6, 10);
    assert_eq!(n.kind, GeneKind::Integer);
    let mut counts = [0usize; 5];
    for i in 0..1000 {
        let g = (i as f64 + 0.5) / 1000.0;
        counts[(n.decode(g) - 6.0) as usize] += 1;
    }
    assert_eq!(counts, [200; 5]);
    assert_eq!(n.decode(1.0), 10.0);
}

#[test]
fn encode_inverts_decode() {
    let b = report_like();
    let values = vec![0.71, 0.25, 8.0, 12.25];
    let genes = b.encode(&values).unwrap();
    let back = b.decode(&genes).unwrap();
    for (a, v) in back.iter().zip(&values) {
        assert!((a - v).abs() < 1e-12, "{back:?} vs {values:?}");
    }
}

#[test]
fn bounds_deserialise_with_validation() {
    let json = r#"[{"name": "phi", "lo": 0.09, "hi": 0.2, "unit": "rad"},
                   {"name": "n", "lo": 6, "hi": 10, "kind": "integer"}]"#;
    let b: Bounds = serde_json::from_str(json).unwrap();
    assert_eq!(b.dimension(), 2);
    assert_eq!(b.genes()[1].kind, GeneKind::Integer);
    assert_eq!(
        serde_json::from_str::<Bounds>(&serde_json::to_string(&b).unwrap()).unwrap(),
        b
    );
    let bad = r#"[{"name": "phi", "lo": 0.3, "hi": 0.2}]"#;
    let e = serde_json::from_str::<Bounds>(bad).unwrap_err().to_string();
    assert!(e.contains("genes[0].hi (phi)"), "{e}");
    let unknown = r#"[{"name": "phi", "lo": 0.1, "hi": 0.2, "scale": "log"}]"#;
    assert!(serde_json::from_str::<Bounds>(unknown).is_err());
}
