//! The live server's thread: accepts Foxglove clients, advertises the log's channels,
//! and sends each subscribed channel's messages as the simulation hands over frames.
//!
//! One thread serves every client, over non-blocking sockets, so no client can hold it
//! (and through it the simulation's queue) up: a client that reads too slowly fills its
//! write buffer to [`MAX_CLIENT_BUFFER`], after which its messages are dropped, and
//! counted, until it has caught up. The WebSocket handshake, the one exchange that must
//! wait for a client, runs on a short-lived thread of its own per connection, with a
//! timeout. Every channel's last message is kept, so a client that subscribes late gets
//! the current state at once (the `/scene` drawing, sent once at t = 0 in the log, among
//! them); after the run the server goes on serving that last state until stopped.

use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crossbeam::channel::{bounded, RecvTimeoutError, Sender};
use ferrolink_graph::mcap_log::gather::due;
use ferrolink_graph::mcap_log::pose::encode_tf;
use ferrolink_graph::mcap_log::writer::put_cdr;
use tungstenite::handshake::server::{ErrorResponse, Request, Response};
use tungstenite::http::{HeaderValue, StatusCode};
use tungstenite::protocol::WebSocketConfig;
use tungstenite::{Error as WsError, Message, WebSocket};

use super::channels::LiveLayout;
use super::protocol::{self, ClientMessage, Level};
use super::recorder::{Frame, ServerQueues, ToServer};

/// A client's bytes waiting to be written, beyond which its messages are dropped.
pub const MAX_CLIENT_BUFFER: usize = 4 << 20;
/// How long a connection may take to complete the WebSocket handshake.
const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(5);
/// How long the thread waits for a frame before it looks at its sockets again: the
/// latency of a subscription or a new connection.
const POLL: Duration = Duration::from_millis(10);
/// The id of the status message that says how the run ended.
const RUN_STATUS: &str = "ferrolink.run";

/// Counts reported when the server stops.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct ServerStats {
    /// Clients that completed the handshake.
    pub clients: u64,
    /// Message Data sent (or buffered for sending).
    pub messages: u64,
    /// Message Data dropped for clients that read too slowly.
    pub dropped: u64,
}

/// What the server says about itself in `serverInfo`.
pub struct Identity {
    /// The server's name (`ferrolink 0.1.0: diagrams/paper_lissajous.yaml`).
    pub name: String,
    /// Distinguishes this run from an earlier one on the same address.
    pub session: String,
}

/// One client: its socket (a `TcpStream`, or a test's stream) and subscriptions.
struct Client<S> {
    ws: WebSocket<S>,
    /// (channel id, subscription id).
    subs: Vec<(u32, u32)>,
    closed: bool,
    messages: u64,
    dropped: u64,
}

impl<S: Read + Write> Client<S> {
    fn new(ws: WebSocket<S>) -> Self {
        Client {
            ws,
            subs: Vec::new(),
            closed: false,
            messages: 0,
            dropped: 0,
        }
    }

    /// Queues `m`; whether it was taken (not dropped for a full buffer).
    fn send(&mut self, m: Message) -> bool {
        match self.ws.write(m) {
            Ok(()) => true,
            // Buffered; the socket takes it later.
            Err(WsError::Io(e)) if e.kind() == ErrorKind::WouldBlock => true,
            Err(WsError::WriteBufferFull(_)) => false,
            Err(_) => {
                self.closed = true;
                false
            }
        }
    }

    fn send_text(&mut self, text: String) {
        self.send(Message::text(text));
    }

    /// Sends a Message Data on every subscription of `channel`.
    fn publish(&mut self, channel: u32, t_ns: u64, payload: &[u8]) {
        for i in 0..self.subs.len() {
            let (ch, sub) = self.subs[i];
            if ch != channel {
                continue;
            }
            let mut m = Vec::with_capacity(protocol::MESSAGE_DATA_HEADER + payload.len());
            m.extend_from_slice(&protocol::message_data_header(sub, t_ns));
            m.extend_from_slice(payload);
            if self.send(Message::binary(m)) {
                self.messages += 1;
            } else if !self.closed {
                self.dropped += 1;
            }
        }
    }

    fn flush(&mut self) {
        match self.ws.flush() {
            Ok(()) => {}
            Err(WsError::Io(e)) if e.kind() == ErrorKind::WouldBlock => {}
            Err(_) => self.closed = true,
        }
    }
}

