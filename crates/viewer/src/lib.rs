//! gearnoise-viewer: the live-view edge, a Foxglove WebSocket server (the official
//! `foxglove` SDK) beside the DDS node, so that Foxglove shows a running node, demo,
//! play or replay without a ROS install (docs/live-view.md).
//!
//! - [`LiveView::start`] serves `ws://ADDR:PORT` ([`front`]: bounded clients and
//!   client bytes; a non-loopback address is the caller's to warn about,
//!   [`is_loopback`]);
//! - [`LiveView::tap`] is the producer side, a
//!   [`gearnoise_session::session::record::RecordTap`] that the session's recorder
//!   hands every recorded message to: one channel per recorded topic, encoding `cdr`,
//!   schema encoding `ros2msg` with the bag's schema text, the bag's payload bytes,
//!   the bag's log time as timestamp. It never blocks: messages go to a bounded queue
//!   ([`QUEUE_MESSAGES`]) with `try_send`, and what does not fit is counted as dropped;
//! - a sender thread takes them from the queue in batches ([`BATCH`]) and logs them to
//!   the SDK (which queues them per subscribed client), with the [`derived`] channels:
//!   JSON twins of the harmonic levels and the comparison, and `/gearnoise/log`
//!   (`foxglove.Log`) from `/diagnostics`.
//!
//! Nothing a client sends reaches the session: the server offers no client publishing,
//! services or parameters.
#![forbid(unsafe_code)]

pub mod derived;
pub mod front;

use std::net::{IpAddr, SocketAddr, ToSocketAddrs};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{
    Context, PartialMetadata, RawChannel, Schema, WebSocketServer, WebSocketServerHandle,
};

use self::derived::Derived;
use self::front::FrontStats;
pub use self::front::Limits;
use gearnoise_recording::{TopicSpec, MESSAGE_ENCODING, SCHEMA_ENCODING};
use gearnoise_session::session::record::{RecordTap, TapStats};

// The layer below, under the name the modules here use.
use gearnoise_messages as messages;

/// Messages queued between the session's thread and the sender thread (about 1 s of
/// every topic at 51.2 kHz in 10 ms blocks with 1 kHz drive input).
pub const QUEUE_MESSAGES: usize = 2048;
/// How long the sender thread lets messages gather after the first of a batch (five
/// blocks): the viewer sees a message up to this much later. The cost of the live view
/// is per wake-up, not per byte (docs/live-view.md, measured cost): one per message
/// cost about a third of a block's CPU, one per 50 ms a tenth.
pub const BATCH: Duration = Duration::from_millis(50);
/// How long the server stays up after the last message when viewers are connected, so
/// that their queues empty before the connections close.
pub const LINGER: Duration = Duration::from_secs(1);
/// A viewer's subscriptions are taken as complete once none came for this long.
const SETTLE: Duration = Duration::from_millis(300);

/// Errors of the live view.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("live view: `{0}` is not an address to listen on ({1})")]
    Address(String, String),
    #[error("live view: cannot listen on {0}: {1}")]
    Bind(String, std::io::Error),
    #[error("live view: cannot start the Foxglove server: {0}")]
    Server(String),
}

/// Where the live view listens and what it allows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LiveOptions {
    /// Address to listen on (`live.address`; default loopback).
    pub address: String,
    /// TCP port (`live.port`; 0: any free one).
    pub port: u16,
    pub limits: Limits,
}

/// Whether `address` (an IP or a host name) resolves to loopback addresses only.
pub fn is_loopback(address: &str) -> bool {
    match (address, 0).to_socket_addrs() {
        Ok(mut addrs) => addrs.all(|a| a.ip().is_loopback()),
        Err(_) => false,
    }
}

/// Counters shared by the taps, the sender thread, the listener and the front door.
#[derive(Default)]
struct Shared {
    forwarded: AtomicU64,
    dropped: AtomicU64,
    subscriptions: AtomicU64,
    last_subscription: Mutex<Option<Instant>>,
    front: Arc<FrontStats>,
}

