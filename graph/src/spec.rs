//! The diagram file as parsed: sections, block entries, connections, endpoints.
//!
//! These types are the output of the parse pass; nothing here is validated beyond its
//! shape (kinds, ports and widths are checked by later passes).

use ferrolink_blocks::SampleTime;
use serde::Deserialize;

use crate::source::FileId;

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// Classical fixed-step Runge-Kutta, 4th order (the default).
    Rk4,
    /// Forward Euler, 1st order.
    Euler,
    /// Adaptive Dormand-Prince 5(4) with `rtol`/`atol`, landing on every sample hit.
    Dp45,
}

impl std::fmt::Display for SolverKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SolverKind::Rk4 => "rk4",
            SolverKind::Euler => "euler",
            SolverKind::Dp45 => "dp45",
        })
    }
}

/// The `sim` section.
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SimSpec {
    /// Base step in seconds: the fixed step of rk4/euler, the grid of every sample time
    /// and of the log.
    pub dt: f64,
    /// Stop time in seconds (rounded to the grid).
    pub stop: f64,
    /// Integration method.
    #[serde(default = "default_solver")]
    pub solver: SolverKind,
    /// Relative tolerance of dp45.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance of dp45.
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Seed of every random block.
    #[serde(default)]
    pub seed: u64,
}

fn default_solver() -> SolverKind {
    SolverKind::Rk4
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-9
}

/// Which signals the log holds.
#[derive(Debug, Clone, PartialEq)]
pub enum SignalSelection {
    /// Every output port of every block.
    All,
    /// Only these `block.port` (or `block` for all its ports) names.
    List(Vec<String>),
}

/// `log.pose`: a vehicle pose for Foxglove's 3D panel (`/tf`, and a body drawn by one
/// scene message at t = 0).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Position signal, 3 elements (x, y, z in m, world frame), e.g. `quad.pos` or
    /// `quad.x[0..3]`.
    pub position: String,
    /// Attitude signal: 3 elements (roll, pitch, yaw in rad, Z-Y-X Euler angles) or 4
    /// (a unit quaternion w, x, y, z).
    pub attitude: String,
    /// The child frame (the body).
    #[serde(default = "default_frame")]
    pub frame: String,
    /// The parent frame (the world).
    #[serde(default = "default_parent")]
    pub parent: String,
    /// Log the pose every N-th step (default: the log's `every`).
    #[serde(default)]
    pub every: Option<u64>,
    /// Arm length of the drawn body in m (centre to rotor), plus-configuration.
    #[serde(default = "default_arm")]
    pub arm: f64,
}

fn default_frame() -> String {
    "base_link".into()
}
fn default_parent() -> String {
    "world".into()
}
fn default_arm() -> f64 {
    0.225
}

/// The default log rate in Hz when `log.every` is not given. Message count dominates
/// MCAP size and write time (each message carries an uncompressed index entry), and
/// 100 Hz keeps a 50-signal, 180 s flight at 1 kHz under 25 MB and 1 s of writing, while
/// plots of a control loop look the same as at 1 kHz. `every: 1` logs every step.
pub const DEFAULT_LOG_HZ: f64 = 100.0;

/// `log.every` when the diagram does not give it: the steps in 1/[`DEFAULT_LOG_HZ`] s,
/// at least 1.
pub fn default_log_every(dt: f64) -> u64 {
    ((1.0 / DEFAULT_LOG_HZ) / dt).round().max(1.0) as u64
}

/// The `log` section.
#[derive(Debug, Clone, PartialEq)]
pub struct LogSpec {
    /// Log every N-th step (1 = every step); `None`: the default, 100 Hz.
    pub every: Option<u64>,
    /// Which signals.
    pub signals: SignalSelection,
    /// A vehicle pose to publish as `/tf`.
    pub pose: Option<PoseSpec>,
}

impl Default for LogSpec {
    fn default() -> Self {
        LogSpec {
            every: None,
            signals: SignalSelection::All,
            pose: None,
        }
    }
}

/// A block's own `log:` setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BlockLog {
    /// `log: false`: not logged.
    Off,
    /// `log: { every: N }`: logged every N-th step.
    Every(u64),
}

/// A declared inport or outport of a subsystem file.
#[derive(Debug, Clone, PartialEq)]
pub struct PortDecl {
    /// Port name.
    pub name: String,
    /// Width.
    pub width: usize,
    /// Index in the `inports`/`outports` mapping (for locating it).
    pub index: usize,
}

/// One entry of `blocks`.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockEntry {
    /// Position in the `blocks` list.
    pub index: usize,
    /// The id, unique in its file.
    pub id: String,
    /// The kind name.
    pub kind: String,
    /// The raw `params` mapping (Null when absent).
    pub params: serde_yaml::Value,
    /// The `sample_time`, if written.
    pub sample_time: Option<SampleTime>,
    /// The `file` of a subsystem.
    pub file: Option<String>,
    /// The block's own log setting.
    pub log: Option<BlockLog>,
}

/// Element selection on an endpoint: `[3]`, `[2..5]` (half-open) or `[2..=4]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Selection {
    /// First element.
    pub start: usize,
    /// One past the last element.
    pub end: usize,
}

/// One side of a wire: `block.port` with an optional selection.
#[derive(Debug, Clone, PartialEq)]
pub struct Endpoint {
    /// Block id (or `in`/`out` inside a subsystem file).
    pub block: String,
    /// Port name.
    pub port: String,
    /// Element selection.
    pub sel: Option<Selection>,
    /// Character offset of the endpoint in the connection text.
    pub offset: usize,
    /// Character length of the endpoint text.
    pub len: usize,
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.block, self.port)?;
        match self.sel {
            Some(s) if s.end == s.start + 1 => write!(f, "[{}]", s.start),
            Some(s) => write!(f, "[{}..{}]", s.start, s.end),
            None => Ok(()),
        }
    }
}

/// One entry of `connections`: a source and one or more destinations.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnEntry {
    /// Position in the `connections` list.
    pub index: usize,
    /// The text as written.
    pub text: String,
    /// Source endpoint.
    pub src: Endpoint,
    /// Destination endpoints (fan-out).
    pub dsts: Vec<Endpoint>,
}

/// A parsed diagram or subsystem file.
#[derive(Debug, Clone, PartialEq)]
pub struct Doc {
    /// The file it came from.
    pub file: FileId,
    /// `sim` (required in a diagram, absent in a subsystem).
    pub sim: Option<SimSpec>,
    /// `params`, in file order.
    pub params: Vec<(String, serde_yaml::Value)>,
    /// Subsystem `inports`.
    pub inports: Vec<PortDecl>,
    /// Subsystem `outports`.
    pub outports: Vec<PortDecl>,
    /// `blocks`.
    pub blocks: Vec<BlockEntry>,
    /// `connections`.
    pub connections: Vec<ConnEntry>,
    /// `log`.
    pub log: LogSpec,
    /// `report` (diagrams and test cases).
    pub report: Option<crate::report_spec::ReportSpec>,
    /// `expect` (test cases only; kept raw for the test runner).
    pub expect: Option<serde_yaml::Value>,
}
