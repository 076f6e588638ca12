"""python/examples/fly_paper.py: a figure with matplotlib, a clear word without it."""

import importlib.util
import os
import subprocess
import sys

import pytest


def fly(repo, png, env=None):
    return subprocess.run(
        [sys.executable, str(repo / "python" / "examples" / "fly_paper.py"),
         "--stop", "21", "--out", str(png)],
        capture_output=True, text=True, check=False, env=env,
    )


@pytest.mark.skipif(not importlib.util.find_spec("matplotlib"), reason="matplotlib not installed")
def test_fly_paper_plots_position_against_reference(repo, tmp_path):
    png = tmp_path / "tracking.png"
    r = fly(repo, png)
    assert r.returncode == 0, r.stderr
    assert "pos_rmse_x (after the ascent)" in r.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_fly_paper_without_matplotlib_says_so(repo, tmp_path):
    # A `matplotlib` that fails to import, first on the path.
    fake = tmp_path / "fake" / "matplotlib"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError('no matplotlib here')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(fake.parent)] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
    png = tmp_path / "tracking.png"
    r = fly(repo, png, env)
    assert r.returncode == 0, r.stderr
    assert "pos_rmse_x (after the ascent)" in r.stdout
    assert "matplotlib is not installed" in r.stderr
    assert not png.exists()
