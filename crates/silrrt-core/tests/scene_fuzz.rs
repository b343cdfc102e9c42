//! Nothing panics on any input: random bytes, and shipped scenes with random
//! mutations (values replaced, fields dropped or added, arrays resized).

use proptest::prelude::*;
use serde_json::Value;
use silrrt_core::Scene;

fn shipped() -> Vec<Value> {
    let dir = concat!(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."), "/scenes");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            serde_json::from_str(&text).unwrap()
        })
        .collect();
    v.sort_by_key(|x: &Value| x.to_string());
    v
}

fn weird_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<f64>()
            .prop_map(|x| serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)),
        (-1e7f64..1e7).prop_map(Value::from),
        Just(Value::from(0)),
        Just(Value::from(-1)),
        "[a-z_]{0,8}".prop_map(Value::from),
        prop::collection::vec(-50f64..50.0, 0..7).prop_map(Value::from),
        Just(serde_json::json!({})),
        Just(serde_json::json!({"box": {}})),
        Just(serde_json::json!({"kind": "snake2d"})),
    ]
}

/// Replaces, removes or adds something at a random spot of the tree.
fn mutate(v: &mut Value, path: &[usize], new: Value, remove: bool) {
    match v {
        Value::Object(map) if !map.is_empty() => {
            let keys: Vec<String> = map.keys().cloned().collect();
            let k = &keys[path.first().copied().unwrap_or(0) % keys.len()];
            if path.len() <= 1 {
                if remove {
                    map.remove(k);
                } else {
                    map.insert(k.clone(), new);
                }
            } else if let Some(child) = map.get_mut(k) {
                mutate(child, &path[1..], new, remove);
            }
        }
        Value::Array(items) if !items.is_empty() => {
            let i = path.first().copied().unwrap_or(0) % items.len();
            if path.len() <= 1 {
                if remove {
                    items.remove(i);
                } else {
                    items[i] = new;
                }
            } else {
                mutate(&mut items[i], &path[1..], new, remove);
            }
        }
        other => *other = new,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = Scene::from_json("fuzz.json", &text);
    }

    #[test]
    fn mutated_scenes_never_panic(
        which in 0usize..64,
        edits in prop::collection::vec(
            (prop::collection::vec(0usize..16, 1..5), weird_value(), any::<bool>()),
            1..4,
        ),
    ) {
        let scenes = shipped();
        let mut v = scenes[which % scenes.len()].clone();
        for (path, new, remove) in edits {
            mutate(&mut v, &path, new, remove);
        }
        let text = v.to_string();
        match Scene::from_json("fuzz.json", &text) {
            Ok(s) => {
                // Whatever loads must plan without panicking either.
                let settings = silrrt_core::planner::PlanSettings { max_samples: 50, ..Default::default() };
                for kind in silrrt_core::planner::registry::PlannerKind::CLASSIC {
                    let _ = silrrt_core::planner::registry::plan_classic(&s, &kind.combination(), &settings);
                }
            }
            Err(e) => prop_assert!(e.to_string().starts_with("fuzz.json: ")),
        }
    }
}
