//! MCAP logs: round trip through our reader, determinism, failure mid-run, and an
//! independent decode with the Python `mcap` + `mcap-ros2-support` readers.

use std::path::{Path, PathBuf};

use ferrolink::graph::mcap_log::layout::channel_plans;
use ferrolink::graph::mcap_log::read::LogReader;
use ferrolink::graph::mcap_log::report_record::{decode, LoggedElement};
use ferrolink::graph::mcap_log::{McapRecorder, RunInfo};
use ferrolink::graph::recorder::{MemoryRecorder, Tee};
use ferrolink::graph::report_spec::Role;
use ferrolink::graph::{Outcome, Plan, RunOptions, Simulator, Status};

use crate::common::{plan, plan_file, root};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferrolink-it-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn info() -> RunInfo {
    RunInfo {
        command_line: "ferrolink run test".into(),
        overrides: vec![],
        tool: "ferrolink test".into(),
    }
}

/// Runs `plan` into an MCAP file and memory at once.
fn run_logged(plan: &Plan, path: &Path) -> (Outcome, MemoryRecorder) {
    let mut mcap = McapRecorder::new(path, info());
    let mut mem = MemoryRecorder::new(1);
    let out = Simulator::new(plan).run(
        &mut Tee {
            a: &mut mcap,
            b: &mut mem,
        },
        RunOptions::default(),
    );
    (out, mem)
}

fn logged() -> Plan {
    plan_file(&root().join("tests/fixtures/logged.yaml"), &[])
}

fn nested() -> Plan {
    plan_file(&root().join("tests/fixtures/nested_log.yaml"), &[])
}

#[test]
fn a_subsystem_instance_is_one_channel_with_its_blocks_nested() {
    let p = nested();
    let path = tmp("nested.mcap");
    let (out, mem) = run_logged(&p, &path);
    assert_eq!(out.status, Status::Completed);
    let log = LogReader::open(&path).unwrap();
    let channels = log.channels();
    let topics: Vec<&str> = channels.iter().map(|c| c.topic.as_str()).collect();
    assert_eq!(
        topics,
        ["/s", "/outer", "/outer/slow", "/twin", "/twin/slow"],
        "a block at a rate of its own keeps a channel of its own"
    );
    let outer = &channels[1];
    assert_eq!(
        outer
            .fields
            .iter()
            .map(|f| f.name.as_str())
            .collect::<Vec<_>>(),
        ["a.p.y", "a.i.y", "a.ki.y", "a.sum.y", "b.p.y", "b.i.y", "b.ki.y", "b.sum.y", "both.y"]
    );
    assert_eq!(outer.schema, "ferrolink/msg/PiPair");
    assert_eq!(
        channels[3].schema, outer.schema,
        "equal instances share a type"
    );
    assert_eq!(outer.metadata["kind.a.sum"], "sum");
    assert_eq!(channels[2].messages, 30 / 3 + 1);
    let plans = channel_plans(&p);
    let schema = &plans[1].schema_text;
    assert!(
        schema.starts_with("ferrolink/Pi a\nferrolink/Pi b\nferrolink/Sum both\n"),
        "{schema}"
    );
    assert_eq!(schema.matches("MSG: ferrolink/Pi\n").count(), 1, "{schema}");
    // The values of every channel are the simulation's.
    for ch in plans {
        let id = channels.iter().find(|c| c.topic == ch.topic).unwrap().id;
        let got = log.values(id).unwrap();
        let want: Vec<(u64, Vec<f64>)> = mem
            .steps
            .iter()
            .enumerate()
            .filter(|(_, k)| *k % ch.every == 0)
            .map(|(i, &k)| {
                let row = mem.row(i);
                let v = ch
                    .fields
                    .iter()
                    .flat_map(|f| row[f.signals.clone()].to_vec());
                (k * 1_000_000, v.collect())
            })
            .collect();
        assert_eq!(got, want, "{}", ch.topic);
    }
}

