//! The `obscura` command-line tool: one subcommand per job; each lives in
//! `obscura::cli::<name>` with its `Args` struct and `run` function.

use anyhow::Context as _;
use clap::{Parser, Subcommand};

/// Render, detect and calibrate: the Obscura command-line tool.
#[derive(Debug, Parser)]
#[command(name = "obscura", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Subcommands. To add one: a module in `host/src/cli/`, a variant here, an arm in `main`.
#[derive(Debug, Subcommand)]
enum Command {
    /// Find the W×H inner corners of a checkerboard in each image and refine them to sub-pixel
    /// accuracy; write corners.json.
    Detect(obscura::cli::detect::DetectArgs),
    /// Calibrate a camera from checkerboard images or corners.json: Zhang's method, then
    /// Levenberg–Marquardt over intrinsics, distortion and all poses.
    Calibrate(obscura::cli::calibrate::CalibrateArgs),
    /// Render a scene (calib-data/scenes/*.toml) to PNG images with exact ground truth
    /// (truth.json).
    Render(obscura::cli::render::RenderArgs),
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Detect(args) => {
            obscura::cli::detect::run(&args).context("obscura detect")?;
        }
        Command::Calibrate(args) => {
            obscura::cli::calibrate::run(&args).context("obscura calibrate")?;
        }
        Command::Render(args) => {
            obscura::cli::render::run(&args).context("obscura render")?;
        }
    }
    Ok(())
}
