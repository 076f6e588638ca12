//! MCAP logging: every logged block as a CDR channel with a ros2msg schema generated
//! from its ports, written by a thread of its own, so encoding overlaps the simulation.
//!
//! - one channel per block, one field per port (`float64`, or `float64[N]`);
//! - `log_time = publish_time = k·dt` in integer nanoseconds from the step counter;
//! - attachments: every source file as loaded (diagram files and the data files blocks
//!   read), and the resolved parameters;
//! - metadata `run` (seed, dt, stop, solver, tool, diagram hash, command line) at the
//!   start and `run_end` (status, reason, step, time) at the end, also after a failure;
//! - metadata `report` (the resolved `report:` section, see [`report_record`]) when the
//!   diagram has one;
//! - the simulation thread copies floats into preallocated batches and hands them over a
//!   bounded queue ([`handoff`]: backpressure, bounded memory); nothing allocates per
//!   step, blocked or not;
//! - the same plan and seed give a byte-identical file (no wall-clock anywhere,
//!   single-threaded zstd).

pub mod handoff;
pub mod layout;
pub mod pose;
pub mod read;
pub mod recover;
pub mod report_record;
pub mod run_record;
pub mod scan;
pub mod writer;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use crate::passes::plan::Plan;
use crate::recorder::{RecordError, Recorder};
use crate::sim::{Outcome, Status};
use handoff::{bounded, Receiver, Sender};
use layout::{channel_plans, ChannelPlan};
pub use run_record::RunInfo;
use writer::{run_writer, Batch, ToWriter, WriteStats};

/// Batches in flight between the threads: bounds the memory of any run.
const POOL: usize = 4;
/// Float values per batch (about 512 KiB).
const BATCH_VALUES: usize = 65_536;

/// A [`Recorder`] writing an MCAP file.
pub struct McapRecorder {
    path: PathBuf,
    info: RunInfo,
    /// The file, when [`McapRecorder::create`] opened it before the run.
    file: Option<File>,
    running: Option<Running>,
    stats: Option<WriteStats>,
}

struct Running {
    layout: Arc<WriterLayout>,
    tx: Sender<ToWriter>,
    free: Receiver<Batch>,
    current: Batch,
    steps_per_batch: usize,
    error: Arc<Mutex<Option<String>>>,
    handle: JoinHandle<Result<WriteStats, String>>,
}

impl McapRecorder {
    /// A recorder that will create `path` when the run begins.
    pub fn new(path: &Path, info: RunInfo) -> Self {
        McapRecorder {
            path: path.to_path_buf(),
            info,
            file: None,
            running: None,
            stats: None,
        }
    }

    /// A recorder with `path` created now: a folder that is missing or not writable is
    /// then an error before the simulation has cost anything (create it once the
    /// diagram has compiled, so that a diagram error leaves an existing log alone).
    /// The error names the path and the OS's reason.
    pub fn create(path: &Path, info: RunInfo) -> Result<Self, String> {
        let file = File::create(path).map_err(|e| create_error(path, &e))?;
        Ok(McapRecorder {
            file: Some(file),
            ..Self::new(path, info)
        })
    }

    /// Messages and bytes written, once the run has ended.
    pub fn stats(&self) -> Option<WriteStats> {
        self.stats
    }

    fn send_current(r: &mut Running) -> Result<(), RecordError> {
        let next = r.free.recv().ok_or("the log writer thread stopped")?;
        let full = std::mem::replace(&mut r.current, next);
        r.tx.send(ToWriter::Batch(full))
            .map_err(|_| "the log writer thread stopped")?;
        Ok(())
    }
}

/// The writer with schemas, channels, attachments, the `run` record and the scene
/// written, and the channel ids of the layout.
type Opened = (mcap::Writer<BufWriter<File>>, WriterLayout);

/// What the writer thread needs to encode a batch.
pub struct WriterLayout {
    /// The block channels and their ids.
    pub channels: Vec<(ChannelPlan, u16)>,
    /// The pose and the `/tf` channel id.
    pub pose: Option<(crate::passes::plan::PosePlan, u16)>,
}

