//! Scene parsing and validation on arbitrary input: either a model or an error
//! with a message, never a panic or an abort. Run with
//! `RUST_MIN_STACK=1073741824 RUSTC_BOOTSTRAP=1 cargo fuzz run -O scene fuzz/corpus/scene`
//! from the repository root (rustc needs the large stack for the generated kernels
//! under ASAN instrumentation).
#![no_main]

use libfuzzer_sys::fuzz_target;
use spanrod::scene::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scene::from_toml_str(text).and_then(|s| s.model()) {
        Ok(model) => assert!(model.rod.elements() >= 1),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
