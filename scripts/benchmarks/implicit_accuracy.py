#!/usr/bin/env python3
"""Issue 21 stage 1: every criterion of `--integrator newmark-track` against the Zhai reference
(dt 5e-5 s) at four regimes; prints a markdown table. Usage:
  scripts/benchmarks/implicit_accuracy.py [DURATION_S] > table.md
(run from the repository root after `cargo build --release`)."""
import json, subprocess, sys

import os
X = os.environ.get("XWIND", "target/release/xwind")
DUR = sys.argv[1] if len(sys.argv) > 1 else "1.5"
CASES = [(300, 20), (300, 35), (200, 25), (400, 25)]
RUNS = [("zhai", "5e-5"), ("zhai", "2.5e-5"), ("zhai", "1e-4"), ("zhai-physical", "1.25e-5"),
        ("newmark-track", "2.5e-5"),
        ("newmark-track", "4e-5"), ("newmark-track", "5e-5"), ("newmark-track", "6.25e-5")]
KEYS = ["unloading", "nadal", "axle_sum", "bogie_side", "prudhomme", "overturning",
        "running_gear_unloading", "wheel_rise", "lv_time", "lv_distance"]


def run(v, u, integ, dt):
    out = subprocess.run([X, "simulate", "--speed-kmh", str(v), "--wind-ms", str(u), "--json",
                          "--duration-s", DUR, "--integrator", integ, "--dt-s", dt],
                         capture_output=True, text=True)
    if out.returncode != 0:
        return None, out.stderr.strip()
    return json.loads(out.stdout), None


for v, u in CASES:
    res = {}
    for integ, dt in RUNS:
        res[(integ, dt)] = run(v, u, integ, dt)
    ref = res[RUNS[0]][0]
    print(f"\n### {v} km/h, 90°, U = {u} m/s (duration {DUR} s after entry)\n")
    print("| criterion | " + " | ".join(f"{i} {d}" for i, d in RUNS) + " |")
    print("|---" * (len(RUNS) + 1) + "|")
    for k in KEYS + ["status", "wall_s", "steps"]:
        row = [k]
        for r in RUNS:
            d, err = res[r]
            if d is None:
                row.append("refused")
                continue
            if k == "status":
                o = d["outcome"]
                row.append(o["status"] + (f" {o.get('mode','')} {o.get('at_s',0):.3f}" if o["status"] != "completed" else ""))
            elif k in ("wall_s", "steps"):
                row.append(f"{d['run'][k]:.3g}" if k == "wall_s" else str(d["run"][k]))
            else:
                x = d["criteria"][k]["value"]
                x0 = ref["criteria"][k]["value"]
                rel = "" if r == RUNS[0] or x0 == 0 else f" ({100 * (x - x0) / abs(x0):+.2f} %)"
                row.append(f"{x:.4g}{rel}")
        print("| " + " | ".join(row) + " |")
    sys.stdout.flush()
