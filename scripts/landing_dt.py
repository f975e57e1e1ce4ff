#!/usr/bin/env python3
"""Δt convergence of the criteria after wheel lift (issue 17, part 2; SPEC §3.5).

For each case (speed km/h, attack angle deg, wind m/s) and track it prints:
  1. every criterion and the largest normal force at Δt = 1e-4, 5e-5, 2.5e-5 s, the changes and
     whether they are monotone;
  2. the spread of each criterion at Δt = 1e-4 s when the wind speed moves by 1e-6 … 1e-5 m/s
     (a change far below any physical meaning: it measures the sensitivity of the run itself);
  3. the largest single-wheel |Q|/P raw and as a 2 m sliding mean (the averaging the Prud'homme
     criterion already uses), from history.csv sampled at every step, and the number of steps at
     which a loaded wheel's contact point jumps by more than 5 mm (one Hertz point per zone
     switching between competing minima; a count growing as 1/Δt is chatter at the step rate).

Usage: scripts/landing_dt.py [--binary target/release/xwind] [--tracks rigid,ballasted]
                             [--case 350,75,28 --case 300,90,35]
Only the standard library is used. Time: about 2 min on 2 cores (the histories at 2.5e-5 s are
≈ 100 MB each and are written to a temporary directory).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

DTS = [1e-4, 5e-5, 2.5e-5]
WHEELS = [f"w{a}{s}" for a in range(1, 5) for s in "LR"]


def run(binary, speed, angle, wind, track, dt, out=None, extra=()):
    """Every criterion and the largest normal force (kN) of one `xwind simulate --json` run, and
    the static wheel loads; `extra`: more arguments (e.g. `--integrator`, `--model`)."""
    cmd = [binary, "simulate", "--speed-kmh", str(speed), "--angle-deg", str(angle),
           "--wind-ms", repr(wind), "--track", track, "--dt-s", repr(dt), "--json", *extra]
    if out:
        cmd += ["--out", out, "--history-interval-s", repr(dt)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed: {p.stderr}")
    d = json.loads(p.stdout)
    row = {}
    for k, c in d["criteria"].items():
        if "value" in c:
            row[k] = c["value"]
        else:
            row[k + " min"] = c["min"]
            row[k + " max"] = c["max"]
    row["max normal force kN"] = d["peaks"]["max_normal_force_n"] / 1e3
    return row, d["static"]["wheel_load_n"]


def pct(a, b):
    return (b - a) / abs(a) * 100.0 if a != 0 else float("nan")


def lv_peaks(path, speed_kmh, p0):
    """Largest |Q|/P (P ≥ 0.05 P0) raw and as a 2 m sliding mean, over all wheels, and the number
    of steps with a contact-point jump > 5 mm on a loaded wheel."""
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        rows = [x for x in r if x and x[0]]
    dt = float(rows[1][0]) - float(rows[0][0])
    n = max(1, round(2.0 / (speed_kmh / 3.6) / dt))
    raw, mean, jumps = 0.0, 0.0, 0
    for k, w in enumerate(WHEELS):
        ip, iq = head.index(w + "_P_kN"), head.index(w + "_Q_kN")
        iy = head.index(w + "_ycon_mm")
        ys = [float(x[iy]) if x[iy] else None for x in rows]
        jumps += sum(1 for a, b in zip(ys, ys[1:]) if a is not None and b is not None and abs(b - a) > 5.0)
        floor = 0.05 * p0[k] / 1e3
        lv = []
        for x in rows:
            p = float(x[ip] or 0.0)
            lv.append(abs(float(x[iq] or 0.0)) / p if p >= floor else 0.0)
        raw = max(raw, max(lv))
        s = sum(lv[:n])
        best = s
        for i in range(n, len(lv)):
            s += lv[i] - lv[i - n]
            best = max(best, s)
        mean = max(mean, best / n)
    return raw, mean, jumps


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", default="target/release/xwind")
    ap.add_argument("--tracks", default="rigid,ballasted")
    ap.add_argument("--case", action="append", help="speed_kmh,angle_deg,wind_ms")
    a = ap.parse_args()
    cases = [tuple(float(x) for x in c.split(",")) for c in (a.case or ["350,75,28", "300,90,35"])]
    if a.binary == "target/release/xwind":
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "xwind"], check=True)
    for speed, angle, wind in cases:
        for track in a.tracks.split(","):
            title = f"{speed:g} km/h, {angle:g}°, {wind:g} m/s, {track} track"
            rows, lv = {}, {}
            with tempfile.TemporaryDirectory() as tmp:
                for dt in DTS:
                    out = os.path.join(tmp, f"dt{dt}")
                    rows[dt], p0 = run(a.binary, speed, angle, wind, track, dt, out)
                    lv[dt] = lv_peaks(os.path.join(out, "history.csv"), speed, p0)
                    os.remove(os.path.join(out, "history.csv"))
            print(f"\n### {title}: Δt table\n")
            print("| criterion | 1e-4 | 5e-5 | 2.5e-5 | 1e-4→5e-5 | 5e-5→2.5e-5 | monotone |")
            print("|---|---|---|---|---|---|---|")
            for k in rows[DTS[0]]:
                v = [rows[dt][k] for dt in DTS]
                if v[0] == v[1] == v[2]:
                    print(f"| {k} | {v[0]:.5g} | = | = | 0 | 0 | – |")
                    continue
                d1, d2 = pct(v[0], v[1]), pct(v[1], v[2])
                small = abs(d1) < 0.1 and abs(d2) < 0.1
                mono = "yes" if small or ((v[1] - v[0]) * (v[2] - v[1]) >= 0 and abs(d2) <= abs(d1)) else "no"
                print(f"| {k} | {v[0]:.5g} | {v[1]:.5g} | {v[2]:.5g} | {d1:+.2f} % | {d2:+.2f} % | {mono} |")
            print(f"\n### {title}: |Q|/P raw and 2 m sliding mean (history at every step)\n")
            print("| Δt | raw max | 2 m sliding mean max | steps with a contact-point jump > 5 mm |")
            print("|---|---|---|---|")
            for dt in DTS:
                print(f"| {dt:g} | {lv[dt][0]:.4f} | {lv[dt][1]:.4f} | {lv[dt][2]} |")
            print(f"\n### {title}: spread at Δt = 1e-4 s over U + (0, 1e-6, 2e-6, 1e-5) m/s\n")
            runs = [run(a.binary, speed, angle, wind + du, track, 1e-4)[0] for du in (0.0, 1e-6, 2e-6, 1e-5)]
            print("| criterion | U | U+1e-6 | U+2e-6 | U+1e-5 | spread |")
            print("|---|---|---|---|---|---|")
            for k in runs[0]:
                v = [r[k] for r in runs]
                spread = (max(v) - min(v)) / abs(v[0]) * 100.0 if v[0] else 0.0
                print(f"| {k} | " + " | ".join(f"{x:.5g}" for x in v) + f" | {spread:.2f} % |")


if __name__ == "__main__":
    main()
