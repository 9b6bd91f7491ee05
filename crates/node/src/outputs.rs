//! Publishing a session's outputs on DDS outside the node loop (`gearnoise demo --dds`).

use std::time::Duration;

use ros2_client::{Node, NodeName, NodeOptions, Publisher};

use super::topics::{advertise, wait_for_discovery, SpinnerThread};
use super::DdsEnv;
use crate::error::{NodeError, Result};
use crate::messages::{HarmonicSpl, VibrationBlock};
use crate::session::topics::{self as table, TopicNames};
use crate::session::{Emitted, Output};

/// A DDS participant publishing `VibrationBlock` and `HarmonicSpl` with the node's QoS.
pub struct OutputPublisher {
    node: Node,
    vibration: Publisher<VibrationBlock>,
    harmonics: Publisher<HarmonicSpl>,
    spinner: Option<SpinnerThread>,
    /// Messages the writers refused (full send window).
    pub failures: u64,
}

impl OutputPublisher {
    /// A node `name` on the domain and interfaces `env` allows, publishing on `names`.
    pub fn new(env: DdsEnv, name: &str, names: &TopicNames) -> Result<Self> {
        let context = env.context()?;
        let node_name = NodeName::new("/", name).map_err(|e| NodeError::dds("node name", e))?;
        let mut node = context
            .new_node(node_name, NodeOptions::new().enable_rosout(false))
            .map_err(|e| NodeError::dds("creating the node", e))?;
        let vibration = advertise(&mut node, &names.vibration, &table::VIBRATION)?;
        let harmonics = advertise(&mut node, &names.harmonics, &table::HARMONICS)?;
        let spinner = Some(SpinnerThread::start(&mut node)?);
        Ok(OutputPublisher {
            node,
            vibration,
            harmonics,
            spinner,
            failures: 0,
        })
    }

    /// Waits up to `timeout` for a subscriber of the vibration topic (then half a
    /// second more for the match to settle); whether one was found.
    pub fn wait_for_subscriber(&self, timeout: Duration) -> bool {
        wait_for_discovery(timeout, None, || {
            self.vibration.get_subscription_count(&self.node) > 0
        })
    }

    /// Publishes one output.
    pub fn publish(&mut self, e: &Emitted) {
        let ok = match &e.output {
            Output::Vibration(m) => self.vibration.publish(m.clone()).is_ok(),
            Output::Harmonics(m) => self.harmonics.publish(m.clone()).is_ok(),
            // The demo feeds no measured stream, so it makes no comparison.
            Output::Comparison(_) => true,
        };
        if !ok {
            self.failures += 1;
        }
    }
}

impl Drop for OutputPublisher {
    fn drop(&mut self) {
        if let Some(s) = self.spinner.take() {
            s.stop(&self.node);
        }
    }
}