/// The server's state on its thread.
struct Server {
    layout: LiveLayout,
    identity: Identity,
    dt_ns: u64,
    clients: Vec<Client<TcpStream>>,
    /// Per advertised channel: its last message (time, payload).
    latest: Vec<Option<(u64, Vec<u8>)>>,
    /// How the run ended, once it has.
    ended: Option<(String, bool)>,
    stats: ServerStats,
}

/// A listening socket, bound before the run so that an address in use is an error
/// before any simulation.
pub struct Bound {
    listener: TcpListener,
    addr: SocketAddr,
}

impl Bound {
    /// Listens on `addr` (port 0: any free port); the error names the address and the
    /// OS's reason.
    pub fn new(addr: SocketAddr) -> Result<Self, String> {
        let fail = |e: std::io::Error| format!("--live {addr}: cannot listen there: {e}");
        let listener = TcpListener::bind(addr).map_err(fail)?;
        listener.set_nonblocking(true).map_err(fail)?;
        let addr = listener.local_addr().map_err(fail)?;
        Ok(Bound { listener, addr })
    }

    /// The address listened on (with the port the OS chose for port 0).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Starts the server thread; it runs until `stop` is set.
    pub fn spawn(
        self,
        layout: LiveLayout,
        identity: Identity,
        queues: ServerQueues,
        dt_ns: u64,
        stop: Arc<AtomicBool>,
    ) -> std::io::Result<JoinHandle<ServerStats>> {
        let mut latest: Vec<Option<(u64, Vec<u8>)>> = vec![None; layout.advertised.len()];
        if let (Some(scene), Some(last)) = (&layout.writer.scene, latest.last_mut()) {
            *last = Some((0, scene.clone()));
        }
        let server = Server {
            layout,
            identity,
            dt_ns,
            clients: Vec::new(),
            latest,
            ended: None,
            stats: ServerStats::default(),
        };
        std::thread::Builder::new()
            .name("live-server".into())
            .spawn(move || server.run(self.listener, queues, &stop))
    }
}

