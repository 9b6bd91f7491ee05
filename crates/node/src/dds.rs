//! The DDS context of the node and its tools: `ROS_DOMAIN_ID`, `ROS_LOCALHOST_ONLY=1` and
//! `ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST` (none of which ros2-client reads itself).

use std::net::{IpAddr, Ipv4Addr};

use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::Context;

use crate::error::{NodeError, Result};
use gearnoise_core::error::Error as ModelError;

/// What the ROS environment variables ask of DDS.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DdsEnv {
    /// `ROS_DOMAIN_ID` (default 0; accepted 0..=232 as in ROS 2).
    pub domain_id: u16,
    /// Discovery and traffic restricted to the loopback interface.
    pub localhost_only: bool,
}

impl DdsEnv {
    /// Reads `ROS_DOMAIN_ID`, `ROS_LOCALHOST_ONLY` and `ROS_AUTOMATIC_DISCOVERY_RANGE`.
    pub fn from_env() -> Result<Self> {
        Self::from_vars(|k| std::env::var(k).ok())
    }

    /// As [`Self::from_env`], with the variables from `var`.
    pub fn from_vars(var: impl Fn(&str) -> Option<String>) -> Result<Self> {
        let domain_id = match var("ROS_DOMAIN_ID").map(|s| s.trim().to_string()) {
            None => 0,
            Some(s) if s.is_empty() => 0,
            Some(s) => s.parse::<u16>().ok().filter(|d| *d <= 232).ok_or_else(|| {
                ModelError::invalid("ROS_DOMAIN_ID", &s, "an integer in [0, 232]")
            })?,
        };
        let range = var("ROS_AUTOMATIC_DISCOVERY_RANGE").map(|s| s.trim().to_ascii_uppercase());
        let localhost_only = match range.as_deref() {
            Some("LOCALHOST") => true,
            Some("SUBNET") | Some("OFF") | Some("SYSTEM_DEFAULT") | Some("") | None => {
                var("ROS_LOCALHOST_ONLY").is_some_and(|s| s.trim() == "1")
            }
            Some(other) => {
                return Err(ModelError::invalid(
                    "ROS_AUTOMATIC_DISCOVERY_RANGE",
                    other,
                    "LOCALHOST, SUBNET, OFF or SYSTEM_DEFAULT",
                )
                .into())
            }
        };
        Ok(DdsEnv {
            domain_id,
            localhost_only,
        })
    }

    /// A ros2-client context on this domain, restricted to 127.0.0.1 when localhost-only.
    pub fn context(&self) -> Result<Context> {
        let mut builder = DomainParticipantBuilder::new(self.domain_id);
        if self.localhost_only {
            builder = builder.with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)]);
        }
        let participant = builder
            .build()
            .map_err(|e| NodeError::dds("creating the domain participant", e))?;
        Context::from_domain_participant(participant)
            .map_err(|e| NodeError::dds("creating the context", e))
    }
}
