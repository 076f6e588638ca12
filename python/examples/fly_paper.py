"""Fly the paper's closed loop (diagrams/paper_lissajous.yaml) and plot the position
against the reference, one panel per axis.

    python3 python/examples/fly_paper.py [--stop S] [--set NAME=VALUE]... [--out FILE.png]

matplotlib is optional for the package, needed here: without it the script says so and
prints the tracking metrics only.
"""

import argparse
import pathlib
import sys

import ferrolink

REPO = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--diagram", default=str(REPO / "diagrams" / "paper_lissajous.yaml"))
    ap.add_argument("--stop", type=float, default=60.0, help="stop time, s (default 60)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    ap.add_argument("--out", default="paper_tracking.png", help="the figure (PNG)")
    args = ap.parse_args()
    overrides = dict(s.split("=", 1) for s in args.set)

    run = ferrolink.run(args.diagram, set=overrides, stop=args.stop)
    for k, v in run.report.items():
        if k.startswith("pos_rmse"):
            print(f"{k} (after the ascent): {v:.4g} m")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure (pip install matplotlib)", file=sys.stderr)
        return 0

    t = run.times("quad.pos")
    pos, ref = run["quad.pos"], run["traj.pos"]
    labels = run.labels("quad.pos") or ["x", "y", "z"]
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
    for i, ax in enumerate(axes):
        ax.plot(run.times("traj.pos"), ref[:, i], "k--", lw=1, label="reference")
        ax.plot(t, pos[:, i], lw=1.2, label="position")
        ax.set_ylabel(f"{labels[i]} (m)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{pathlib.Path(args.diagram).name}: position against reference")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
