#!/usr/bin/env python3
"""Tables of the study of docs/linear-analysis.md from the output of
docs/linear-analysis.sh: OUT/CASE.json (the models written by --out, with their trim)
and docs/linear-analysis/CASE/margins.json (written by --bode). Rewrites the text
between the study markers of the doc given as second argument."""
import json
import os
import sys

out, doc = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
BEGIN, END = "<!-- study-tables:begin -->", "<!-- study-tables:end -->"

# name, loop, opened at, design target (rad/s) or None
LOOPS = [
    ("pid_roll", "PID roll (attitude)", "mix.u[1]", 20.0),
    ("pid_pitch", "PID pitch (attitude)", "mix.u[2]", 20.0),
    ("pid_yaw", "PID yaw (attitude)", "mix.u[3]", 20.0),
    ("pid_roll_inner", "PID roll, position gains 0", "mix.u[1]", 20.0),
    ("pid_x", "PID x (position)", "p2a.U_x", 2.0),
    ("pid_y", "PID y (position)", "p2a.U_y", 2.0),
    ("pid_z", "PID z (position)", "p2a.U_z", 2.0),
    ("paper_roll", "paper roll (attitude)", "mix.u[1]", None),
    ("paper_pitch", "paper pitch (attitude)", "mix.u[2]", None),
    ("paper_x", "paper x (position)", "p2a.U_x", None),
]


def g(v, digits=4):
    if v is None:
        return "-"
    return f"{v:.{digits}g}"


def model(name):
    with open(os.path.join(out, name + ".json")) as f:
        return json.load(f)


def margins_row(name, loop, wire, target):
    with open(os.path.join(here, name, "margins.json")) as f:
        m = json.load(f)
    wc, pm = m["gain_crossover_w"], m["phase_margin_deg"]
    pcs = m["phase_crossovers"]
    up = [p for p in pcs if wc is None or p["w"] > wc]
    down = [p for p in pcs if wc is not None and p["w"] < wc]
    gm_up = min(up, key=lambda p: p["gain_margin_db"]) if up else None
    # Below the crossover a phase crossover bounds how much the gain may fall: the one
    # closest to 0 dB.
    gm_dn = max(down, key=lambda p: p["gain_margin_db"]) if down else None
    cell = lambda p: f"{p['gain_margin_db']:.1f} dB at {g(p['w'])}" if p else "none"
    ncross = len(m["gain_crossovers"])
    more = f" ({ncross} crossovers)" if ncross > 1 else ""
    return (
        f"| {loop} | `{wire}` | {g(wc)}{more} | {g(pm, 3)} | {cell(gm_up)} | {cell(gm_dn)} "
        f"| {g(m['bandwidth_w'])} | {g(target) if target else '-'} |"
    )


def trim_row(name):
    m = model(name)
    t = m["trim"]
    freed = [i for i, s in enumerate(m["states"]) if s in t["freed"]]
    drift = max((abs(t["x_dot"][i]) for i in freed), default=None)
    worst = max(freed, key=lambda i: abs(t["x_dot"][i]), default=None)
    omega = [v for n, v in zip(m["outputs"], m["y0"]) if n.startswith("mix.omega")]
    s = [v for n, v in zip(m["outputs"], m["y0"]) if n.endswith("smc.S")]
    left = "" if drift is None else " (largest rate %.1e, %s)" % (drift, m["states"][worst])
    speeds = ", ".join("%.2f" % w for w in omega)
    return (
        f"| {name} | {len(m['states'])} | {t['iterations']} | {t['residual']:.1e} "
        f"| {len(freed)}{left} | {speeds} | {g(s[0]) if s else '-'} |"
    )


def poles(name, limit):
    """Distinct closed-loop poles away from the origin, slowest first, with counts."""
    m = model(name)
    seen = []
    for p in sorted(m["poles"], key=lambda p: (abs(complex(p["re"], p["im"])), p["im"])):
        z = complex(p["re"], p["im"])
        if abs(z) < 1e-3 or z.imag < -1e-9:
            continue
        for k in seen:
            if abs(k[0] - z) < 1e-4 * max(1.0, abs(z)):
                k[1] += 1
                break
        else:
            seen.append([z, 1])
    cells = []
    for z, n in seen[:limit]:
        s = g(z.real) if abs(z.imag) < 1e-9 else f"{g(z.real)} ± {g(z.imag)}j"
        cells.append(s + (f" (×{n})" if n > 1 else ""))
    zero = sum(1 for p in m["poles"] if abs(complex(p["re"], p["im"])) < 1e-3)
    return ", ".join(cells) + f"; {zero} within 1e-3 of the origin"


lines = [BEGIN, "", "Margins at hover (`margins.json` of each folder; ω in rad/s):", ""]
lines += [
    "| loop | opened at | gain crossover ω_c | phase margin (deg) | gain margin above ω_c | gain margin below ω_c | closed-loop bandwidth | design ω |",
    "|---|---|---|---|---|---|---|---|",
]
lines += [margins_row(*row) for row in LOOPS]
lines += ["", "Trims (from `--out`; residual: the largest derivative required to vanish, tolerance 1e-9):", ""]
lines += [
    "| case | states | iterations | residual | freed (largest rate left) | rotor speeds (rad/s) | S of roll |",
    "|---|---|---|---|---|---|---|",
]
lines += [trim_row(n) for n in ["pid_closed", "paper_closed"]]
lines += ["", "Closed-loop poles at hover (distinct, slowest first):", ""]
lines += [f"- PID baseline ({len(model('pid_closed')['states'])} states): {poles('pid_closed', 40)}."]
lines += [f"- paper loop ({len(model('paper_closed')['states'])} states): {poles('paper_closed', 40)}."]
lines += ["", END]

text = open(doc).read()
a, b = text.index(BEGIN), text.index(END) + len(END)
open(doc, "w").write(text[:a] + "\n".join(lines) + text[b:])
