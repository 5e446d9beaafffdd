//! Runs the module's static constructors once per instance.
//!
//! tract registers its kernels and passes with `inventory`, whose registrations are static
//! constructors. In a wasm module that never calls `__wasm_call_ctors` itself, the linker
//! (wasm-ld) wraps every exported function so that it runs all of them first: every call from
//! JavaScript into the module — each `malloc` of a string passed in, each JS value handed to Rust
//! (`__externref_table_alloc`), each request to the worker — ran tract's hundred constructors
//! again (measured in `docs/web.md`). Calling them explicitly, here, tells the linker not to wrap
//! the exports, so they must then be called before tract is used: wasm-bindgen calls the start
//! function below once per instance, in the page and in each worker, and the engine and the
//! playground call [`run_once`] before they plan, for a harness that skips start functions
//! (`wasm-bindgen-test` does).

#[cfg(target_arch = "wasm32")]
extern "C" {
    /// Synthesised by wasm-ld: calls every static constructor of the module in turn.
    fn __wasm_call_ctors();
}

/// The module's static constructors, if this instance has not run them yet (natively, where
/// the loader runs them, nothing).
pub(crate) fn run_once() {
    #[cfg(target_arch = "wasm32")]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        // SAFETY: wasm-ld defines `__wasm_call_ctors` for every module that refers to it; it
        // takes and returns nothing. The constructors must run once per instance, before
        // anything reads an `inventory` registry: the start function runs first, and `ONCE`
        // stops a second run.
        #[allow(unsafe_code)]
        ONCE.call_once(|| unsafe { __wasm_call_ctors() });
    }
}

/// The module's start function (wasm-bindgen's `start`).
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn run_constructors() {
    run_once();
}
