//! Parameter changes while running, as session inputs: an accepted change of a
//! live parameter becomes an `rcl_interfaces/ParameterEvent` that the session
//! applies in receive order with the other inputs, and that a recording keeps
//! on `/parameter_events`, so that a replay applies it when the live run did.

use super::{InputRejection, Session, SessionSettings};
use crate::config::ParamSet;
use crate::messages::{Parameter, ParameterEvent, ParameterValue, Time};

/// Parameters that may change while the node runs (they only bound accepted
/// inputs); everything else is fixed when the model is built.
pub const LIVE_PARAMETERS: [&str; 3] = [
    "node.max_speed_rpm",
    "node.min_torque_nm",
    "node.max_torque_nm",
];

/// The event announcing, for node `node` (fully qualified) at `stamp`, the
/// live parameters whose values differ between `old` and `new`; None when
/// none does.
pub fn live_changes(
    node: &str,
    stamp: Time,
    old: &ParamSet,
    new: &ParamSet,
) -> Option<ParameterEvent> {
    let changed: Vec<Parameter> = LIVE_PARAMETERS
        .iter()
        .filter(|name| old.get(name) != new.get(name))
        .map(|name| Parameter {
            name: name.to_string(),
            value: ParameterValue::of(new.get(name)),
        })
        .collect();
    (!changed.is_empty()).then(|| ParameterEvent {
        stamp,
        node: node.to_string(),
        changed_parameters: changed,
        ..ParameterEvent::default()
    })
}

impl Session {
    /// The fully qualified name of the node this session runs in: parameter
    /// events of that node are applied, others ignored (all of them without
    /// a name, e.g. in the demo).
    pub fn set_node_name(&mut self, node: Option<String>) {
        self.node_name = node;
    }

    /// Apply the live parameters an event of this session's node sets (new or
    /// changed); other parameters cannot change while running and are left
    /// alone. Err: the parameter and why its value is not accepted.
    pub(super) fn apply_parameter_event(
        &mut self,
        event: &ParameterEvent,
    ) -> std::result::Result<(), InputRejection> {
        if self.node_name.as_deref() != Some(event.node.as_str()) {
            return Ok(());
        }
        let mut trial = self.params.clone();
        let live = event
            .new_parameters
            .iter()
            .chain(&event.changed_parameters)
            .filter(|p| LIVE_PARAMETERS.contains(&p.name.as_str()));
        for p in live {
            let flow = p
                .value
                .to_flow()
                .map_err(|e| InputRejection::new(&p.name, e))?;
            trial
                .apply_set(&format!("{}={flow}", p.name))
                .map_err(|e| InputRejection::new(&p.name, e.to_string()))?;
        }
        let settings = SessionSettings::from_params(&trial.typed())
            .map_err(|e| InputRejection::of(&e, "parameters"))?;
        self.set_input_limits(settings.pipeline.limits);
        self.params = trial;
        Ok(())
    }
}
