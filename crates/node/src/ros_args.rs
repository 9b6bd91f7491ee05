//! ROS 2 command-line arguments: `--ros-args ... [--]` with `-r/--remap from:=to`
//! (`__node:=`, `__ns:=` included), `-p/--param name:=value` and `--params-file FILE`.
//! `--log-level`, `-e/--enclave` are accepted and ignored (each with its value).

use std::path::{Path, PathBuf};

use crate::config::ParamSet;
use crate::error::{NodeError, Result};
use gearnoise_core::error::Error as ModelError;

/// One parameter source of `--ros-args`, in command-line order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ParamSource {
    /// `-p name:=value`.
    Assign { name: String, value: String },
    /// `--params-file FILE` (the same ROS 2 parameter YAML as `--config`).
    File(PathBuf),
}

/// The parsed ROS arguments.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RosArgs {
    /// `__node:=` (None = the default name).
    pub node_name: Option<String>,
    /// `__ns:=` (None = `/`).
    pub namespace: Option<String>,
    /// Topic remaps `from:=to`, in order.
    pub remaps: Vec<(String, String)>,
    /// Parameter sources, in order.
    pub params: Vec<ParamSource>,
}

fn bad(arg: &str, accepted: &str) -> NodeError {
    ModelError::invalid("--ros-args", arg, accepted).into()
}

impl RosArgs {
    /// Parses the arguments after the command name; everything outside `--ros-args … --`
    /// sections is returned as the remaining (non-ROS) arguments.
    pub fn split(args: &[String]) -> Result<(RosArgs, Vec<String>)> {
        let mut ros = RosArgs::default();
        let mut rest = Vec::new();
        let mut i = 0;
        let mut in_ros = false;
        let value = |i: usize, flag: &str| -> Result<String> {
            args.get(i + 1)
                .cloned()
                .ok_or_else(|| bad(flag, "a value after it"))
        };
        while i < args.len() {
            let a = args[i].as_str();
            if !in_ros {
                if a == "--ros-args" {
                    in_ros = true;
                } else {
                    rest.push(args[i].clone());
                }
                i += 1;
                continue;
            }
            match a {
                "--" => in_ros = false,
                "--ros-args" => {}
                "-r" | "--remap" => {
                    let v = value(i, a)?;
                    let (from, to) = v
                        .split_once(":=")
                        .ok_or_else(|| bad(&v, "from:=to after -r"))?;
                    match from {
                        "__node" | "__name" => ros.node_name = Some(to.to_string()),
                        "__ns" => ros.namespace = Some(to.to_string()),
                        _ => ros.remaps.push((from.to_string(), to.to_string())),
                    }
                    i += 1;
                }
                "-p" | "--param" => {
                    let v = value(i, a)?;
                    let (name, val) = v
                        .split_once(":=")
                        .ok_or_else(|| bad(&v, "name:=value after -p"))?;
                    ros.params.push(ParamSource::Assign {
                        name: name.to_string(),
                        value: val.to_string(),
                    });
                    i += 1;
                }
                "--params-file" => {
                    ros.params.push(ParamSource::File(value(i, a)?.into()));
                    i += 1;
                }
                "--log-level" | "-e" | "--enclave" => {
                    value(i, a)?;
                    i += 1;
                }
                other => return Err(bad(
                    other,
                    "-r from:=to, -p name:=value, --params-file FILE, --log-level L, -e E or --",
                )),
            }
            i += 1;
        }
        Ok((ros, rest))
    }

    /// Applies the parameter sources in order on top of `params`.
    pub fn apply_params(&self, params: &mut ParamSet) -> Result<()> {
        for s in &self.params {
            match s {
                ParamSource::Assign { name, value } => {
                    params.apply_set(&format!("{name}={value}"))?
                }
                ParamSource::File(f) => params.apply_file(Path::new(f))?,
            }
        }
        Ok(())
    }

    /// The namespace, `/` by default, always absolute.
    pub fn namespace(&self) -> String {
        match self.namespace.as_deref() {
            None | Some("") => "/".to_string(),
            Some(ns) => {
                let t = ns.trim_matches('/');
                if t.is_empty() {
                    "/".to_string()
                } else {
                    format!("/{t}")
                }
            }
        }
    }

    /// A topic name after the remap rules (relative names resolve in the namespace; the
    /// first rule whose resolved `from` equals the resolved name wins).
    pub fn resolve_topic(&self, name: &str) -> String {
        let resolved = self.absolute(name);
        for (from, to) in &self.remaps {
            if self.absolute(from) == resolved {
                return self.absolute(to);
            }
        }
        resolved
    }

    fn absolute(&self, name: &str) -> String {
        if name.starts_with('/') {
            name.to_string()
        } else {
            let ns = self.namespace();
            let name = name.strip_prefix("~/").unwrap_or(name);
            if ns == "/" {
                format!("/{name}")
            } else {
                format!("{ns}/{name}")
            }
        }
    }
}
