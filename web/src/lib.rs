//! The Courtesy web app: a static page where a user builds a kitchen, picks robots and steps
//! myopic, selfish and courteous plans side by side, seeing why each plan was chosen.
//!
//! The page is a Yew component ([`app`]) over a pure [`model`]; planning runs in a web worker
//! ([`worker`]) through the [`engine`], the same `courtesy-core` the CLI runs. The model and the
//! engine know nothing of the DOM, so they are tested natively; the component is tested in the
//! browser with `wasm-bindgen-test`. The page opens on the first of its [`lessons`]: curated
//! scenarios, one per behaviour of the paper, each checking the difference it narrates. A
//! second tab, the [`playground`], plans any PDDL task pasted into the page, as `courtesy plan`
//! does.

pub mod engine;
pub mod labels;
pub mod lessons;
pub mod model;
pub mod playground;
pub mod scene;

pub mod app;
mod constructors;
mod view;
pub mod worker;
mod worker_port;
