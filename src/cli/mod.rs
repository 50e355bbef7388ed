//! clap definitions and one function per subcommand. `anyhow` lives only
//! here, at the edge; the library returns [`aag::Error`].

use clap::{Parser, Subcommand};

pub mod args;
pub mod build;
pub mod demo;
pub mod extract;
pub mod inspect;
pub mod merge;
pub mod progress;
pub mod recognize;
pub mod report;
pub mod run;
pub mod sphere;
pub mod synth;
pub mod table;
pub mod tables;

/// Approximate aspect graphs (AAGs) from noisy feature detectors.
#[derive(Debug, Parser)]
#[command(
    name = "aag",
    version,
    about,
    long_about = None,
    after_help = "Examples:\n  aag demo                                   simulated model base → AAGs → Table I\n  aag build labels/*.json --out out/         raw aspect data → one AAG per object\n  aag inspect out/plane_2.aag.json           aspects, text Gantt chart, metrics\n\nExit codes: 0 success; 2 bad input or environment (an option value, an input file, the output folder, permissions, a full disk: the message names the flag or file and the reason; nothing is written); 1 internal failure (a bug)."
)]
pub struct Cli {
    #[command(flatten)]
    pub global: GlobalArgs,
    #[command(subcommand)]
    pub command: Command,
}

/// Options shared by every subcommand.
#[derive(Debug, clap::Args)]
pub struct GlobalArgs {
    /// No progress bars or chatter on standard error.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Worker threads, 1..=256 (default: all cores).
    #[arg(long, global = true, value_name = "N", value_parser = args::count::<1, { args::MAX_THREADS }>)]
    pub threads: Option<usize>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Build AAGs from labels files (raw aspect data).
    Build(build::BuildArgs),
    /// Print a readable summary of an AAG file.
    Inspect(inspect::InspectArgs),
    /// Run the whole path on built-in simulated data.
    Demo(demo::DemoArgs),
    /// Draw the HTML report (plots, tables, DOT graphs) of a run folder.
    Report(report::ReportArgs),
    /// The 3-DOF case: a CAD polyhedron on the geodesic viewing sphere (Table III).
    Sphere(sphere::SphereArgs),
    /// Render the synthetic model bases as turntable image folders with exact ground truth.
    Synth(synth::SynthArgs),
    /// Extract feature vectors from a folder of turntable images (labels file).
    Extract(extract::ExtractArgs),
    /// Images → features → AAGs: one object folder or a folder of object folders.
    Run(run::RunArgs),
    /// Regenerate the paper's Tables I–III and Figs. 12–14 end to end, with truth and baselines.
    Tables(tables::TablesArgs),
    /// Recognise objects by active next-view planning: trials, Table IV, images.
    Recognize(recognize::RecognizeArgs),
    /// Combine the shards of `aag tables --shard` or `aag recognize --table-iv --shard` into the unsharded run's outputs.
    Merge(merge::MergeArgs),
}

/// Parses the command line (exits with clap's message and code 2 on a bad
/// one). Every option that takes a value accepts a negative number as its
/// value (`--t1 -0.5` is a bad T1, not an unknown flag `-0`).
pub fn parse() -> Cli {
    use clap::{CommandFactory, FromArgMatches};
    fn negatives(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            if a.get_action().takes_values() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
        .mut_subcommands(negatives)
    }
    let matches = negatives(Cli::command()).get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    if let Some(n) = cli.global.threads {
        // A second initialisation (tests calling run twice) is harmless.
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    let result = match cli.command {
        Command::Build(a) => build::run(a, &cli.global),
        Command::Inspect(a) => inspect::run(a),
        Command::Demo(a) => demo::run(a, &cli.global),
        Command::Report(args) => report::run(args, &cli.global),
        Command::Sphere(a) => sphere::run(a, &cli.global),
        Command::Synth(args) => synth::run(args, &cli.global),
        Command::Extract(a) => extract::run(a, &cli.global),
        Command::Run(a) => run::run(a, &cli.global),
        Command::Tables(a) => tables::run(a, &cli.global),
        Command::Recognize(a) => recognize::run(a, &cli.global),
        Command::Merge(a) => merge::run(a, &cli.global),
    };
    result.map_err(args::name_flag)
}

/// Exit code for an error: 2 when the user's input is at fault.
pub fn exit_code(e: &anyhow::Error) -> i32 {
    match e.chain().find_map(|c| c.downcast_ref::<aag::Error>()) {
        Some(err) if err.is_bad_input() => 2,
        Some(_) => 1,
        None => {
            if e.chain().any(|c| c.downcast_ref::<clap::Error>().is_some()) {
                2
            } else {
                1
            }
        }
    }
}
