"""The robustness table of docs/robustness.md from two `ferrolink sweep` summaries.

    python3 docs/robustness/table.py docs/robustness/paper.csv docs/robustness/baseline.csv

Per plant mass and controller: the number of diverged runs, and over the runs that did
not diverge (as the sweep's summary.md does) the mean and max of the position RMSE
after the 20 s ascent per axis, the largest rotor speed and the time in saturation.
"""
import csv
import sys


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fmt(v, scale=1.0, digits=1):
    return "–" if v is None else f"{v * scale:.{digits}f}"


def main(paper_csv, pid_csv):
    runs = {"paper": load(paper_csv), "PID": load(pid_csv)}
    masses = sorted({float(r["quad.mass"]) for r in runs["paper"]})
    print(
        "| mass (kg) | controller | diverged | x RMSE mean / max (mm) | y RMSE mean / max (mm) "
        "| z RMSE mean / max (mm) | peak rotor speed (rad/s) | saturation time mean / max (s) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for m in masses:
        for name in ["paper", "PID"]:
            rows = [r for r in runs[name] if float(r["quad.mass"]) == m]
            ok = [r for r in rows if r["diverged"] == "no"]
            diverged = sum(r["diverged"] == "yes" for r in rows)

            def column(c):
                v = [float(r[c]) for r in ok]
                return (sum(v) / len(v), max(v)) if v else (None, None)

            cells = [f"{m:g}", name, f"{diverged} / {len(rows)}"]
            for axis in "xyz":
                mean, top = column(f"pos_rmse_{axis}")
                cells.append(f"{fmt(mean, 1e3)} / {fmt(top, 1e3)}")
            cells.append(fmt(column("peak_rotor_speed")[1]))
            mean, top = column("saturation_time")
            cells.append(f"{fmt(mean, 1, 2)} / {fmt(top, 1, 2)}")
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(*sys.argv[1:3])