impl WriterLayout {
    /// Values appended to a batch for step `k`.
    fn values_at(&self, k: u64) -> usize {
        let ch: usize = self
            .channels
            .iter()
            .filter(|(c, _)| k % c.every == 0)
            .map(|(c, _)| c.n_values())
            .sum();
        ch + self
            .pose
            .as_ref()
            .filter(|(p, _)| k % p.every == 0)
            .map_or(0, |(p, _)| 3 + p.attitude.len())
    }
}

fn create_error(path: &Path, e: &std::io::Error) -> String {
    format!("cannot create the log {}: {e}", path.display())
}

/// Writes everything but the messages; any error names `path` and the OS's reason.
fn open_writer(file: File, path: &Path, plan: &Plan, info: &RunInfo) -> Result<Opened, String> {
    let failed = |e: mcap::McapError| {
        format!(
            "cannot write the log {}: {}",
            path.display(),
            writer::reason(&e)
        )
    };
    open_writer_inner(file, plan, info).map_err(failed)
}

fn open_writer_inner(file: File, plan: &Plan, info: &RunInfo) -> Result<Opened, mcap::McapError> {
    let options = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        // Single-threaded zstd: measured faster here, and deterministic.
        .compression_threads(0)
        .library(info.tool.clone());
    let mut w = options.create(BufWriter::with_capacity(1 << 20, file))?;
    let mut layout = Vec::new();
    let mut schema_ids: BTreeMap<String, u16> = BTreeMap::new();
    let plans = channel_plans(plan);
    let report = report_record::encode(plan, &plans);
    for ch in plans {
        let sid = match schema_ids.get(&ch.schema_name) {
            Some(&id) => id,
            None => {
                let id = w.add_schema(&ch.schema_name, "ros2msg", ch.schema_text.as_bytes())?;
                schema_ids.insert(ch.schema_name.clone(), id);
                id
            }
        };
        let cid = w.add_channel(sid, &ch.topic, "cdr", &ch.metadata)?;
        layout.push((ch, cid));
    }
    let pose = match &plan.pose {
        None => None,
        Some(p) => {
            let sid = w.add_schema(
                "tf2_msgs/msg/TFMessage",
                "ros2msg",
                pose::TF_SCHEMA.as_bytes(),
            )?;
            let tf = w.add_channel(sid, "/tf", "cdr", &BTreeMap::new())?;
            let sid = w.add_schema(
                "foxglove.SceneUpdate",
                "jsonschema",
                pose::SCENE_SCHEMA.as_bytes(),
            )?;
            let scene = w.add_channel(sid, "/scene", "json", &BTreeMap::new())?;
            let header = mcap::records::MessageHeader {
                channel_id: scene,
                sequence: 0,
                log_time: 0,
                publish_time: 0,
            };
            w.write_to_known_channel(&header, pose::scene_json(&p.frame, p.arm).as_bytes())?;
            Some((p.clone(), tf))
        }
    };
    let layout = WriterLayout {
        channels: layout,
        pose,
    };
    for f in plan.sources.files() {
        w.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: format!("{}{}", run_record::SOURCE_PREFIX, f.display),
            media_type: "application/yaml".into(),
            data: std::borrow::Cow::Borrowed(f.text.as_bytes()),
        })?;
    }
    // Data files under the same prefix and naming, so a rerun lays them out beside the
    // diagram files exactly where the blocks look for them.
    for f in plan.sources.data_files() {
        w.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: format!("{}{}", run_record::SOURCE_PREFIX, f.display),
            media_type: f.media_type.clone(),
            data: std::borrow::Cow::Borrowed(&f.bytes),
        })?;
    }
    w.attach(&mcap::Attachment {
        log_time: 0,
        create_time: 0,
        name: run_record::RESOLVED_PARAMS.into(),
        media_type: "application/yaml".into(),
        data: std::borrow::Cow::Owned(run_record::resolved_params(plan).into_bytes()),
    })?;
    w.write_metadata(&mcap::records::Metadata {
        name: "run".into(),
        metadata: run_record::run_metadata(plan, info),
    })?;
    if let Some(metadata) = report {
        w.write_metadata(&mcap::records::Metadata {
            name: report_record::RECORD.into(),
            metadata,
        })?;
    }
    // To the disk now (no chunk is open after the attachments, so this only empties the
    // buffer): a full disk stops the run before its first step, not at its end.
    w.flush()?;
    Ok((w, layout))
}

