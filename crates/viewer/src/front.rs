//! The front door of the live view: the listener on the user's `ADDR:PORT`, which
//! bounds what clients can take. The Foxglove SDK's server has no client limit and
//! accepts client messages up to tungstenite's 64 MiB, so it listens only on an
//! ephemeral loopback port and each accepted client is relayed to it here:
//! - at most [`Limits::max_clients`] at once; a connection beyond that is closed at
//!   once (counted as refused);
//! - client → server bytes from a bucket of [`Limits::client_bytes`] refilled at
//!   [`Limits::client_bytes_per_s`]: a client sending more (an oversized or endless
//!   message, a flood) is disconnected (counted as refused);
//! - server → client bytes as fast as the client reads: a slow client only fills its
//!   own per-client queue in the SDK, which drops its oldest messages.

use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::Semaphore;

/// Server → client bytes relayed per read (a batch of messages of every topic).
const DOWNSTREAM_BUFFER: usize = 256 * 1024;

/// Bounds on the live view's clients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Clients connected at once.
    pub max_clients: usize,
    /// Messages queued per client in the SDK before its oldest are dropped.
    pub client_queue: usize,
    /// Bytes a client may send at once (its bucket), B.
    pub client_bytes: u64,
    /// Refill of that bucket, B/s.
    pub client_bytes_per_s: u64,
}

impl Default for Limits {
    /// 8 clients, 1024 messages each (about 1 s of every topic at 51.2 kHz in 10 ms
    /// blocks), 256 KiB then 16 KiB/s from each (subscriptions are a few hundred bytes).
    fn default() -> Self {
        Limits {
            max_clients: 8,
            client_queue: 1024,
            client_bytes: 256 * 1024,
            client_bytes_per_s: 16 * 1024,
        }
    }
}

/// Counters of the front door.
#[derive(Debug, Default)]
pub struct FrontStats {
    /// Clients relayed now.
    pub clients: AtomicU64,
    /// Connections closed for the limits since the start.
    pub refused: AtomicU64,
}

/// Accepts clients on `listener` for ever, relaying each to `backend` within `limits`.
pub async fn serve(
    listener: TcpListener,
    backend: SocketAddr,
    limits: Limits,
    stats: Arc<FrontStats>,
) {
    let permits = Arc::new(Semaphore::new(limits.max_clients));
    while let Ok((client, _)) = listener.accept().await {
        let Ok(permit) = permits.clone().try_acquire_owned() else {
            stats.refused.fetch_add(1, Ordering::Relaxed);
            drop(client);
            continue;
        };
        let stats = stats.clone();
        tokio::spawn(async move {
            stats.clients.fetch_add(1, Ordering::Relaxed);
            if !relay(client, backend, limits).await {
                stats.refused.fetch_add(1, Ordering::Relaxed);
            }
            stats.clients.fetch_sub(1, Ordering::Relaxed);
            drop(permit);
        });
    }
}

/// Relays one client until either side closes; false when the client overdrew its
/// byte budget.
async fn relay(client: TcpStream, backend: SocketAddr, limits: Limits) -> bool {
    let Ok(server) = TcpStream::connect(backend).await else {
        return true;
    };
    let _ = (client.set_nodelay(true), server.set_nodelay(true));
    let (mut client_rx, mut client_tx) = client.into_split();
    let (mut server_rx, mut server_tx) = server.into_split();
    let upstream = async {
        let mut bucket = Bucket::new(limits);
        let mut buf = vec![0u8; 16 * 1024];
        loop {
            match client_rx.read(&mut buf).await {
                Ok(0) | Err(_) => return true,
                Ok(n) => {
                    if !bucket.take(n as u64) {
                        return false;
                    }
                    if server_tx.write_all(&buf[..n]).await.is_err() {
                        return true;
                    }
                }
            }
        }
    };
    let downstream = async {
        // One read takes what the server wrote since the last (the sender thread logs a
        // batch at a time): one write and one wake-up of the viewer per batch, not per
        // message (tokio::io::copy's 8 KiB buffer cuts a 37 KB block in five).
        let mut buf = vec![0u8; DOWNSTREAM_BUFFER];
        loop {
            match server_rx.read(&mut buf).await {
                Ok(0) | Err(_) => return true,
                Ok(n) => {
                    if client_tx.write_all(&buf[..n]).await.is_err() {
                        return true;
                    }
                }
            }
        }
    };
    tokio::select! {
        within = upstream => within,
        _ = downstream => true,
    }
}

/// A token bucket of client bytes.
struct Bucket {
    level: f64,
    limits: Limits,
    at: Instant,
}

impl Bucket {
    fn new(limits: Limits) -> Self {
        Bucket {
            level: limits.client_bytes as f64,
            limits,
            at: Instant::now(),
        }
    }

    /// Takes `n` bytes; false when the bucket cannot give them.
    fn take(&mut self, n: u64) -> bool {
        let now = Instant::now();
        let refill =
            now.duration_since(self.at).as_secs_f64() * self.limits.client_bytes_per_s as f64;
        self.level = (self.level + refill).min(self.limits.client_bytes as f64);
        self.at = now;
        self.level -= n as f64;
        self.level >= 0.0
    }
}
