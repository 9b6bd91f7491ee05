//! `--set-param`: setting parameters through the node's `set_parameters` service.

use std::time::{Duration, Instant};

use ros2_client::rcl_interfaces::{SetParametersRequest, SetParametersResponse};
use ros2_client::{Client, Name, Node, Parameter, ServiceMapping, ServiceTypeName};
use serde_json::json;

use gearnoise_core::config::Value;
use gearnoise_core::error::Error;
use gearnoise_node::error::{NodeError, Result};
use gearnoise_node::params::to_ros;
use gearnoise_node::topics::qos_profile;
use gearnoise_session::session::topics::TopicQos;

use crate::line;

/// A client of a node's `set_parameters` service.
pub(crate) type ParamClient = Client<SetParametersRequest, SetParametersResponse>;

/// The client of the `set_parameters` service of `set_node` (fully qualified).
pub(crate) fn client(node: &mut Node, set_node: &str) -> Result<ParamClient> {
    let sq = qos_profile(TopicQos {
        reliable: true,
        transient_local: false,
        depth: 10,
    });
    let (ns, base) = set_node.rsplit_once('/').unwrap_or(("/", set_node));
    let ns = if ns.is_empty() { "/" } else { ns };
    node.create_client::<SetParametersRequest, SetParametersResponse>(
        ServiceMapping::Enhanced,
        &Name::new(
            &format!("{}/{base}", ns.trim_end_matches('/')).replace("//", "/"),
            "set_parameters",
        )
        .map_err(|e| NodeError::dds("service name", e))?,
        &ServiceTypeName::new("rcl_interfaces", "SetParameters"),
        sq.clone(),
        sq,
    )
    .map_err(|e| NodeError::dds("parameter client", e))
}

/// Sets each `name=value` of `assignments` in turn, printing one line per result.
pub(crate) fn set_all(client: &ParamClient, assignments: &[String]) -> Result<()> {
    for assignment in assignments {
        let (pname, v) = parse(assignment)?;
        let req = SetParametersRequest {
            parameter: vec![Parameter {
                name: pname.to_string(),
                value: to_ros(&v),
            }
            .into()],
        };
        match request(client, req) {
            Some(r) => {
                for res in r.results {
                    line(
                        json!({"kind": "set_parameter", "name": pname, "successful": res.successful, "reason": res.reason}),
                    );
                }
            }
            None => line(json!({"kind": "set_parameter", "name": pname, "error": "no response"})),
        }
    }
    Ok(())
}

/// `name=value` as the name and the value (YAML: a bool, an integer, a float, else a word).
fn parse(assignment: &str) -> Result<(&str, Value)> {
    let (pname, text) = assignment
        .split_once('=')
        .ok_or_else(|| Error::invalid("--set-param", assignment, "name=value"))?;
    let value: serde_norway::Value = serde_norway::from_str(text)
        .map_err(|e| Error::invalid("--set-param", text, e.to_string()))?;
    let v = match value {
        serde_norway::Value::Bool(b) => Value::Bool(b),
        serde_norway::Value::Number(x) if x.is_i64() => Value::Int(x.as_i64().unwrap_or(0)),
        serde_norway::Value::Number(x) => Value::Float(x.as_f64().unwrap_or(f64::NAN)),
        _ => Value::Word(text.to_string()),
    };
    Ok((pname, v))
}

/// The answer to `req`: up to 5 tries, each waiting 2 s for the response.
fn request(client: &ParamClient, req: SetParametersRequest) -> Option<SetParametersResponse> {
    for _ in 0..5 {
        let Ok(id) = client.send_request(req.clone()) else {
            std::thread::sleep(Duration::from_millis(200));
            continue;
        };
        let t = Instant::now();
        while t.elapsed() < Duration::from_secs(2) {
            if let Ok(Some((rid, resp))) = client.receive_response() {
                if rid == id {
                    return Some(resp);
                }
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
    None
}
