//! # sim-driver: the scene and the coupling of the physics crates
//!
//! The physics crates (`bed-gen`, `dem`, `charging`, `wind`, `efield`, `splash`) know nothing of each other;
//! this crate is the only place that knows them all. It reads the scene ([`scene`]), picks each
//! implementation by keyword (one `match` per role), adapts one crate's output to the next one's
//! input, steps the coupled run, and writes its files ([`job`], [`output`]).
//!
//! It is a library only, and depends on no plotting or terminal crate: the command line (the
//! `aeolian` crate) adds the arguments, the progress bar ([`progress::Progress`]) and Ctrl-C; the
//! studies (the `studies` crate) add the trade-off, splash, charge and sweep studies and the
//! charts. A test or a bench drives a run through this crate alone.
//!
//! Layout: [`scene`] (the RON scene, `--set`, validation), [`bed`] (bed generation for a scene),
//! [`bed_model`] (the bed behind one trait: the DEM bed or the splash bed), [`splash_shot`] (one
//! grain fired into a settled bed), [`splash_table`] (the splash bed's table: measured, cached,
//! checked), [`flight`] (drag and the flight integrators), [`saltation`] (the coupled run: the
//! step, the executor, the observables), [`job`] (the main job: its loop, its files),
//! [`output`] (atomic files), [`vtk`] (ParaView snapshots), [`progress`] (the progress seam),
//! [`error`] (the crate's [`Error`]).
//!
//! Errors are typed ([`Error`], re-exported here with its [`Result`]): a caller matches on what
//! failed (a scene value, a file and its path, a refused splash table, a checkpoint, a stage of a
//! run at a time) instead of parsing a message, and each physics crate's error comes through as
//! itself (`#[from]`). The cost is a variant per kind of failure; the gain is that a sweep, a test
//! or another program can react to one (resume, re-measure a table, report a point) without
//! `anyhow`, which only the binary uses, to print the chain.

// `summary.json` of `aeolian run` is one `json!` literal of some seventy fields.
#![recursion_limit = "256"]

pub mod bed;
pub mod bed_model;
pub mod error;
pub mod flight;
pub mod io;
pub mod job;
pub mod output;
pub mod progress;
pub mod saltation;
pub mod scene;
pub mod splash_shot;
pub mod splash_table;
pub mod vtk;

pub use error::{CheckpointError, CheckpointProblem, Error, Result, Stage};
