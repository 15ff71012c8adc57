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

pub mod charge;
pub mod error;
pub mod plot;
pub mod splash;
pub mod sweep;
pub mod tradeoff;

pub use error::{Error, Result};