impl Server {
    fn run(mut self, listener: TcpListener, q: ServerQueues, stop: &AtomicBool) -> ServerStats {
        let (ready_tx, ready_rx) = bounded::<WebSocket<TcpStream>>(16);
        while !stop.load(Ordering::Relaxed) {
            accept_all(&listener, &ready_tx);
            while let Ok(ws) = ready_rx.try_recv() {
                self.greet(ws);
            }
            for i in 0..self.clients.len() {
                self.read_client(i);
            }
            match q.rx.recv_timeout(POLL) {
                Ok(first) => {
                    self.handle(first, &q.free);
                    // Whatever else is waiting, before the sockets are looked at again.
                    while let Ok(next) = q.rx.try_recv() {
                        self.handle(next, &q.free);
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
                // The recorder is gone (after the run): nothing more will come.
                Err(RecvTimeoutError::Disconnected) => std::thread::sleep(POLL),
            }
            for c in &mut self.clients {
                c.flush();
            }
            self.drop_closed();
        }
        for c in &mut self.clients {
            let _ = c.ws.close(None);
            c.flush();
        }
        self.drop_closed_all();
        self.stats
    }

    /// A client whose handshake completed: `serverInfo`, `advertise`, and how the run
    /// ended if it has.
    fn greet(&mut self, ws: WebSocket<TcpStream>) {
        let mut c = Client::new(ws);
        let meta = self.layout.metadata();
        c.send_text(protocol::server_info(
            &self.identity.name,
            &self.identity.session,
            &meta,
        ));
        c.send_text(protocol::advertise(&self.layout.advertised));
        if let Some((how, failed)) = &self.ended {
            c.send_text(run_status(how, *failed));
        }
        c.flush();
        self.stats.clients += 1;
        self.clients.push(c);
    }

    /// Reads what client `i` has sent, without waiting.
    fn read_client(&mut self, i: usize) {
        loop {
            let c = &mut self.clients[i];
            if c.closed {
                return;
            }
            let text = match c.ws.read() {
                Ok(Message::Text(t)) => t,
                Ok(Message::Close(_)) => {
                    // tungstenite queues the reply; the flush sends it.
                    c.closed = true;
                    return;
                }
                Ok(_) => continue,
                Err(WsError::Io(e)) if e.kind() == ErrorKind::WouldBlock => return,
                Err(_) => {
                    c.closed = true;
                    return;
                }
            };
            match protocol::parse_client(text.as_str()) {
                Ok(ClientMessage::Subscribe { subscriptions }) => {
                    for s in subscriptions {
                        self.subscribe(i, s.id, s.channel_id);
                    }
                }
                Ok(ClientMessage::Unsubscribe { subscription_ids }) => {
                    c.subs.retain(|(_, sub)| !subscription_ids.contains(sub));
                }
                Ok(ClientMessage::Other) => {}
                Err(e) => c.send_text(protocol::status(Level::Warning, &e, "ferrolink.client")),
            }
        }
    }

    fn subscribe(&mut self, i: usize, sub: u32, channel: u32) {
        let c = &mut self.clients[i];
        let Some(slot) = self.layout.advertised.iter().position(|a| a.id == channel) else {
            let m = format!("subscription {sub}: no channel {channel} is advertised");
            c.send_text(protocol::status(Level::Warning, &m, "ferrolink.client"));
            return;
        };
        if c.subs.iter().any(|&(_, s)| s == sub) {
            let m = format!("subscription id {sub} is already in use");
            c.send_text(protocol::status(Level::Error, &m, "ferrolink.client"));
            return;
        }
        c.subs.push((channel, sub));
        // The current state at once, rather than at the next step (or never, for
        // `/scene` or after the run).
        if let Some((t, payload)) = &self.latest[slot] {
            c.publish(channel, *t, payload);
        }
    }

    fn handle(&mut self, msg: ToServer, free: &Sender<Frame>) {
        match msg {
            ToServer::Frame(frame) => {
                self.frame(&frame);
                let _ = free.try_send(frame);
            }
            ToServer::Ended { how, failed } => {
                let text = run_status(&how, failed);
                for c in &mut self.clients {
                    c.send_text(text.clone());
                }
                self.ended = Some((how, failed));
            }
        }
    }

    /// Encodes the frame's messages as the MCAP writer does, and sends them.
    fn frame(&mut self, frame: &Frame) {
        let k = frame.step;
        let t = k * self.dt_ns;
        let mut at = 0;
        let writer = &self.layout.writer;
        for (slot, (ch, id)) in writer.channels.iter().enumerate() {
            if !due(k, ch.every) {
                continue;
            }
            let n = ch.n_values();
            let Some(values) = frame.values.get(at..at + n) else {
                return;
            };
            at += n;
            // The slot's buffer is reused from step to step.
            let entry = self.latest[slot].get_or_insert_with(|| (t, Vec::new()));
            entry.0 = t;
            entry.1.clear();
            put_cdr(&mut entry.1, values);
            publish(&mut self.clients, u32::from(*id), t, &self.latest[slot]);
        }
        if let Some((p, id)) = writer.pose.as_ref().filter(|(p, _)| due(k, p.every)) {
            let n = p.n_values();
            if let Some(v) = frame.values.get(at..at + n) {
                let slot = writer.channels.len();
                let entry = self.latest[slot].get_or_insert_with(|| (t, Vec::new()));
                entry.0 = t;
                encode_tf(&mut entry.1, t, &p.frames, v);
                publish(&mut self.clients, u32::from(*id), t, &self.latest[slot]);
            }
        }
        // Foxglove's clock follows the simulated time (the `time` capability).
        let now = protocol::time(t);
        for c in &mut self.clients {
            c.send(Message::binary(now.to_vec()));
        }
    }

    fn drop_closed(&mut self) {
        let stats = &mut self.stats;
        self.clients.retain(|c| {
            if c.closed {
                stats.messages += c.messages;
                stats.dropped += c.dropped;
            }
            !c.closed
        });
    }

    fn drop_closed_all(&mut self) {
        for c in &mut self.clients {
            c.closed = true;
        }
        self.drop_closed();
    }
}

fn publish(
    clients: &mut [Client<TcpStream>],
    channel: u32,
    t: u64,
    latest: &Option<(u64, Vec<u8>)>,
) {
    if let Some((_, payload)) = latest {
        for c in clients.iter_mut().filter(|c| !c.closed) {
            c.publish(channel, t, payload);
        }
    }
}

fn run_status(how: &str, failed: bool) -> String {
    let level = if failed { Level::Warning } else { Level::Info };
    protocol::status(level, how, RUN_STATUS)
}

/// Takes every waiting connection and hands each to a handshake thread, which passes
/// the WebSocket on to `ready` once it is established.
fn accept_all(listener: &TcpListener, ready: &Sender<WebSocket<TcpStream>>) {
    loop {
        match listener.accept() {
            Ok((stream, _)) => {
                let ready = ready.clone();
                let spawned = std::thread::Builder::new()
                    .name("live-handshake".into())
                    .spawn(move || {
                        if let Some(ws) = handshake(stream) {
                            let _ = ready.send(ws);
                        }
                    });
                // No thread to be had: the connection is refused by being dropped.
                drop(spawned);
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => return,
            // A connection reset before it was accepted, too many open files...: the
            // next poll tries again.
            Err(_) => return,
        }
    }
}

/// The WebSocket handshake on a blocking socket with timeouts; `None` for a client that
/// is not a Foxglove WebSocket client (the reply says why) or that failed.
fn handshake(stream: TcpStream) -> Option<WebSocket<TcpStream>> {
    stream.set_nonblocking(false).ok()?;
    stream.set_read_timeout(Some(HANDSHAKE_TIMEOUT)).ok()?;
    stream.set_write_timeout(Some(HANDSHAKE_TIMEOUT)).ok()?;
    // Small messages at a high rate: sent at once rather than gathered by Nagle.
    let _ = stream.set_nodelay(true);
    let config = WebSocketConfig::default()
        .write_buffer_size(64 << 10)
        .max_write_buffer_size(MAX_CLIENT_BUFFER);
    let ws = tungstenite::accept_hdr_with_config(stream, choose_subprotocol, Some(config)).ok()?;
    let s = ws.get_ref();
    s.set_read_timeout(None).ok()?;
    s.set_write_timeout(None).ok()?;
    s.set_nonblocking(true).ok()?;
    Some(ws)
}

/// Accepts a client that offers `foxglove.websocket.v1`, and says so in the reply.
fn choose_subprotocol(req: &Request, mut resp: Response) -> Result<Response, ErrorResponse> {
    let offered = req
        .headers()
        .get_all("Sec-WebSocket-Protocol")
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|p| p.trim() == protocol::SUBPROTOCOL);
    if !offered {
        let mut e = ErrorResponse::new(Some(format!(
            "this server speaks the Foxglove WebSocket protocol: offer the subprotocol {}\n",
            protocol::SUBPROTOCOL
        )));
        *e.status_mut() = StatusCode::BAD_REQUEST;
        return Err(e);
    }
    resp.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        HeaderValue::from_static(protocol::SUBPROTOCOL),
    );
    Ok(resp)
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;
    use std::rc::Rc;

    use tungstenite::protocol::Role;

    use super::*;

    /// A socket that takes nothing while `open` is false (a client that does not read),
    /// and everything once it is.
    struct Socket {
        open: Rc<Cell<bool>>,
        taken: usize,
    }

    impl Read for Socket {
        fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
            Err(ErrorKind::WouldBlock.into())
        }
    }

