//! # studies: what is measured with the coupled run, beside the run itself
//!
//! The trade-off stages ([`tradeoff`]: speed against accuracy for every stage and method, with
//! their reference problems: the head-on collision, the hop, the transient wind column, the
//! charged layer), the splash experiment ([`splash`]), the charging study ([`charge`]), the
//! sweep's plan, points, gathering and Slurm scripts ([`sweep`]), and the charts of all of them
//! and of a run ([`plot`]).
//!
//! They are a crate of their own so that the coupling library (`sim-driver`) stays free of
//! plotting and of study code it does not need, and so that the command line (`aeolian`) stays a
//! thin layer of arguments over them; benches and tests reuse the reference problems directly.
//!
//! Errors are typed ([`Error`], with its [`Result`]): the coupling library's
//! ([`sim_driver::Error`]) and the physics crates' come through as themselves, and the studies'
//! own (a sweep's arguments or plan, an unfinished gather, a chart, a trade-off that cannot set
//! up its problem) are variants of their own. Only the binary turns them into `anyhow` errors.

pub mod charge;
pub mod error;
pub mod plot;
pub mod splash;
pub mod sweep;
pub mod tradeoff;

pub use error::{Error, Result};