impl Recorder for McapRecorder {
    fn begin(&mut self, plan: &Plan) -> Result<(), RecordError> {
        let file = match self.file.take() {
            Some(f) => f,
            None => File::create(&self.path).map_err(|e| create_error(&self.path, &e))?,
        };
        let (writer, layout) = open_writer(file, &self.path, plan, &self.info)?;
        let per_step = layout.values_at(0).max(1);
        let steps_per_batch = (BATCH_VALUES / per_step).max(1);
        let (tx, rx) = bounded::<ToWriter>(POOL);
        let (free_tx, free) = bounded::<Batch>(POOL + 1);
        let new_batch = || Batch {
            steps: Vec::with_capacity(steps_per_batch),
            values: Vec::with_capacity(steps_per_batch * per_step),
        };
        for _ in 0..POOL {
            free_tx.send(new_batch()).map_err(|_| "pool")?;
        }
        let layout = Arc::new(layout);
        let error = Arc::new(Mutex::new(None));
        let dt_ns = (plan.sim.dt * 1e9).round() as u64;
        let handle = {
            let (layout, error, path) = (layout.clone(), error.clone(), self.path.clone());
            std::thread::Builder::new()
                .name("mcap-writer".into())
                .spawn(move || run_writer(writer, &path, layout, dt_ns, rx, free_tx, error))?
        };
        self.running = Some(Running {
            layout,
            tx,
            free,
            current: new_batch(),
            steps_per_batch,
            error,
            handle,
        });
        Ok(())
    }

    fn record(&mut self, _plan: &Plan, step: u64, signals: &[f64]) -> Result<(), RecordError> {
        let Some(r) = self.running.as_mut() else {
            return Err("the log was not started".into());
        };
        if let Some(e) = r.error.lock().unwrap_or_else(|p| p.into_inner()).clone() {
            return Err(e.into());
        }
        let mut any = false;
        for (ch, _) in &r.layout.channels {
            if step % ch.every == 0 {
                any = true;
                for f in &ch.fields {
                    r.current
                        .values
                        .extend_from_slice(&signals[f.signals.clone()]);
                }
            }
        }
        if let Some((p, _)) = r.layout.pose.as_ref().filter(|(p, _)| step % p.every == 0) {
            any = true;
            r.current
                .values
                .extend(p.position.iter().chain(&p.attitude).map(|&i| signals[i]));
        }
        if any {
            r.current.steps.push(step);
            if r.current.steps.len() >= r.steps_per_batch {
                Self::send_current(r)?;
            }
        }
        Ok(())
    }

    fn end(&mut self, plan: &Plan, outcome: &Outcome) -> Result<(), RecordError> {
        let Some(r) = self.running.take() else {
            return Ok(());
        };
        let (status, reason) = match &outcome.status {
            Status::Completed => ("completed", String::new()),
            Status::Failed(e) => ("failed", e.to_string()),
            // The cancel flag: the CLI sets it on Ctrl-C, SIGTERM and SIGHUP.
            Status::Cancelled => (
                "cancelled",
                "interrupted (Ctrl-C, SIGTERM or SIGHUP)".to_string(),
            ),
        };
        let mut meta = BTreeMap::new();
        meta.insert("status".to_string(), status.to_string());
        meta.insert("reason".to_string(), reason);
        meta.insert("step".to_string(), outcome.step.to_string());
        meta.insert(
            "t".to_string(),
            (outcome.step as f64 * plan.sim.dt).to_string(),
        );
        let Running {
            tx,
            current,
            handle,
            ..
        } = r;
        // A dead writer thread reports its error through `join` below.
        let _ = tx.send(ToWriter::Batch(current));
        let _ = tx.send(ToWriter::End(meta));
        drop(tx);
        let result = handle
            .join()
            .map_err(|_| "the log writer thread panicked")?;
        self.stats = Some(result?);
        Ok(())
    }
}
