//! What the live server advertises: the MCAP log's channels, taken from the same
//! layout (`mcap_log::layout::channel_plans`, `mcap_log::pose`), so a Foxglove layout
//! made on a log opens the live view as it is: same topics, schema names, schema texts
//! (ros2msg), message encoding (CDR), `/tf` and `/scene`.

use std::collections::BTreeMap;

use ferrolink_graph::mcap_log::layout::channel_plans;
use ferrolink_graph::mcap_log::pose::{scene_json, SCENE_SCHEMA, TF_SCHEMA};
use ferrolink_graph::mcap_log::WriterLayout;
use ferrolink_graph::Plan;

use super::protocol::Advertised;

/// The layout of the live view: the MCAP writer's (which steps carry which values) and
/// the channels as advertised.
pub struct LiveLayout {
    /// Channels, pose and scene, as the MCAP writer lays them out; a channel's `u16` is
    /// its advertised id.
    pub writer: WriterLayout,
    /// Every channel, in the writer's slot order: the block channels, then `/tf` and
    /// `/scene` when the diagram logs a pose.
    pub advertised: Vec<Advertised>,
}

impl LiveLayout {
    /// The layout of `plan`'s log. Channel ids count from 1 in the log's order.
    pub fn new(plan: &Plan) -> Self {
        let mut advertised = Vec::new();
        let mut channels = Vec::new();
        for (i, ch) in channel_plans(plan).into_iter().enumerate() {
            let id = i as u16 + 1;
            advertised.push(Advertised {
                id: u32::from(id),
                topic: ch.topic.clone(),
                encoding: "cdr",
                schema_name: ch.schema_name.clone(),
                schema: ch.schema_text.clone(),
                schema_encoding: "ros2msg",
            });
            channels.push((ch, id));
        }
        let next = channels.len() as u16 + 1;
        let (pose, scene) = match &plan.pose {
            None => (None, None),
            Some(p) => {
                advertised.push(Advertised {
                    id: u32::from(next),
                    topic: "/tf".into(),
                    encoding: "cdr",
                    schema_name: "tf2_msgs/msg/TFMessage".into(),
                    schema: TF_SCHEMA.into(),
                    schema_encoding: "ros2msg",
                });
                advertised.push(Advertised {
                    id: u32::from(next) + 1,
                    topic: "/scene".into(),
                    encoding: "json",
                    schema_name: "foxglove.SceneUpdate".into(),
                    schema: SCENE_SCHEMA.into(),
                    schema_encoding: "jsonschema",
                });
                (
                    Some((p.clone(), next)),
                    Some(scene_json(&p.frames).into_bytes()),
                )
            }
        };
        LiveLayout {
            writer: WriterLayout {
                channels,
                pose,
                scene,
                // Unused: nothing is cut into chunks here.
                chunk_bytes: 0,
            },
            advertised,
        }
    }

    /// The most values one step carries (step 0, where every rate is due).
    pub fn max_values_per_step(&self) -> usize {
        let ch: usize = self.writer.channels.iter().map(|(c, _)| c.n_values()).sum();
        ch + self.writer.pose.as_ref().map_or(0, |(p, _)| p.n_values())
    }

    /// The channel metadata of the log (labels, units, kinds), for the `serverInfo`
    /// message's free-form metadata: `topic` -> JSON object.
    pub fn metadata(&self) -> Vec<(&str, String)> {
        self.writer
            .channels
            .iter()
            .map(|(c, _)| {
                let m: BTreeMap<&str, &str> = c
                    .metadata
                    .iter()
                    .map(|(k, v)| (k.as_str(), v.as_str()))
                    .collect();
                (
                    c.topic.as_str(),
                    serde_json::to_string(&m).unwrap_or_default(),
                )
            })
            .collect()
    }
}
