"""The robustness figure of docs/robustness.md from the two `ferrolink sweep` summaries.

    python3 -m pip install matplotlib
    python3 docs/robustness/plot.py docs/robustness/paper.csv docs/robustness/baseline.csv \
        docs/figures/robustness_mass.png

Position RMSE after the ascent per axis against the plant mass, for both controllers:
the mean over the seeds that did not diverge as a line, their min-max as a band, and a
cross at the top of the panel where every seed diverged. A documentation script: the
sweep itself needs no Python.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(paper_csv, pid_csv, out_png):
    runs = {"paper loop": load(paper_csv), "PID baseline": load(pid_csv)}
    colours = {"paper loop": "tab:blue", "PID baseline": "tab:red"}
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.8), sharex=True)
    for ax, axis in zip(axes, "xyz"):
        for name, rows in runs.items():
            masses = sorted({float(r["quad.mass"]) for r in rows})
            mean, lo, hi, ms, dead = [], [], [], [], []
            for m in masses:
                ok = [
                    float(r[f"pos_rmse_{axis}"]) * 1000
                    for r in rows
                    if float(r["quad.mass"]) == m and r["diverged"] == "no"
                ]
                if ok:
                    ms.append(m)
                    mean.append(sum(ok) / len(ok))
                    lo.append(min(ok))
                    hi.append(max(ok))
                else:
                    dead.append(m)
            c = colours[name]
            ax.plot(ms, mean, "o-", color=c, label=name)
            ax.fill_between(ms, lo, hi, color=c, alpha=0.25)
            for m in dead:
                ax.plot([m], [1], marker="x", color=c, markersize=10, mew=2,
                        transform=ax.get_xaxis_transform(), clip_on=False)
        ax.set_title(f"{axis}: position RMSE after 20 s")
        ax.set_xlabel("plant mass (kg); both controllers assume 2.0 kg")
        ax.set_ylabel("RMSE (mm)")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels + [], loc="lower center", ncol=2,
               title="\u00d7 at the top of a panel: all 100 seeds diverged at that mass")
    fig.suptitle("Lissajous, 180 s, all six disturbances, 100 seeds per mass "
                 "(line: mean, band: min-max)")
    fig.tight_layout(rect=(0, 0.14, 1, 1))
    fig.savefig(out_png, dpi=110, metadata={"Software": None})


if __name__ == "__main__":
    main(*sys.argv[1:4])
