//! `gearnoise report`: one self-contained HTML page summarising a recorded run
//! (docs/report.md).

use std::path::{Path, PathBuf};

use clap::{Args, Parser};

use super::compare::CompareArgs;
use super::RecordedConfigArgs;
use crate::compare::CompareReport;
use crate::session::replay::open_for_replay;

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The recorded run: a bag directory or an .mcap file.
    input: PathBuf,
    /// The HTML file to write (default: <bag name>-report.html in the current folder).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    #[command(flatten)]
    config: RecordedConfigArgs,
    /// After `--`: `gearnoise compare` options (e.g. --measured TOPIC:FIELD --unit g);
    /// the page then shows that comparison.
    #[arg(last = true, value_name = "COMPARE OPTIONS")]
    compare: Vec<String>,
}

/// `gearnoise compare`'s own command line, for the options after `--`.
#[derive(Debug, Parser)]
#[command(name = "gearnoise compare", no_binary_name = true)]
struct CompareLine {
    #[command(flatten)]
    args: CompareArgs,
}

/// The comparison `gearnoise compare INPUT ARGS…` reports.
fn compare(input: &Path, args: &[String]) -> anyhow::Result<CompareReport> {
    let line = std::iter::once(input.as_os_str().to_owned()).chain(args.iter().map(Into::into));
    let parsed = CompareLine::try_parse_from(line).map_err(|e| {
        // clap's message on one line, without its usage block.
        let text = e.to_string();
        let lines: Vec<&str> = text
            .lines()
            .map(str::trim)
            .take_while(|l| !l.starts_with("Usage:"))
            .filter(|l| !l.is_empty())
            .collect();
        crate::Error::Unsupported(format!(
            "report: the compare options after `--`: {}",
            lines.join(" ").trim_start_matches("error: ")
        ))
    })?;
    super::compare::report_of(&parsed.args)
}

/// `<bag name>-report.html` in the current folder.
fn default_out(input: &Path) -> PathBuf {
    let name = input
        .file_stem()
        .map_or("bag".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from(format!("{name}-report.html"))
}

pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    let reader = open_for_replay(&args.input)?;
    let (params, recorded) = args.config.load_for_open(&reader, &args.input)?;
    let engine = if args.compare.is_empty() {
        None
    } else {
        Some((args.compare.clone(), compare(&args.input, &args.compare)?))
    };
    let source = super::replay::parameter_sources(&args.config, recorded);
    let report = crate::run_report::assemble(&args.input, &reader, params, source, engine)?;
    let page = crate::run_report::render(&report)?;
    let out = args.out.clone().unwrap_or_else(|| default_out(&args.input));
    std::fs::write(&out, page)
        .map_err(|e| crate::Error::file("--out", out.display().to_string(), e))?;
    println!("wrote {}", out.display());
    Ok(())
}
