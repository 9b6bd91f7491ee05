//! `gearnoise params`: the parameter reference, generated from the registry,
//! or the parameters a recorded bag was made with.

use std::path::PathBuf;

use clap::Args;

use crate::config::ParamSet;
use crate::recording::RecordingError;
use crate::reports::parameters::{parameters_markdown, parameters_yaml, parameters_yaml_titled};
use crate::session::recorded_params::{apply_recorded_from, PARAMETERS_RECORD, PARAMETERS_TOPIC};

#[derive(Debug, Args)]
pub struct ParamsArgs {
    /// Print the full default parameter file (ROS 2 YAML) instead of Markdown.
    #[arg(long)]
    yaml: bool,
    /// Print the parameters this bag (directory or .mcap) was recorded with,
    /// as a ROS 2 parameter file that `--config` and the node load.
    #[arg(long, value_name = "BAG", conflicts_with = "yaml")]
    bag: Option<PathBuf>,
}

pub fn run(args: &ParamsArgs) -> anyhow::Result<()> {
    let mut params = ParamSet::nasa_glenn();
    if let Some(bag) = &args.bag {
        if !apply_recorded_from(&mut params, bag)? {
            return Err(RecordingError::new(
                bag,
                None,
                format!(
                    "holds no recorded parameters (no {PARAMETERS_RECORD} metadata record, \
                     custom_data or {PARAMETERS_TOPIC} topic)"
                ),
            )
            .into());
        }
        let title = format!(
            "The parameters {} was recorded with.\nPrinted by `gearnoise params --bag`.",
            bag.display()
        );
        print!("{}", parameters_yaml_titled(&params, &title));
    } else if args.yaml {
        print!("{}", parameters_yaml(&params));
    } else {
        print!("{}", parameters_markdown());
    }
    Ok(())
}
