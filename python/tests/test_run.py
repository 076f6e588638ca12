"""ferrolink.run: shapes, overrides, seeds, the report, the GIL."""

import threading
import time

import numpy as np
import pytest

import ferrolink

SERVO = "diagrams/demo_servo.yaml"
PAPER = "diagrams/paper_lissajous.yaml"


def test_a_scalar_port_is_one_axis_of_time(in_repo):
    run = ferrolink.run(SERVO, stop=1.0)
    y = run["motor.y"]
    assert isinstance(y, np.ndarray) and y.dtype == np.float64
    # Logged every 10th step of 1 ms for 1 s, both ends included.
    assert y.shape == (101,)
    assert run.t.shape == (101,)
    assert run.t[0] == 0.0 and run.t[-1] == 1.0
    assert np.allclose(np.diff(run.t), 0.01)
    assert run.status == "completed"
    assert "motor.y" in run.signals and "motor.y" in run
    assert len(run) == len(run.signals)


def test_a_wide_port_has_its_elements_along_axis_1(in_repo):
    run = ferrolink.run(PAPER, stop=2.0)
    pos = run["quad.pos"]
    assert pos.shape == (len(run.t), 3)
    assert run.labels("quad.pos") == ["x", "y", "z"]
    assert np.array_equal(run.times("quad.pos"), run.t)
    # Subsystem instances are nested messages: their ports read `instance.block.port`.
    nested = [s for s in run.signals if s.count(".") >= 2]
    assert nested, run.signals
    assert run[nested[0]].shape[0] == len(run.t)


def test_an_unknown_signal_is_a_key_error_that_suggests(in_repo):
    run = ferrolink.run(SERVO, stop=0.1)
    with pytest.raises(KeyError, match="motor.y"):
        run["motor.yy"]


def test_set_overrides_change_the_result(in_repo):
    default = ferrolink.run(SERVO, stop=2.0)["motor.y"]
    same = ferrolink.run(SERVO, set={"kp": 8.0}, stop=2.0)["motor.y"]
    soft = ferrolink.run(SERVO, set={"kp": 2.0}, stop=2.0)["motor.y"]
    assert np.array_equal(default, same)
    assert not np.allclose(default, soft)
    heavy = ferrolink.run(PAPER, set={"quad.mass": 2.6}, stop=2.0)
    light = ferrolink.run(PAPER, stop=2.0)
    assert not np.array_equal(heavy["quad.pos"], light["quad.pos"])


def test_the_same_seed_gives_the_same_run_and_another_seed_another(in_repo):
    a = ferrolink.run(PAPER, stop=2.0, seed=7)
    b = ferrolink.run(PAPER, stop=2.0, seed=7)
    c = ferrolink.run(PAPER, stop=2.0, seed=8)
    for name in a.signals:
        assert np.array_equal(a[name], b[name]), name
    assert any(not np.array_equal(a[n], c[n]) for n in a.signals)
    assert a.info["seed"] == "7" and c.info["seed"] == "8"


def test_the_report_metrics_are_a_dict(in_repo):
    run = ferrolink.run(PAPER, stop=25.0)
    rep = run.report
    for key in ("pos_rmse_x", "pos_rmse_y", "pos_rmse_z", "peak_rotor_speed"):
        assert isinstance(rep[key], float) and np.isfinite(rep[key]), key
    assert rep["diverged"] is False
    assert rep["status"] == "completed"
    # A diagram without a `report:` section has none.
    assert ferrolink.run(SERVO, stop=0.1).report == {}


def test_a_failing_run_raises_with_its_signals(tmp_path):
    d = tmp_path / "div.yaml"
    d.write_text(
        "version: 1\n"
        "sim: { dt: 0.001, stop: 1 }\n"
        "blocks:\n"
        "  - { id: one, kind: constant }\n"
        "  - { id: den, kind: step, params: { time: 0.5, before: 1, after: 0 } }\n"
        "  - { id: div, kind: product, params: { ops: '*/' } }\n"
        "connections:\n"
        "  - one.y -> div.u1\n"
        "  - den.y -> div.u2\n"
    )
    with pytest.raises(ferrolink.SimulationError, match="div") as e:
        ferrolink.run(d)
    assert e.value.run.status.startswith("failed")
    assert e.value.run.t[-1] < 0.5


def test_the_simulation_runs_without_the_gil(in_repo):
    done = threading.Event()
    worker = threading.Thread(
        target=lambda: (ferrolink.run(PAPER, stop=40.0), done.set())
    )
    worker.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    # Held for the whole flight, the GIL would have let this loop run a few times only.
    assert ticks > 50, ticks