impl Shared {
    fn wait_for_viewer(&self, timeout: Duration) -> bool {
        let start = Instant::now();
        loop {
            let last = *self
                .last_subscription
                .lock()
                .unwrap_or_else(|e| e.into_inner());
            if last.is_some_and(|t| t.elapsed() >= SETTLE) {
                return true;
            }
            if start.elapsed() >= timeout {
                return last.is_some();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn stats(&self) -> TapStats {
        TapStats {
            forwarded: self.forwarded.load(Ordering::Relaxed),
            dropped: self.dropped.load(Ordering::Relaxed),
            clients: self.front.clients.load(Ordering::Relaxed),
            refused: self.front.refused.load(Ordering::Relaxed),
        }
    }
}

struct Subscriptions(Arc<Shared>);

impl ServerListener for Subscriptions {
    fn on_subscribe(&self, _client: Client, _channel: ChannelView) {
        self.0.subscriptions.fetch_add(1, Ordering::Relaxed);
        *self
            .0
            .last_subscription
            .lock()
            .unwrap_or_else(|e| e.into_inner()) = Some(Instant::now());
    }
}

/// What goes from a tap to the sender thread.
enum Item {
    /// A tap's new topic: (tap id, spec).
    Topic(u64, TopicSpec),
    /// A message of a tap's topic: (tap id, topic index, log time ns, payload).
    Message(u64, usize, u64, Vec<u8>),
    /// The end: the thread stops.
    End,
}

/// The running live view.
pub struct LiveView {
    runtime: tokio::runtime::Runtime,
    server: WebSocketServerHandle,
    address: SocketAddr,
    limits: Limits,
    shared: Arc<Shared>,
    tx: SyncSender<Item>,
    taps: AtomicU64,
    sender: Option<JoinHandle<()>>,
}

impl LiveView {
    /// Starts the server on `options.address:options.port` (its own runtime of one
    /// worker thread, the SDK server on an ephemeral loopback port behind the
    /// [`front`] door) and the sender thread.
    pub fn start(options: &LiveOptions) -> Result<LiveView, Error> {
        let wanted = format!("{}:{}", options.address, options.port);
        let addr: SocketAddr = match (options.address.as_str(), options.port).to_socket_addrs() {
            Ok(mut a) => a
                .next()
                .ok_or_else(|| Error::Address(options.address.clone(), "no address".into()))?,
            Err(e) => return Err(Error::Address(options.address.clone(), e.to_string())),
        };
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .thread_name("gearnoise-live")
            .enable_all()
            .build()
            .map_err(|e| Error::Server(e.to_string()))?;
        let shared = Arc::new(Shared::default());
        let ctx = Context::new();
        let server = runtime
            .block_on(
                WebSocketServer::new()
                    .name("gearnoise")
                    .bind(IpAddr::from([127, 0, 0, 1]).to_string(), 0)
                    .message_backlog_size(options.limits.client_queue)
                    .listener(Arc::new(Subscriptions(shared.clone())))
                    .tokio_runtime(runtime.handle())
                    .context(&ctx)
                    .start(),
            )
            .map_err(|e| Error::Server(e.to_string()))?;
        let backend = SocketAddr::from(([127, 0, 0, 1], server.port()));
        let listener = runtime
            .block_on(tokio::net::TcpListener::bind(addr))
            .map_err(|e| Error::Bind(wanted, e))?;
        let address = listener
            .local_addr()
            .map_err(|e| Error::Bind(addr.to_string(), e))?;
        runtime.spawn(front::serve(
            listener,
            backend,
            options.limits,
            shared.front.clone(),
        ));
        let (tx, rx) = mpsc::sync_channel(QUEUE_MESSAGES);
        let sender = std::thread::Builder::new()
            .name("gearnoise-live-send".into())
            .spawn(move || send_all(&ctx, rx))
            .map_err(|e| Error::Server(e.to_string()))?;
        Ok(LiveView {
            runtime,
            server,
            address,
            limits: options.limits,
            shared,
            tx,
            taps: AtomicU64::new(0),
            sender: Some(sender),
        })
    }

    /// The address listened on (with the port chosen for port 0).
    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// The limits in force.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// A producer handle for one recorder: its topics become channels (a topic already
    /// advertised under the same name by another tap is shared).
    pub fn tap(&self) -> Box<dyn RecordTap> {
        Box::new(LiveTap {
            id: self.taps.fetch_add(1, Ordering::Relaxed),
            tx: self.tx.clone(),
            shared: self.shared.clone(),
        })
    }

    /// Waits up to `timeout` for a first viewer to subscribe (and for its
    /// subscriptions to settle); false if none did. Channels are advertised as taps
    /// add their topics: wait after those.
    pub fn wait_for_viewer(&self, timeout: Duration) -> bool {
        self.shared.wait_for_viewer(timeout)
    }

    /// Counters so far.
    pub fn stats(&self) -> TapStats {
        self.shared.stats()
    }

    /// Sends what is queued, lets connected viewers receive it ([`LINGER`]), and stops
    /// the server. Messages tapped after this are dropped (and counted).
    pub fn finish(mut self) -> TapStats {
        let _ = self.tx.send(Item::End);
        if let Some(sender) = self.sender.take() {
            let _ = sender.join();
        }
        if self.shared.front.clients.load(Ordering::Relaxed) > 0 {
            std::thread::sleep(LINGER);
        }
        self.server.stop().wait_blocking();
        let stats = self.shared.stats();
        self.runtime.shutdown_timeout(Duration::from_millis(200));
        stats
    }
}

/// The producer side: hands each message to the sender thread without blocking.
struct LiveTap {
    id: u64,
    tx: SyncSender<Item>,
    shared: Arc<Shared>,
}

impl RecordTap for LiveTap {
    fn topic(&mut self, spec: &TopicSpec) {
        // Topics come while the recorder is set up, before any message: waiting here
        // for room costs no block.
        let _ = self.tx.send(Item::Topic(self.id, spec.clone()));
    }

    fn message(&mut self, index: usize, log_ns: u64, payload: Vec<u8>) {
        match self
            .tx
            .try_send(Item::Message(self.id, index, log_ns, payload))
        {
            Ok(()) => self.shared.forwarded.fetch_add(1, Ordering::Relaxed),
            Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => {
                self.shared.dropped.fetch_add(1, Ordering::Relaxed)
            }
        };
    }

    fn stats(&self) -> TapStats {
        self.shared.stats()
    }

    fn wait_for_reader(&self, timeout: Duration) -> bool {
        self.shared.wait_for_viewer(timeout)
    }
}

/// One recorded topic on the server.
struct Served {
    channel: Arc<RawChannel>,
    derived: Option<Arc<Derived>>,
}

/// The sender thread: queue → SDK channels, until [`Item::End`], in batches: it waits
/// for a first item, lets [`BATCH`] pass, then takes everything queued. The session's
/// thread wakes it (a futex call) only for that first item, and the server's thread, the
/// front door's relay and the viewer wake once for the batch instead of once a message.
fn send_all(ctx: &Arc<Context>, rx: Receiver<Item>) {
    let mut sender = Sender::default();
    while let Ok(first) = rx.recv() {
        std::thread::sleep(BATCH);
        for item in std::iter::once(first).chain(rx.try_iter()) {
            if !sender.handle(ctx, item) {
                return;
            }
        }
    }
}

/// The sender thread's channels.
#[derive(Default)]
struct Sender {
    /// Per tap, its topics in order.
    taps: std::collections::HashMap<u64, Vec<Arc<Served>>>,
    /// Channels by topic name, shared between taps.
    by_topic: std::collections::HashMap<String, Arc<Served>>,
}

impl Sender {
    /// Serves one item; false at [`Item::End`].
    fn handle(&mut self, ctx: &Arc<Context>, item: Item) -> bool {
        match item {
            Item::Topic(tap, spec) => {
                let served = match self.by_topic.get(&spec.topic) {
                    Some(s) => s.clone(),
                    None => {
                        let Some(s) = serve(ctx, &spec) else {
                            return true;
                        };
                        let s = Arc::new(s);
                        self.by_topic.insert(spec.topic.clone(), s.clone());
                        s
                    }
                };
                self.taps.entry(tap).or_default().push(served);
            }
            Item::Message(tap, index, log_ns, payload) => {
                let Some(s) = self.taps.get(&tap).and_then(|t| t.get(index)) else {
                    return true;
                };
                let meta = PartialMetadata {
                    log_time: Some(log_ns),
                };
                s.channel.log_with_meta(&payload, meta);
                if let Some(d) = &s.derived {
                    d.log(&payload, log_ns);
                }
            }
            Item::End => return false,
        }
        true
    }
}

/// The channel of a recorded topic: its bag schema and encoding.
fn serve(ctx: &Arc<Context>, spec: &TopicSpec) -> Option<Served> {
    let channel = ctx
        .channel_builder(spec.topic.as_str())
        .message_encoding(MESSAGE_ENCODING)
        .schema(Schema::new(
            spec.type_name.as_str(),
            SCHEMA_ENCODING,
            spec.schema_text.clone().into_bytes(),
        ))
        .build_raw()
        .ok()?;
    let derived = Derived::of(ctx, &spec.topic, &spec.type_name).map(Arc::new);
    Some(Served { channel, derived })
}
