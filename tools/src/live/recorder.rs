//! The simulation side of the live view: a [`Recorder`] that copies the values due at a
//! step into a preallocated frame and hands it to the server thread, never waiting.
//!
//! Frames circulate between two bounded queues: a pool of free frames and the queue to
//! the server, which returns each frame to the pool once it has sent it. When the
//! server is behind (every frame in flight), the step is skipped and counted: the
//! simulation does not slow down for a viewer, and its memory stays bounded. The last
//! step skipped is kept aside, so the end of the run still sends the final state, the
//! one a viewer goes on looking at. Nothing allocates per step: the frames' capacity is
//! the most a step carries.

use std::time::Duration;

use crossbeam::channel::{bounded, Receiver, Sender, TrySendError};
use ferrolink_graph::mcap_log::gather::Gather;
use ferrolink_graph::recorder::{RecordError, Recorder};
use ferrolink_graph::sim::{Outcome, Status};
use ferrolink_graph::Plan;

use super::channels::LiveLayout;

/// Frames in flight: how far (in logged steps) the server may lag before steps are
/// skipped. Small, so a live view is never more than this many log steps behind.
pub const POOL: usize = 32;

/// The values of one logged step, in the MCAP writer's order (channels, then the pose).
pub struct Frame {
    /// The step.
    pub step: u64,
    /// The values due at the step.
    pub values: Vec<f64>,
}

/// What the server thread receives.
pub enum ToServer {
    /// A logged step.
    Frame(Frame),
    /// The run ended, as this sentence says (`completed at t = 10 s`); `failed` for
    /// a failure or an interruption.
    Ended {
        /// The sentence.
        how: String,
        /// Whether the run did not complete.
        failed: bool,
    },
}

/// The live view's recorder.
pub struct LiveRecorder {
    gather: Gather,
    free: Receiver<Frame>,
    /// To put back a frame that carried nothing.
    refill: Sender<Frame>,
    tx: Sender<ToServer>,
    skipped: u64,
    /// The last step skipped, when no step was sent since.
    pending: Frame,
    pending_valid: bool,
}

/// How long the end of the run waits for the server to free a frame for the final state.
const FINAL_WAIT: Duration = Duration::from_secs(1);

/// The server's ends of the queues.
pub struct ServerQueues {
    /// Frames and the end of the run.
    pub rx: Receiver<ToServer>,
    /// Where sent frames go back.
    pub free: Sender<Frame>,
}

impl LiveRecorder {
    /// The recorder and the server's ends of its queues, with [`POOL`] frames
    /// allocated for `layout`.
    pub fn new(layout: &LiveLayout) -> (Self, ServerQueues) {
        let width = layout.max_values_per_step();
        let (free_tx, free_rx) = bounded(POOL);
        for _ in 0..POOL {
            let _ = free_tx.try_send(Frame {
                step: 0,
                values: Vec::with_capacity(width),
            });
        }
        // Room for every frame (the pool and the final state kept aside) and the end: a
        // send from the recorder never finds it full.
        let (tx, rx) = bounded(POOL + 2);
        (
            LiveRecorder {
                gather: Gather::new(&layout.writer),
                free: free_rx,
                refill: free_tx.clone(),
                tx,
                skipped: 0,
                pending: Frame {
                    step: 0,
                    values: Vec::with_capacity(width),
                },
                pending_valid: false,
            },
            ServerQueues { rx, free: free_tx },
        )
    }

    /// Logged steps not sent because the server was behind.
    pub fn skipped(&self) -> u64 {
        self.skipped
    }
}

impl Recorder for LiveRecorder {
    fn record(&mut self, _plan: &Plan, step: u64, signals: &[f64]) -> Result<(), RecordError> {
        let Ok(mut frame) = self.free.try_recv() else {
            self.skipped += 1;
            self.pending.step = step;
            self.pending.values.clear();
            self.pending_valid = self
                .gather
                .copy_due(step, signals, &mut self.pending.values);
            return Ok(());
        };
        frame.step = step;
        frame.values.clear();
        if !self.gather.copy_due(step, signals, &mut frame.values) {
            let _ = self.refill.try_send(frame);
            return Ok(());
        }
        match self.tx.try_send(ToServer::Frame(frame)) {
            Ok(()) => self.pending_valid = false,
            // A server gone (it stops on Ctrl-C): the run goes on without a viewer.
            Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => self.skipped += 1,
        }
        Ok(())
    }

    fn end(&mut self, _plan: &Plan, outcome: &Outcome) -> Result<(), RecordError> {
        let (how, failed) = match &outcome.status {
            Status::Completed => (format!("run completed at t = {} s", outcome.t), false),
            Status::Failed(e) => (format!("run failed at t = {} s: {e}", outcome.t), true),
            Status::Cancelled => (format!("run cancelled at t = {} s", outcome.t), true),
        };
        // Waiting is fine here, after the last step; not after Ctrl-C, which stops the
        // server too.
        if self.pending_valid && outcome.status != Status::Cancelled {
            if let Ok(mut frame) = self.free.recv_timeout(FINAL_WAIT) {
                std::mem::swap(&mut frame, &mut self.pending);
                if self.tx.send(ToServer::Frame(frame)).is_ok() {
                    self.skipped -= 1;
                    self.pending_valid = false;
                }
            }
        }
        // The queue has room for it: it holds every frame and one more.
        let _ = self.tx.send(ToServer::Ended { how, failed });
        Ok(())
    }
}
