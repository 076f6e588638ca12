//! The writer thread: owns the MCAP writer, encodes CDR, returns sample buffers to the
//! pool. The simulation thread only copies floats into a preallocated batch.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::{Arc, Mutex};

use mcap::records::MessageHeader;

use super::handoff::{Receiver, Sender};
use super::pose::encode_tf;
use super::WriterLayout;

/// A batch of logged steps: for each step, the values of every channel due at it, in
/// channel order.
pub struct Batch {
    /// The steps.
    pub steps: Vec<u64>,
    /// The values, concatenated.
    pub values: Vec<f64>,
}

/// What the simulation thread sends.
pub enum ToWriter {
    /// Steps to write.
    Batch(Batch),
    /// The run ended: write this metadata record, then finish the file.
    End(std::collections::BTreeMap<String, String>),
}

/// Counts reported when the file is finished.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WriteStats {
    /// Messages written.
    pub messages: u64,
    /// Bytes in the finished file.
    pub bytes: u64,
}

/// The reason of an MCAP error: for an I/O error, the OS's own words ("No space left on
/// device (os error 28)"), which `mcap::McapError`'s `Display` leaves out.
pub fn reason(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(io) => io.to_string(),
        other => other.to_string(),
    }
}

/// The error of a write that failed while logging the step at `t_ns`.
fn failed_at(t_ns: u64, path: &Path, e: &mcap::McapError) -> String {
    format!(
        "the log writer failed at t = {} s: {}: {}",
        t_ns as f64 * 1e-9,
        path.display(),
        reason(e)
    )
}

/// The thread's body. Any error is stored in `error` (so the simulation stops at its next
/// record) and batches keep being drained, so the simulation thread never blocks.
/// Errors name `path` and the simulated time of the step being written.
pub fn run_writer(
    mut writer: mcap::Writer<BufWriter<File>>,
    path: &Path,
    layout: Arc<WriterLayout>,
    dt_ns: u64,
    rx: Receiver<ToWriter>,
    free: Sender<Batch>,
    error: Arc<Mutex<Option<String>>>,
) -> Result<WriteStats, String> {
    let widest = layout
        .channels
        .iter()
        .map(|(c, _)| c.n_values())
        .max()
        .unwrap_or(0);
    let mut bytes: Vec<u8> = Vec::with_capacity(4 + 8 * widest.max(16));
    // One sequence counter per channel, and one for `/tf`.
    let mut sequence: Vec<u32> = vec![0; layout.channels.len() + 1];
    let mut stats = WriteStats::default();
    let mut failed: Option<String> = None;
    // The time of the last step handed over, for an error at the end of the run.
    let mut last_ns = 0u64;
    let fail = |e: String, failed: &mut Option<String>| {
        if failed.is_none() {
            *error.lock().unwrap_or_else(|p| p.into_inner()) = Some(e.clone());
            *failed = Some(e);
        }
    };
    for msg in rx.iter() {
        match msg {
            ToWriter::Batch(batch) => {
                if failed.is_none() {
                    let mut at = 0;
                    'steps: for &k in &batch.steps {
                        let t = k * dt_ns;
                        last_ns = t;
                        for (i, (ch, id)) in layout.channels.iter().enumerate() {
                            if k % ch.every != 0 {
                                continue;
                            }
                            let n = ch.n_values();
                            bytes.clear();
                            // CDR little-endian encapsulation header; all fields are
                            // float64, so none needs alignment padding.
                            bytes.extend_from_slice(&[0, 1, 0, 0]);
                            for v in &batch.values[at..at + n] {
                                bytes.extend_from_slice(&v.to_le_bytes());
                            }
                            at += n;
                            let header = MessageHeader {
                                channel_id: *id,
                                sequence: sequence[i],
                                log_time: t,
                                publish_time: t,
                            };
                            sequence[i] = sequence[i].wrapping_add(1);
                            if let Err(e) = writer.write_to_known_channel(&header, &bytes) {
                                fail(failed_at(t, path, &e), &mut failed);
                                break 'steps;
                            }
                            stats.messages += 1;
                        }
                        if let Some((p, id)) =
                            layout.pose.as_ref().filter(|(p, _)| k % p.every == 0)
                        {
                            let n = 3 + p.attitude.len();
                            let v = &batch.values[at..at + n];
                            at += n;
                            encode_tf(
                                &mut bytes,
                                t,
                                &p.parent,
                                &p.frame,
                                [v[0], v[1], v[2]],
                                &v[3..],
                            );
                            let seq = sequence.last_mut().expect("one slot for /tf");
                            let header = MessageHeader {
                                channel_id: *id,
                                sequence: *seq,
                                log_time: t,
                                publish_time: t,
                            };
                            *seq = seq.wrapping_add(1);
                            if let Err(e) = writer.write_to_known_channel(&header, &bytes) {
                                fail(failed_at(t, path, &e), &mut failed);
                                break 'steps;
                            }
                            stats.messages += 1;
                        }
                    }
                }
                // Empty it (keeping its capacity) and return it to the pool; the pool may
                // be gone if the recorder was dropped.
                let mut batch = batch;
                batch.steps.clear();
                batch.values.clear();
                let _ = free.send(batch);
            }
            ToWriter::End(meta) => {
                let record = mcap::records::Metadata {
                    name: "run_end".into(),
                    metadata: meta,
                };
                if failed.is_none() {
                    if let Err(e) = writer.write_metadata(&record) {
                        fail(failed_at(last_ns, path, &e), &mut failed);
                    }
                }
                break;
            }
        }
    }
    // Always finish, so the file is valid up to the last message written.
    let finished = writer.finish().map_err(|e| failed_at(last_ns, path, &e));
    let mut file = writer.into_inner();
    let flushed = std::io::Write::flush(&mut file)
        .map_err(|e| failed_at(last_ns, path, &mcap::McapError::Io(e)));
    if let Some(e) = failed {
        return Err(e);
    }
    finished?;
    flushed?;
    stats.bytes = file.get_ref().metadata().map(|m| m.len()).unwrap_or(0);
    Ok(stats)
}
