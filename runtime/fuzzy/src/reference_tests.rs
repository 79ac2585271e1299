//! Agreement with the independent reference vectors (fuzzylite and
//! scikit-fuzzy), read from `runtime/fuzzy/testdata/fuzzy/strafe-vectors.json`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde_json::Value;

use crate::blend::blend;
use crate::defuzz::{Clipped, centroid_exact, centroid_midpoint};
use crate::fll;
use crate::membership::Shape;

fn vectors() -> Value {
    let local =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("testdata/fuzzy/strafe-vectors.json");
    let text = std::fs::read_to_string(&local).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn shape(t: &Value) -> Shape {
    let p: Vec<f64> = t["params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    match t["type"].as_str().unwrap() {
        "triangle" => Shape::Triangle {
            a: p[0],
            b: p[1],
            c: p[2],
        },
        "trapezoid" => Shape::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        other => panic!("shape {other}"),
    }
}

#[test]
fn memberships_match_the_reference() {
    let v = vectors();
    for c in v["controllers"].as_array().unwrap() {
        for case in c["cases"].as_array().unwrap() {
            for input in c["inputs"].as_array().unwrap() {
                let name = input["name"].as_str().unwrap();
                let x = case["inputs"][name].as_f64().unwrap();
                for term in input["terms"].as_array().unwrap() {
                    let expected = case["memberships"][name][term["name"].as_str().unwrap()]
                        .as_f64()
                        .unwrap();
                    let got = shape(term).eval(x);
                    assert!(
                        (got - expected).abs() < 1e-12,
                        "{name}={x} {}: {got} vs {expected}",
                        term["name"]
                    );
                }
            }
        }
    }
}

#[test]
fn mamdani_centroids_match_fuzzylite_and_the_exact_centroid() {
    let v = vectors();
    let mut checked = 0;
    for c in v["controllers"].as_array().unwrap() {
        for out in c["outputs"].as_array().unwrap() {
            let name = out["name"].as_str().unwrap();
            let range: Vec<f64> = out["range"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let (lo, hi) = (range[0], range[1]);
            for case in c["cases"].as_array().unwrap() {
                let expected = &case["expected"][name];
                let clipped: Vec<Clipped> = out["terms"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|t| Clipped {
                        shape: shape(t),
                        level: expected["term_activation"][t["name"].as_str().unwrap()]
                            .as_f64()
                            .unwrap(),
                    })
                    .collect();
                let exact = centroid_exact(&clipped, lo, hi);
                match expected["exact_centroid"].as_f64() {
                    None => assert_eq!(exact, None, "{case}"),
                    Some(e) => {
                        let got = exact.unwrap();
                        let fl = expected["fuzzylite_centroid_1000"].as_f64().unwrap();
                        assert!(
                            (got - e).abs() < 1e-6,
                            "exact: {got} vs {e} ({})",
                            case["inputs"]
                        );
                        assert!(
                            (got - fl).abs() <= 1e-3 * (hi - lo),
                            "vs fuzzylite: {got} vs {fl}"
                        );
                        let sk = expected["skfuzzy_centroid"].as_f64().unwrap();
                        assert!(
                            (got - sk).abs() <= 1e-3 * (hi - lo),
                            "vs scikit-fuzzy: {got} vs {sk}"
                        );
                        let mid = centroid_midpoint(&clipped, lo, hi, 1000).unwrap();
                        assert!(
                            (mid - fl).abs() < 1e-9,
                            "midpoint N=1000 is fuzzylite's rule: {mid} vs {fl}"
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked >= 15, "{checked} cases");
}

#[test]
fn the_reference_fll_runs_through_our_reader() {
    let v = vectors();
    for c in v["controllers"].as_array().unwrap() {
        let engine = fll::parse(c["fll"].as_str().unwrap()).unwrap();
        for case in c["cases"].as_array().unwrap() {
            let inputs: BTreeMap<String, f64> = case["inputs"]
                .as_object()
                .unwrap()
                .iter()
                .map(|(k, v)| (k.clone(), v.as_f64().unwrap()))
                .collect();
            let fl = engine.eval(&inputs, false).unwrap();
            let exact = engine.eval(&inputs, true).unwrap();
            for (name, got) in fl {
                let e = &case["expected"][&name];
                match e["fuzzylite_centroid_1000"].as_f64() {
                    None => assert_eq!(got, None),
                    Some(want) => {
                        assert!(
                            (got.unwrap() - want).abs() < 1e-9,
                            "{name}: {got:?} vs {want}"
                        );
                        let x = exact[&name].unwrap();
                        assert!((x - e["exact_centroid"].as_f64().unwrap()).abs() < 1e-6);
                    }
                }
            }
        }
    }
}

#[test]
fn cdb_cases_match_the_reference_weighted_mean() {
    let v = vectors();
    for case in v["cdb_cases"].as_array().unwrap() {
        let subs: Vec<(f64, Option<f64>)> = case["behaviours"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| (b["activation"].as_f64().unwrap(), b["defuzzified"].as_f64()))
            .collect();
        let got = blend(None, subs).unwrap();
        let want = case["expected"]["crisp_weighted"].as_f64().unwrap();
        assert!(
            (got - want).abs() < 1e-9,
            "{}: {got} vs {want}",
            case["name"]
        );
    }
}
