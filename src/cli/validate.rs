//! `gearnoise validate`: the model against the thesis's published numbers
//! (the logic is in [`crate::validation`]).

use std::path::PathBuf;

use clap::Args;

use crate::validation::{plots, render, validate, Report};

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Print JSON instead of a table.
    #[arg(long, conflicts_with = "markdown")]
    json: bool,
    /// Print Markdown (docs/validation.md is this output, with --plots docs/validation).
    #[arg(long)]
    markdown: bool,
    /// Also draw each check's thesis-vs-model chart into DIR (SVG and PNG).
    /// The Markdown then links them as `<last part of DIR>/<name>.svg`: it
    /// belongs beside DIR (docs/validation.md beside docs/validation/).
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
}

/// Print the report; Ok(false) when a row leaves its tolerance.
pub fn run(args: &ValidateArgs) -> anyhow::Result<Report> {
    let report = validate()?;
    let (drawn, link) = match &args.plots {
        Some(dir) => {
            let link = dir
                .file_name()
                .map_or_else(|| ".".to_string(), |n| n.to_string_lossy().into_owned());
            (plots::write(&report, dir)?, link)
        }
        None => (Vec::new(), String::new()),
    };
    let text = if args.json {
        render::json(&report)
    } else if args.markdown {
        render::markdown(&report, &drawn, &link)
    } else {
        render::text(&report)
    };
    print!("{text}");
    Ok(report)
}
