//! Typed topics, publishers and subscriptions with the QoS of the topic table
//! (`session::topics`), the spinner thread, and the one wait for DDS discovery.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::{Name, Node, Publisher, QosProfile, Subscription};

use crate::error::{NodeError, Result};
use crate::messages::RosMessage;
use crate::session::topics::{Topic, TopicQos};
use gearnoise_core::error::Error as ModelError;

/// The ros2-client QoS of a [`TopicQos`]. Reliable writers never block the loop: a full
/// send window fails the publish (counted) instead of waiting.
pub fn qos_profile(q: TopicQos) -> QosProfile {
    QosProfile::publisher_default()
        .reliability(if q.reliable {
            Reliability::Reliable {
                when_full: WhenFull::Fail,
            }
        } else {
            Reliability::BestEffort
        })
        .durability(if q.transient_local {
            Durability::TransientLocal
        } else {
            Durability::Volatile
        })
        .history(History::KeepLast { depth: q.depth })
}

fn topic<M: RosMessage>(
    node: &Node,
    name: &str,
    q: TopicQos,
) -> Result<ros2_client::dds::rustdds::Topic> {
    let parsed = Name::parse(name).map_err(|e| {
        ModelError::invalid("topic name", name, format!("a ROS 2 topic name ({e:?})"))
    })?;
    node.create_topic(&parsed, M::TYPE.message_type_name(), &qos_profile(q))
        .map_err(|e| NodeError::dds(&format!("creating topic {name}"), e))
}

/// A publisher of `M` on `name` with QoS `q`.
pub fn publisher<M: RosMessage + serde::Serialize>(
    node: &mut Node,
    name: &str,
    q: TopicQos,
) -> Result<Publisher<M>> {
    let t = topic::<M>(node, name, q)?;
    node.create_publisher(&t, Some(qos_profile(q)))
        .map_err(|e| NodeError::dds(&format!("creating a publisher on {name}"), e))
}

/// A subscription to `M` on `name` with QoS `q`.
pub fn subscription<M: RosMessage + 'static>(
    node: &mut Node,
    name: &str,
    q: TopicQos,
) -> Result<Subscription<M>> {
    let t = topic::<M>(node, name, q)?;
    node.create_subscription(&t, Some(qos_profile(q)))
        .map_err(|e| NodeError::dds(&format!("subscribing to {name}"), e))
}

/// A publisher of the table's `topic` on `name` (its default name or a remap).
pub fn advertise<M: RosMessage + serde::Serialize>(
    node: &mut Node,
    name: &str,
    topic: &Topic<M>,
) -> Result<Publisher<M>> {
    publisher(node, name, topic.qos)
}

/// A subscription to the table's `topic` on `name` (its default name or a remap).
pub fn subscribe<M: RosMessage + 'static>(
    node: &mut Node,
    name: &str,
    topic: &Topic<M>,
) -> Result<Subscription<M>> {
    subscription(node, name, topic.qos)
}

/// Runs the node's spinner (discovery, parameter services) on its own thread.
pub struct SpinnerThread(Option<std::thread::JoinHandle<()>>);

impl SpinnerThread {
    /// Starts the spinner of `node`.
    pub fn start(node: &mut Node) -> Result<Self> {
        let spinner = node
            .spinner()
            .map_err(|e| NodeError::dds("starting the spinner", e))?;
        let handle = std::thread::Builder::new()
            .name("ros-spinner".into())
            .spawn(move || {
                let _ = futures::executor::block_on(spinner.spin());
            })
            .map_err(|e| NodeError::dds("starting the spinner thread", e))?;
        Ok(SpinnerThread(Some(handle)))
    }

    /// Stops the spinner of `node` and waits for its thread.
    pub fn stop(mut self, node: &Node) {
        node.stop_spinner();
        if let Some(h) = self.0.take() {
            let _ = h.join();
        }
    }
}

/// How often [`wait_for_discovery`] looks again.
const DISCOVERY_POLL: Duration = Duration::from_millis(20);
/// How long [`wait_for_discovery`] lets a found match settle (the peer's side of the
/// match, e.g. its reader of the first samples, may still be on its way).
pub const DISCOVERY_SETTLE: Duration = Duration::from_millis(500);

/// Waits up to `timeout` for DDS discovery: until `matched()` (then [`DISCOVERY_SETTLE`]
/// more) or until `stop` is set; whether it matched. `matched` is asked every 20 ms.
pub fn wait_for_discovery(
    timeout: Duration,
    stop: Option<&AtomicBool>,
    mut matched: impl FnMut() -> bool,
) -> bool {
    let deadline = Instant::now() + timeout;
    let stopped = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    while Instant::now() < deadline && !stopped() {
        if matched() {
            std::thread::sleep(DISCOVERY_SETTLE);
            return true;
        }
        std::thread::sleep(DISCOVERY_POLL);
    }
    false
}

/// The wall clock, ns since the Unix epoch.
pub fn wall_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_discovery_wait_settles_after_a_match_and_gives_up_on_timeout_or_stop() {
        // Matched on the third look: about two polls, then the settling time.
        let (mut looks, t) = (0, Instant::now());
        assert!(wait_for_discovery(Duration::from_secs(5), None, || {
            looks += 1;
            looks == 3
        }));
        assert_eq!(looks, 3);
        assert!(t.elapsed() >= DISCOVERY_SETTLE + 2 * DISCOVERY_POLL);
        // Never matched: false once the timeout has passed, without settling.
        let t = Instant::now();
        assert!(!wait_for_discovery(
            Duration::from_millis(100),
            None,
            || false
        ));
        let waited = t.elapsed();
        assert!(
            waited >= Duration::from_millis(100) && waited < DISCOVERY_SETTLE,
            "{waited:?}"
        );
        // Stopped: false at once, without asking.
        let stop = AtomicBool::new(true);
        let t = Instant::now();
        assert!(!wait_for_discovery(
            Duration::from_secs(5),
            Some(&stop),
            || { panic!("asked after the stop") }
        ));
        assert!(t.elapsed() < Duration::from_secs(1));
    }
}
