//! The Foxglove WebSocket protocol v1 (subprotocol `foxglove.websocket.v1`), the part a
//! server streaming a simulation needs: `serverInfo`, `advertise` and `status` (JSON
//! text messages), Message Data (binary opcode 1) and Time (binary opcode 2) from the
//! server; `subscribe` and `unsubscribe` from the client. Anything else a client sends
//! (parameters, services, client publishing: capabilities this server does not declare)
//! is ignored.

use serde::Deserialize;
use serde_json::{json, Value};

/// The WebSocket subprotocol of this version of the protocol.
pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";

/// Binary opcode of a message on a subscription.
pub const OP_MESSAGE_DATA: u8 = 0x01;
/// Binary opcode of the server's current time.
pub const OP_TIME: u8 = 0x02;
/// Bytes before a Message Data payload: opcode, subscription id, timestamp.
pub const MESSAGE_DATA_HEADER: usize = 1 + 4 + 8;

/// One advertised channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Advertised {
    /// Channel id, unique on the server.
    pub id: u32,
    /// Topic, as in the MCAP log (`/quad`, `/tf`).
    pub topic: String,
    /// Message encoding: `cdr` or `json`.
    pub encoding: &'static str,
    /// Schema name (`ferrolink/msg/Quadrotor`, `tf2_msgs/msg/TFMessage`).
    pub schema_name: String,
    /// Schema text.
    pub schema: String,
    /// Schema encoding: `ros2msg` or `jsonschema`.
    pub schema_encoding: &'static str,
}

/// The `serverInfo` message: the `time` capability, because the server publishes the
/// simulated time (Foxglove's clock then follows the simulation, at whatever pace).
pub fn server_info(name: &str, session: &str, metadata: &[(&str, String)]) -> String {
    let meta: serde_json::Map<String, Value> = metadata
        .iter()
        .map(|(k, v)| (k.to_string(), Value::String(v.clone())))
        .collect();
    json!({
        "op": "serverInfo",
        "name": name,
        "capabilities": ["time"],
        "supportedEncodings": [],
        "metadata": meta,
        "sessionId": session,
    })
    .to_string()
}

/// The `advertise` message for `channels`.
pub fn advertise(channels: &[Advertised]) -> String {
    let list: Vec<Value> = channels
        .iter()
        .map(|c| {
            json!({
                "id": c.id,
                "topic": c.topic,
                "encoding": c.encoding,
                "schemaName": c.schema_name,
                "schema": c.schema,
                "schemaEncoding": c.schema_encoding,
            })
        })
        .collect();
    json!({ "op": "advertise", "channels": list }).to_string()
}

/// Level of a `status` message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// 0
    Info = 0,
    /// 1
    Warning = 1,
    /// 2
    Error = 2,
}

/// A `status` message; a later one with the same `id` replaces it in the client.
pub fn status(level: Level, message: &str, id: &str) -> String {
    json!({ "op": "status", "level": level as u8, "message": message, "id": id }).to_string()
}

/// The 13 bytes before a Message Data payload.
pub fn message_data_header(subscription: u32, t_ns: u64) -> [u8; MESSAGE_DATA_HEADER] {
    let mut h = [0u8; MESSAGE_DATA_HEADER];
    h[0] = OP_MESSAGE_DATA;
    h[1..5].copy_from_slice(&subscription.to_le_bytes());
    h[5..13].copy_from_slice(&t_ns.to_le_bytes());
    h
}

/// A Time message.
pub fn time(t_ns: u64) -> [u8; 9] {
    let mut m = [0u8; 9];
    m[0] = OP_TIME;
    m[1..9].copy_from_slice(&t_ns.to_le_bytes());
    m
}

/// One requested subscription.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub struct Subscription {
    /// Chosen by the client; Message Data carries it.
    pub id: u32,
    /// An advertised channel.
    #[serde(rename = "channelId")]
    pub channel_id: u32,
}

/// A text message from a client.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(tag = "op")]
pub enum ClientMessage {
    /// Start streaming these channels.
    #[serde(rename = "subscribe")]
    Subscribe {
        /// The subscriptions.
        subscriptions: Vec<Subscription>,
    },
    /// Stop streaming these subscriptions.
    #[serde(rename = "unsubscribe")]
    Unsubscribe {
        /// Ids from earlier `subscribe` messages.
        #[serde(rename = "subscriptionIds")]
        subscription_ids: Vec<u32>,
    },
    /// An operation this server does not offer.
    #[serde(other)]
    Other,
}

/// Parses a client's text message; `Err` says what was wrong (for a status reply).
pub fn parse_client(text: &str) -> Result<ClientMessage, String> {
    serde_json::from_str(text).map_err(|e| format!("cannot read the client's message: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn client_messages_parse_by_op() {
        assert_eq!(
            parse_client(r#"{"op":"subscribe","subscriptions":[{"id":3,"channelId":7}]}"#),
            Ok(ClientMessage::Subscribe {
                subscriptions: vec![Subscription {
                    id: 3,
                    channel_id: 7
                }]
            })
        );
        assert_eq!(
            parse_client(r#"{"op":"unsubscribe","subscriptionIds":[3, 4]}"#),
            Ok(ClientMessage::Unsubscribe {
                subscription_ids: vec![3, 4]
            })
        );
        assert_eq!(
            parse_client(r#"{"op":"getParameters","parameterNames":[]}"#),
            Ok(ClientMessage::Other)
        );
        assert!(parse_client(r#"{"op":"subscribe"}"#).is_err());
        assert!(parse_client("not json").is_err());
    }

    #[test]
    fn binary_headers_are_little_endian() {
        let h = message_data_header(0x0102_0304, 1_500_000_000);
        assert_eq!(h[0], 1);
        assert_eq!(&h[1..5], &[4, 3, 2, 1]);
        assert_eq!(
            u64::from_le_bytes(h[5..13].try_into().unwrap()),
            1_500_000_000
        );
        let t = time(7);
        assert_eq!(
            (t[0], u64::from_le_bytes(t[1..].try_into().unwrap())),
            (2, 7)
        );
    }

    #[test]
    fn advertise_names_schema_and_encodings() {
        let a = advertise(&[Advertised {
            id: 1,
            topic: "/quad".into(),
            encoding: "cdr",
            schema_name: "ferrolink/msg/Quadrotor".into(),
            schema: "float64[3] pos\n".into(),
            schema_encoding: "ros2msg",
        }]);
        let v: Value = serde_json::from_str(&a).unwrap();
        assert_eq!(v["op"], "advertise");
        let c = &v["channels"][0];
        assert_eq!(c["id"], 1);
        assert_eq!(c["topic"], "/quad");
        assert_eq!(c["encoding"], "cdr");
        assert_eq!(c["schemaName"], "ferrolink/msg/Quadrotor");
        assert_eq!(c["schemaEncoding"], "ros2msg");
        assert_eq!(c["schema"], "float64[3] pos\n");
        let s: Value = serde_json::from_str(&server_info("x", "1", &[])).unwrap();
        assert_eq!(s["capabilities"][0], "time");
    }
}
