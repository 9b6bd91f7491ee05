//! The node's parameters as ROS 2 parameters: every registered parameter is declared with
//! its value, and changes through the parameter services are validated against the registry.
//! Only the input limits can change while running (`LIVE`); everything else is fixed when
//! the model is built and a change is rejected with that reason.

use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};

use ros2_client::{NodeOptions, ParameterValue};

use crate::config::{ParamSet, Value};

/// Parameters that may change while the node runs (they only bound accepted inputs).
pub use crate::session::parameter_events::LIVE_PARAMETERS as LIVE;

/// A parameter value as a ROS 2 parameter value.
pub fn to_ros(v: &Value) -> ParameterValue {
    match v {
        Value::Int(i) => ParameterValue::Integer(*i),
        Value::Float(f) => ParameterValue::Double(*f),
        Value::Word(w) => ParameterValue::String(w.clone()),
        Value::FloatList(l) => ParameterValue::DoubleArray(l.clone()),
        Value::WordList(l) => ParameterValue::StringArray(l.clone()),
        Value::Bool(b) => ParameterValue::Boolean(*b),
    }
}

/// A ROS 2 parameter value in the YAML flow syntax `--set` takes (the same
/// rule a recorded parameter event is applied with).
pub fn to_flow(v: &ParameterValue) -> Result<String, String> {
    crate::messages::ParameterValue::from(v).to_flow()
}

/// `params` with `name` set to `value`, or why that is not accepted.
pub fn check_change(
    params: &ParamSet,
    name: &str,
    value: &ParameterValue,
) -> Result<ParamSet, String> {
    let mut trial = params.clone();
    trial
        .apply_set(&format!("{name}={}", to_flow(value)?))
        .map_err(|e| e.to_string())?;
    if trial.get(name) == params.get(name) {
        return Ok(trial);
    }
    if !LIVE.contains(&name) {
        return Err(format!(
            "`{name}` cannot change while the node is running: the model is built with it; \
             restart the node with `--ros-args -p {name}:=VALUE`"
        ));
    }
    let node = trial.typed().node;
    let (lo, hi) = (node.min_torque_nm, node.max_torque_nm);
    if lo > hi {
        return Err(format!(
            "node.min_torque_nm = {lo} above node.max_torque_nm = {hi}: accepted min ≤ max"
        ));
    }
    Ok(trial)
}

/// Node options declaring every parameter of `params`, a validator over the registry, and a
/// set action that sends each accepted change of a [`LIVE`] parameter to `changes`.
pub fn node_options(params: &ParamSet, changes: Sender<ParamSet>) -> NodeOptions {
    let current = Arc::new(Mutex::new(params.clone()));
    let mut options = NodeOptions::new().enable_rosout(true);
    for (name, value) in params.iter() {
        options = options.declare_parameter(name, to_ros(value));
    }
    let for_validator = Arc::clone(&current);
    let changes = Mutex::new(changes);
    options
        .parameter_validator(Box::new(move |name, value| {
            let p = for_validator.lock().map_err(|e| e.to_string())?;
            check_change(&p, name, value).map(|_| ())
        }))
        .parameter_set_action(Box::new(move |name, value| {
            let mut p = current.lock().map_err(|e| e.to_string())?;
            let next = check_change(&p, name, value)?;
            if next != *p {
                *p = next.clone();
                let _ = changes.lock().map_err(|e| e.to_string())?.send(next);
            }
            Ok(())
        }))
}
