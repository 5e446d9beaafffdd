//! Fuzzes the scenario text form (what a shared link carries): any input must decode to a
//! scenario or give an error, never a panic. A decoded scenario's text form must read back to
//! itself, and its world (the generated one with its edits applied) and its robots and tasks
//! must be built or refused with an error.
#![no_main]

use courtesy_core::Scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(scenario) = Scenario::decode(text) else { return };
    let encoded = scenario.encode();
    let again = Scenario::decode(&encoded).expect("an encoded scenario decodes");
    assert_eq!(again.encode(), encoded, "the text form is not stable");
    if scenario.edits.len() > 64 || scenario.tasks.len() > 64 {
        return; // Long lists only repeat what short ones exercise, at length.
    }
    if let Ok(world) = scenario.world() {
        let _ = scenario.check(&world);
    }
});
