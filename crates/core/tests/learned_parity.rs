//! The shipped models give, run by tract, what PyTorch gave for the same graphs when they were
//! trained (`models/<world>/<robot>.parity.json`, written by `models/train/train.py`): natively
//! and, under `wasm-pack test --headless --chrome crates/core`, in the browser. Only this tells
//! an export whose operators mean the same in both runtimes from one that merely loads.

use courtesy_core::anticipatory_cost::learned::{shipped_model, within_parity, RobotModel};
use courtesy_core::WorldKind;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

const FIXTURES: [(WorldKind, &str, &str); 5] = [
    (WorldKind::Restaurant, "cook", include_str!("../../../models/restaurant/cook.parity.json")),
    (WorldKind::Restaurant, "server", include_str!("../../../models/restaurant/server.parity.json")),
    (WorldKind::Restaurant, "cleaner", include_str!("../../../models/restaurant/cleaner.parity.json")),
    (WorldKind::Home, "kitchen", include_str!("../../../models/home/kitchen.parity.json")),
    (WorldKind::Home, "living", include_str!("../../../models/home/living.parity.json")),
];

fn floats(v: &serde_json::Value, key: &str) -> Vec<f32> {
    v[key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect()
}

#[test]
fn tract_reproduces_pytorch_on_the_fixture_graphs() {
    for (kind, robot, text) in FIXTURES {
        let fixture: serde_json::Value = serde_json::from_str(text).unwrap();
        let shape: Vec<usize> =
            fixture["shape"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap() as usize).collect();
        let model = RobotModel::from_bytes(kind, robot, shipped_model(kind, robot).unwrap()).unwrap();
        let got = model
            .run(
                shape[0],
                shape[1],
                &floats(&fixture, "x"),
                &floats(&fixture, "adj"),
                &floats(&fixture, "mask"),
            )
            .unwrap();
        let want = floats(&fixture, "value");
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert!(within_parity(*g, *w), "{robot}: tract {g}, PyTorch {w}");
        }
    }
}

#[test]
fn a_model_for_another_robot_or_a_corrupt_file_is_refused_saying_why() {
    let cook = shipped_model(WorldKind::Restaurant, "cook").unwrap();
    let err = RobotModel::from_bytes(WorldKind::Restaurant, "server", cook).err().unwrap().to_string();
    assert!(err.contains("made for robot `cook`, not `server`"), "{err}");
    let err = RobotModel::from_bytes(WorldKind::Home, "cook", cook).err().unwrap().to_string();
    assert!(err.contains("made for world `restaurant`, not `home`"), "{err}");
    let err = RobotModel::from_bytes(WorldKind::Restaurant, "cook", &cook[..cook.len() / 2])
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("not a readable ONNX model"), "{err}");
    let err =
        RobotModel::from_bytes(WorldKind::Restaurant, "cook", b"not onnx at all").err().unwrap().to_string();
    assert!(err.contains("the learned model of `cook`"), "{err}");
}

#[test]
fn empty_batches_and_graphs_without_nodes_are_answered_not_panicked_on() {
    let model =
        RobotModel::from_bytes(WorldKind::Home, "living", shipped_model(WorldKind::Home, "living").unwrap())
            .unwrap();
    assert_eq!(model.run(0, 12, &[], &[], &[]).unwrap(), Vec::<f32>::new());
    let err = model.run(1, 0, &[], &[], &[]).unwrap_err().to_string();
    assert!(err.contains("a graph without nodes"), "{err}");
    // Inputs that do not fit the shape are an error, not a panic.
    let err = model.run(2, 3, &[0.0; 5], &[0.0; 18], &[1.0; 6]).unwrap_err().to_string();
    assert!(err.contains("running it failed"), "{err}");
}