#[test]
fn round_trip_channels_schemas_counts_values_and_attachments() {
    let p = logged();
    let path = tmp("roundtrip.mcap");
    let (out, mem) = run_logged(&p, &path);
    assert_eq!(out.status, Status::Completed);
    let log = LogReader::open(&path).unwrap();
    let channels = log.channels();
    let topics: Vec<&str> = channels.iter().map(|c| c.topic.as_str()).collect();
    assert_eq!(
        topics,
        ["/c", "/s", "/pi", "/d", "/m", "/att", "/tf", "/scene"],
        "`quiet` has log: false; the subsystem instance `pi` is one channel"
    );
    let tf = channels.iter().find(|c| c.topic == "/tf").unwrap();
    assert_eq!(
        (tf.schema.as_str(), tf.messages),
        ("tf2_msgs/msg/TFMessage", 200 / 4 + 1)
    );
    assert_eq!(
        channels
            .iter()
            .find(|c| c.topic == "/scene")
            .unwrap()
            .messages,
        1
    );
    let m = channels.iter().find(|c| c.topic == "/m").unwrap();
    assert_eq!(m.schema, "ferrolink/msg/Demux");
    assert_eq!(
        m.fields
            .iter()
            .map(|f| (f.name.as_str(), f.width))
            .collect::<Vec<_>>(),
        [("y1", 1), ("y2", 2)]
    );
    assert_eq!(m.messages, 200 / 5 + 1, "per-block every: 5");
    assert_eq!(m.metadata["kind"], "demux");
    let c = channels.iter().find(|c| c.topic == "/c").unwrap();
    assert_eq!(c.messages, 200 / 2 + 1, "diagram every: 2");
    assert_eq!(c.fields[0].width, 3);
    let d = channels.iter().find(|c| c.topic == "/d").unwrap();
    assert_eq!(d.metadata["sample_time"], "period 0.01 s, offset 0 s");
    // The instance's blocks are nested messages; equal layouts share one type.
    let pi = channels.iter().find(|c| c.topic == "/pi").unwrap();
    assert_eq!(
        (pi.schema.as_str(), pi.messages),
        ("ferrolink/msg/Pi", 200 / 2 + 1)
    );
    assert_eq!(
        pi.fields
            .iter()
            .map(|f| f.name.as_str())
            .collect::<Vec<_>>(),
        ["p.y", "i.y", "ki.y", "sum.y"]
    );
    assert_eq!(
        (pi.metadata["kind"].as_str(), pi.metadata["kind.i"].as_str()),
        ("subsystem", "integrator")
    );
    assert!(pi.metadata["file"].ends_with("subsystems/pi.yaml"));
    // Values equal what the simulation produced, at the right times.
    for ch in channel_plans(&p) {
        let id = channels.iter().find(|c| c.topic == ch.topic).unwrap().id;
        let got = log.values(id).unwrap();
        let want: Vec<(u64, Vec<f64>)> = mem
            .steps
            .iter()
            .enumerate()
            .filter(|(_, k)| *k % ch.every == 0)
            .map(|(i, &k)| {
                (
                    k * 1_000_000,
                    ch.fields
                        .iter()
                        .flat_map(|f| mem.row(i)[f.signals.clone()].to_vec())
                        .collect(),
                )
            })
            .collect();
        assert_eq!(got, want, "{}", ch.topic);
    }
    let names: Vec<String> = log
        .attachments()
        .unwrap()
        .into_iter()
        .map(|a| a.name)
        .collect();
    assert!(
        names
            .iter()
            .any(|n| n.ends_with("tests/fixtures/logged.yaml")),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n.ends_with("subsystems/pi.yaml")),
        "{names:?}"
    );
    assert!(names.contains(&"resolved_params.yaml".to_string()));
    let resolved = log
        .attachments()
        .unwrap()
        .into_iter()
        .find(|a| a.name == "resolved_params.yaml")
        .unwrap();
    let text = String::from_utf8(resolved.data).unwrap();
    assert!(
        text.contains("pi.p:") && text.contains("frequency: 3"),
        "{text}"
    );
    assert!(text.contains("phase: 0"), "defaults are filled in: {text}");
    let run = log.metadata_named("run").unwrap();
    assert_eq!(
        (
            run["seed"].as_str(),
            run["solver"].as_str(),
            run["dt"].as_str()
        ),
        ("7", "rk4", "0.001")
    );
    assert_eq!(
        log.metadata_named("run_end").unwrap()["status"],
        "completed"
    );
    // The report record names, for every role element, where its samples are.
    let report = decode(&log.metadata_named("report").unwrap()).unwrap();
    assert_eq!(report.ascent, 0.05);
    let roles: Vec<Role> = report.roles.keys().copied().collect();
    assert_eq!(
        roles,
        [
            Role::Position,
            Role::Reference,
            Role::Attitude,
            Role::Control,
            Role::Power
        ]
    );
    fn at(e: &LoggedElement) -> (&str, &str, &str, usize) {
        (&e.name, &e.topic, &e.field, e.index)
    }
    let reference: Vec<_> = report.roles[&Role::Reference].iter().map(at).collect();
    assert_eq!(
        reference,
        [
            ("m.y1", "/m", "y1", 0),
            ("m.y2[0]", "/m", "y2", 0),
            ("m.y2[1]", "/m", "y2", 1)
        ]
    );
    let control = &report.roles[&Role::Control][0];
    assert_eq!(
        at(control),
        ("pi.u", "/pi", "sum.y", 0),
        "a subsystem outport is logged as the block output behind it"
    );
    let position = &report.roles[&Role::Position];
    assert_eq!(
        position.iter().map(|e| e.index).collect::<Vec<_>>(),
        [0, 1, 2]
    );
    assert_eq!(position[1].name, "c.y[1]");
}

