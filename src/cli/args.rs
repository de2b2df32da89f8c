//! The subcommands and their flags (clap derive).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Suspension flows on one adaptive Morton octree.
#[derive(Debug, Parser)]
#[command(name = "octograin", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case: adapt the mesh, solve, write VTKHDF output and checkpoints.
    Run {
        /// The case file (TOML).
        case: PathBuf,
        /// Output folder (overrides `output.dir` of the case).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Continue from this checkpoint file.
        #[arg(long, value_name = "FILE")]
        restart: Option<PathBuf>,
        /// Print the run summary as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// No progress bar.
        #[arg(long)]
        no_progress: bool,
    },
    /// Check a case file and print the mesh it would start from.
    Check {
        /// The case file (TOML).
        case: PathBuf,
        /// Print the checked case and mesh summary as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Run a named benchmark (`poisson`, `navier-stokes`, `dem`).
    Bench {
        /// Which benchmark.
        name: String,
        /// Print the results as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// A short run (for CI): smaller meshes, fewer repetitions.
        #[arg(long)]
        quick: bool,
        /// Only the case of this name (`navier-stokes`: e.g. `adaptive32-128`).
        #[arg(long)]
        case: Option<String>,
    },
    /// Print the case-file reference: every key, its default and allowed range.
    Keys,
    /// Calibrate the meso model's stochastic drag from the random arrays of a
    /// case's [calibrate] table: run them (or report them from their records),
    /// filter them onto the meso cells, fit and write the table and its plots.
    Calibrate {
        /// The calibration case file (TOML, with [calibrate]).
        case: PathBuf,
        /// Where the table (calibration.toml) and the plots go.
        #[arg(long, value_name = "DIR", default_value = "out/calibrate")]
        out: PathBuf,
        /// Keep each array's checkpoint and record in DIR, resume from it and
        /// report a finished array from its record.
        #[arg(long, value_name = "DIR")]
        checkpoint: Option<PathBuf>,
        /// With --checkpoint: write one after this many minutes of wall time (0: not by time).
        #[arg(long, value_name = "MIN", default_value_t = 10.0)]
        checkpoint_minutes: f64,
        /// With --checkpoint: stop after this many steps of this session, with a
        /// checkpoint (0: run to the end).
        #[arg(long, value_name = "K", default_value_t = 0)]
        stop_after_steps: u64,
        /// With --checkpoint: run again the arrays whose record was made by
        /// other solver code (stale) instead of reporting them from it.
        #[arg(long)]
        rerun_stale: bool,
        /// Print the report as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Run a validation case against its published reference (`--list` names them).
    Validate {
        /// Which case (e.g. `dem-restitution`).
        name: Option<String>,
        /// Print the report as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// A smaller variant where one exists.
        #[arg(long)]
        quick: bool,
        /// List the cases and exit.
        #[arg(long)]
        list: bool,
        /// List every record of a finished run in the --checkpoint folder
        /// (default runs/ckpt): its study, commit, solver hash, whether this
        /// build's solver made it (current) or not (stale), whether its checksum
        /// holds; and exit.
        #[arg(long)]
        list_records: bool,
        /// Give the records in DIR made before records carried their provenance
        /// (format 1) the provenance "unrecorded" (stale, but valid), once; and exit.
        #[arg(long, value_name = "DIR")]
        adopt_records: Option<PathBuf>,
        /// With --checkpoint: run again the finished runs whose record was made by
        /// other solver code (stale) instead of reporting them from it.
        #[arg(long)]
        rerun_stale: bool,
        /// Write the final particles of the pours here (VTKHDF).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Keep each run's checkpoint in DIR and resume from it when present
        /// (the sphere-re… and ten-cate-… validations).
        #[arg(long, value_name = "DIR")]
        checkpoint: Option<PathBuf>,
        /// With --checkpoint: write one after this many minutes of wall time (0: not by time).
        #[arg(long, value_name = "MIN", default_value_t = 10.0)]
        checkpoint_minutes: f64,
        /// With --checkpoint: write one every this many steps (0: not by steps).
        #[arg(long, value_name = "K", default_value_t = 0)]
        checkpoint_steps: u64,
        /// With --checkpoint: stop after this many steps of this session, with a
        /// checkpoint (0: run to the end).
        #[arg(long, value_name = "K", default_value_t = 0)]
        stop_after_steps: u64,
        /// With --checkpoint, for a fixed sphere: start (when DIR holds no
        /// checkpoint of this run yet) from FILE, the checkpoint of the same Re and
        /// box at another resolution, refined at once to this one.
        #[arg(long, value_name = "FILE")]
        from: Option<PathBuf>,
    },
}