    impl Write for Socket {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            if self.open.get() {
                self.taken += b.len();
                Ok(b.len())
            } else {
                Err(ErrorKind::WouldBlock.into())
            }
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_client_that_does_not_read_loses_messages_past_its_buffer_and_no_more() {
        let open = Rc::new(Cell::new(false));
        let socket = Socket {
            open: open.clone(),
            taken: 0,
        };
        let config = WebSocketConfig::default()
            .write_buffer_size(64 << 10)
            .max_write_buffer_size(MAX_CLIENT_BUFFER);
        let ws = WebSocket::from_raw_socket(socket, Role::Server, Some(config));
        let mut c = Client::new(ws);
        c.subs.push((1, 9));
        c.subs.push((2, 10));
        let payload = [0u8; 1000];
        // 10 MB for one subscription while the socket takes nothing.
        for _ in 0..10_000 {
            c.publish(1, 0, &payload);
            c.flush();
        }
        assert!(!c.closed);
        // What fits in the buffer was taken, the rest dropped; nothing blocked.
        let fits = MAX_CLIENT_BUFFER / (payload.len() + protocol::MESSAGE_DATA_HEADER);
        assert!(
            c.messages <= fits as u64 && c.messages >= fits as u64 * 9 / 10,
            "{} taken, {fits} fit",
            c.messages
        );
        assert_eq!(c.messages + c.dropped, 10_000);
        // Other channels are not sent on subscription 9's or 10's behalf.
        c.publish(3, 0, &payload);
        assert_eq!(c.messages + c.dropped, 10_000);
        // The client reads again: the buffer drains and messages are taken again.
        open.set(true);
        c.flush();
        let dropped = c.dropped;
        for _ in 0..100 {
            c.publish(2, 0, &payload);
            c.flush();
        }
        assert_eq!(c.dropped, dropped);
        assert!(!c.closed);
        assert!(c.ws.get_ref().taken >= (c.messages as usize) * payload.len());
    }
}
