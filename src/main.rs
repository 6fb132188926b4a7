//! The `spurlab` command line: parses arguments, calls the library, prints, exits.
//! Exit status: 0 success, 1 failure (or differences for `diff`), 2 bad input.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Spur gear pair studies: static and dynamic transmission error, optimal profile relief,
/// manufacturing tolerances, reproducible reports.
#[derive(Parser)]
#[command(name = "spurlab", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a study file and print a readable summary of it.
    Check {
        /// The study file (YAML).
        study: PathBuf,
    },
    /// Print the pair's derived geometry and kinematics.
    Geometry {
        /// The study file (YAML).
        study: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Run every case of a study and write the report archive.
    Run {
        /// The study file (YAML).
        study: PathBuf,
        /// Output folder (default: reports/<study name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run only these cases (comma-separated), plus the cases they take modifications from.
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<String>>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Override the study's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// FE cache folder (default: the user's cache dir, e.g. ~/.cache/spurlab).
        #[arg(long)]
        cache: Option<PathBuf>,
    },
    /// Static transmission error of a case at a load (loaded tooth contact analysis).
    Ste {
        #[command(flatten)]
        target: Target,
        /// Positions per mesh cycle (default: the study's, 15 in the paper).
        #[arg(long)]
        positions: Option<usize>,
        /// FE mesh density (default: the study's).
        #[arg(long, value_enum)]
        mesh: Option<Mesh>,
        /// Print JSON (the default and only format).
        #[arg(long)]
        json: bool,
    },
    /// DTE speed sweep of a case at a load (the dynamic model, RADAU5).
    Sweep {
        #[command(flatten)]
        target: Target,
        /// Number of speeds (default: the study's).
        #[arg(long)]
        speeds: Option<usize>,
        /// Sweep up and down by continuation instead of the study's start.
        #[arg(long)]
        continuation: bool,
        /// Print JSON (the default and only format).
        #[arg(long)]
        json: bool,
    },
    /// Frequency response of a case at a load: every branch of periodic orbits (shooting and
    /// pseudo-arclength continuation in speed), Floquet multipliers, stability, folds and
    /// period doublings.
    Frf {
        #[command(flatten)]
        target: Target,
        /// Also the orbits of every computed branch at these speeds (rpm, comma-separated),
        /// refined by Newton at exactly that speed.
        #[arg(long, value_delimiter = ',')]
        at: Option<Vec<f64>>,
        /// Number of speeds of the seeding sweeps (default: the study's).
        #[arg(long)]
        speeds: Option<usize>,
        /// Print JSON (the default and only format).
        #[arg(long)]
        json: bool,
    },
    /// Compare two result archives (folders with results.json, or the files) number by
    /// number; exit 0 when all agree, 1 when some differ, 2 on bad input.
    Diff {
        /// The reference archive.
        old: PathBuf,
        /// The archive to check.
        new: PathBuf,
        /// Relative tolerance (default 1e-9).
        #[arg(long)]
        rtol: Option<f64>,
        /// Absolute tolerance (default 0).
        #[arg(long)]
        atol: Option<f64>,
    },
}

/// The case and load a single analysis is about.
#[derive(clap::Args)]
struct Target {
    /// The study file (YAML).
    study: PathBuf,
    /// Case name; its fixed modifications apply.
    #[arg(long)]
    case: String,
    /// Load name from the study.
    #[arg(long)]
    load: String,
    /// FE cache folder (default: the user's cache dir).
    #[arg(long)]
    cache: Option<PathBuf>,
}

/// FE mesh densities.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Mesh {
    Coarse,
    Default,
    Fine,
}

fn analysis(target: Target) -> (PathBuf, spurlab::cli::AnalysisOptions) {
    let options = spurlab::cli::AnalysisOptions {
        case: target.case,
        load: target.load,
        cache: target.cache,
        ..Default::default()
    };
    (target.study, options)
}

fn print_json(value: &impl serde::Serialize) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).expect("JSON prints")
    );
}

fn main() -> ExitCode {
    match dispatch(Cli::parse().command) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// Runs one subcommand; the exit status on success.
fn dispatch(command: Command) -> spurlab::Result<u8> {
    match command {
        Command::Check { study } => print!("{}", spurlab::cli::check(&study)?),
        Command::Geometry { study, json: true } => {
            let value = spurlab::cli::geometry_json(&study)?;
            println!(
                "{}",
                serde_json::to_string_pretty(&value).expect("JSON prints")
            );
        }
        Command::Geometry { study, json: false } => {
            print!("{}", spurlab::cli::geometry_text(&study)?);
        }
        Command::Run {
            study,
            out,
            only,
            threads,
            seed,
            cache,
        } => {
            let options = spurlab::pipeline::RunOptions {
                out,
                only,
                threads,
                seed,
                cache,
                progress: None,
            };
            let outcome = spurlab::pipeline::run(&study, &options)?;
            eprintln!("wrote {}", outcome.out.display());
        }
        Command::Ste {
            target,
            positions,
            mesh,
            json: _,
        } => {
            let (study, mut options) = analysis(target);
            options.positions = positions;
            options.mesh = mesh.map(|m| match m {
                Mesh::Coarse => spurlab::fe::MeshLevel::Coarse,
                Mesh::Default => spurlab::fe::MeshLevel::Default,
                Mesh::Fine => spurlab::fe::MeshLevel::Fine,
            });
            print_json(&spurlab::cli::ste(&study, &options)?);
        }
        Command::Sweep {
            target,
            speeds,
            continuation,
            json: _,
        } => {
            let (study, mut options) = analysis(target);
            options.speeds = speeds;
            options.continuation = continuation;
            print_json(&spurlab::cli::sweep(&study, &options)?);
        }
        Command::Frf {
            target,
            at,
            speeds,
            json: _,
        } => {
            let (study, mut options) = analysis(target);
            options.speeds = speeds;
            print_json(&spurlab::cli::frf(
                &study,
                &options,
                &at.unwrap_or_default(),
            )?);
        }
        Command::Diff {
            old,
            new,
            rtol,
            atol,
        } => {
            let report = spurlab::cli::diff(&old, &new, rtol, atol)?;
            print!("{report}");
            return Ok(report.exit_code() as u8);
        }
    }
    Ok(0)
}