#[test]
fn a_run_spanning_many_batches_logs_every_sample_once() {
    // 20 values a step: about 3300 steps per batch, so 20 000 steps take several batches
    // through the pool and back.
    let p = plan(
        "version: 1
sim: { dt: 0.001, stop: 20 }
blocks:
  - { id: t, kind: clock }
  - { id: v, kind: gain, params: { k: 2 } }
  - { id: c, kind: constant, params: { value: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18] } }
connections:
  - t.t -> v.u
log: { every: 1 }
",
    );
    let path = tmp("batches.mcap");
    let (out, _) = run_logged(&p, &path);
    assert_eq!(out.status, Status::Completed);
    let log = LogReader::open(&path).unwrap();
    assert_eq!(log.time_range().unwrap(), (0, 20_000_000_000, 3 * 20_001));
    let v = log
        .channels()
        .into_iter()
        .find(|c| c.topic == "/v")
        .unwrap();
    let values = log.values(v.id).unwrap();
    assert_eq!(values.len(), 20_001);
    for (i, (t, vals)) in values.iter().enumerate() {
        assert_eq!(*t, i as u64 * 1_000_000);
        assert_eq!(vals[0], 2.0 * (i as f64 * 0.001), "sample {i}");
    }
}

#[test]
fn the_same_run_twice_gives_a_byte_identical_file() {
    let (a, b) = (tmp("det-a.mcap"), tmp("det-b.mcap"));
    run_logged(&logged(), &a);
    run_logged(&logged(), &b);
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 1000);
    assert!(a == b, "logs differ ({} vs {} bytes)", a.len(), b.len());
}

#[test]
fn a_failed_run_leaves_a_finished_readable_log_saying_why() {
    let p = plan(
        "version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: one, kind: constant }
  - { id: den, kind: step, params: { time: 0.25, before: 1, after: 0 } }
  - { id: div, kind: product, params: { ops: '*/' } }
connections:
  - one.y -> div.u1
  - den.y -> div.u2
log: { every: 1 }
",
    );
    let path = tmp("failed.mcap");
    let (out, _) = run_logged(&p, &path);
    assert!(matches!(out.status, Status::Failed(_)));
    let log = LogReader::open(&path).expect("a valid, finished MCAP");
    let (_, end, n) = log.time_range().unwrap();
    assert_eq!(
        end, 249_000_000,
        "the last message is the step before the failure"
    );
    assert_eq!(n, 3 * 250);
    let why = log.metadata_named("run_end").unwrap();
    assert_eq!(why["status"], "failed");
    assert!(why["reason"].contains("`div` output `y`"), "{why:?}");
    assert_eq!(why["t"], "0.25");
}

#[test]
fn python_mcap_readers_decode_every_channel_to_the_simulated_values() {
    let ok = std::process::Command::new("python3")
        .args(["-c", "import mcap, mcap_ros2.decoder"])
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must install the Python readers: pip install mcap mcap-ros2-support"
        );
        eprintln!("skipped: python3 with mcap and mcap-ros2-support is not installed");
        return;
    }
    python_check(&logged(), "python");
    python_check(&nested(), "python-nested");
}

