//! `gearnoise validate`: the model against the thesis's published numbers
//! (the logic is in [`crate::validation`]).

use clap::Args;

use crate::validation::{render, validate, Report};

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Print JSON instead of a table.
    #[arg(long, conflicts_with = "markdown")]
    json: bool,
    /// Print Markdown (docs/validation.md is this output).
    #[arg(long)]
    markdown: bool,
}

/// Print the report; Ok(false) when a row leaves its tolerance.
pub fn run(args: &ValidateArgs) -> crate::Result<Report> {
    let report = validate()?;
    let text = if args.json {
        render::json(&report)
    } else if args.markdown {
        render::markdown(&report)
    } else {
        render::text(&report)
    };
    print!("{text}");
    Ok(report)
}