/// Logs `p`, writes the simulated values as the CSVs `check_mcap.py` expects, and runs
/// it on the log.
fn python_check(p: &Plan, name: &str) {
    let path = tmp(&format!("{name}.mcap"));
    let (_, mem) = run_logged(p, &path);
    let dir = tmp(&format!("{name}-expected"));
    std::fs::create_dir_all(&dir).unwrap();
    for ch in channel_plans(p) {
        let mut text = String::from("t_ns");
        for f in &ch.fields {
            for i in 0..f.width {
                text += &if f.width == 1 {
                    format!(",{}", f.name)
                } else {
                    format!(",{}[{i}]", f.name)
                };
            }
        }
        text.push('\n');
        for (i, &k) in mem
            .steps
            .iter()
            .enumerate()
            .filter(|(_, k)| *k % ch.every == 0)
        {
            text += &(k * 1_000_000).to_string();
            for f in &ch.fields {
                for v in &mem.row(i)[f.signals.clone()] {
                    text += &format!(",{v:?}");
                }
            }
            text.push('\n');
        }
        let name = format!("{}.csv", ch.topic.trim_start_matches('/').replace('/', "."));
        std::fs::write(dir.join(name), text).unwrap();
    }
    if let Some(pose) = p.pose.as_ref() {
        write_tf_csv(pose, &mem, &dir);
    }
    let out = std::process::Command::new("python3")
        .arg(root().join("tests/python/check_mcap.py"))
        .arg(&path)
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{name}: {stdout}");
    assert!(stdout.contains("all values equal"));
}

/// The expected `/tf` values: position and attitude at every pose step.
fn write_tf_csv(pose: &ferrolink::graph::passes::plan::PosePlan, mem: &MemoryRecorder, dir: &Path) {
    let mut tf = String::from("t_ns,x,y,z,roll,pitch,yaw\n");
    for (i, &k) in mem
        .steps
        .iter()
        .enumerate()
        .filter(|(_, k)| *k % pose.every == 0)
    {
        let row = mem.row(i);
        let v: Vec<String> = pose.indices().map(|j| format!("{:?}", row[j])).collect();
        tf += &format!("{},{}\n", k * 1_000_000, v.join(","));
    }
    std::fs::write(dir.join("tf.csv"), tf).unwrap();
}

#[test]
fn a_cancelled_run_and_a_panicking_step_still_finish_the_log() {
    use std::sync::atomic::AtomicBool;

    // Ctrl-C: the flag is checked every 1024 steps.
    let p = logged();
    let path = tmp("cancelled.mcap");
    let cancel = AtomicBool::new(true);
    let mut mcap = McapRecorder::new(&path, info());
    let out = Simulator::new(&p).run(
        &mut mcap,
        RunOptions {
            progress: None,
            cancel: Some(&cancel),
        },
    );
    assert_eq!(out.status, Status::Cancelled);
    let why = LogReader::open(&path)
        .unwrap()
        .metadata_named("run_end")
        .unwrap();
    assert_eq!(why["status"], "cancelled");

    // A panic inside the step (here in a second recorder, the same path as a panicking
    // block) is caught; the MCAP recorder still finishes its file.
    struct Panics;
    impl ferrolink::graph::recorder::Recorder for Panics {
        fn record(
            &mut self,
            _: &Plan,
            step: u64,
            _: &[f64],
        ) -> Result<(), ferrolink::graph::recorder::RecordError> {
            assert!(step < 100, "boom at step {step}");
            Ok(())
        }
    }
    let path = tmp("panicked.mcap");
    let mut mcap = McapRecorder::new(&path, info());
    let out = Simulator::new(&p).run(
        &mut Tee {
            a: &mut mcap,
            b: &mut Panics,
        },
        RunOptions::default(),
    );
    assert!(
        matches!(&out.status, Status::Failed(ferrolink::graph::SimError::Panic { message, .. }) if message.contains("boom")),
        "{:?}",
        out.status
    );
    let log = LogReader::open(&path).expect("a valid, finished MCAP");
    let why = log.metadata_named("run_end").unwrap();
    assert_eq!(why["status"], "failed");
    assert!(why["reason"].contains("boom at step 100"), "{why:?}");
}
