#!/usr/bin/env python3
"""Landing peaks on the ballasted track with the rail's conditioned and its physical masses
(issue 17, part 2): is the Δt dependence of the raw peaks after a landing the model's or the
explicit integrator's conditioning of the rail?

The default integrator (`zhai`) runs the ballasted track with the harmonics beyond the sleeper
Nyquist wavelength mass-scaled and the rail's fastest blocks conditioned, so that Zhai's method
is stable at 1e-4 s (`crates/solver/src/track/ballasted/mod.rs`, module docs). `zhai-physical`
runs the same method on the physical masses (stable below ≈ 4.3e-5 s at 300 km/h);
`newmark-track` integrates the physical-mass track and the contact implicitly (stable below
≈ 8.8e-4 s at 300 km/h; the vehicle sets the limit). For each
case it prints every criterion and the largest normal force per integrator at three halvings of
Δt, the change per halving and whether it is monotone, and the spread when the wind moves by
1e-5 m/s at the middle step (the run's own sensitivity).

Usage: scripts/landing_physical.py [--binary target/release/xwind] [--case 300,90,35 ...]
                                   [--model FILE] (e.g. a model with "contact": {"normal_law": "strip"})
Only the standard library is used. Time: about 4 min per case on 2 cores.
"""
import argparse
import concurrent.futures

import landing_dt  # the same directory: its `run` builds and reads one `simulate --json`

STEPS = {
    "zhai": [1e-4, 5e-5, 2.5e-5],
    "zhai-physical": [2.5e-5, 1.25e-5, 6.25e-6],
    "newmark-track": [1e-4, 5e-5, 2.5e-5],
}


def run(binary, model, speed, angle, wind, integrator, dt):
    extra = ["--integrator", integrator] + (["--model", model] if model else [])
    return landing_dt.run(binary, speed, angle, wind, "ballasted", dt, extra=extra)[0]


def pct(a, b):
    return (b - a) / abs(a) * 100.0 if a else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", default="target/release/xwind")
    ap.add_argument("--case", action="append", help="speed_kmh,angle_deg,wind_ms")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--model", help="model file (JSON, as `xwind model show` prints)")
    a = ap.parse_args()
    cases = [tuple(float(x) for x in c.split(",")) for c in (a.case or ["300,90,35"])]
    for speed, angle, wind in cases:
        jobs = [(i, dt, wind) for i, dts in STEPS.items() for dt in dts]
        jobs += [(i, dts[1], wind + 1e-5) for i, dts in STEPS.items()]
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
            rows = list(ex.map(lambda j: run(a.binary, a.model, speed, angle, j[2], j[0], j[1]), jobs))
        got = dict(zip(jobs, rows))
        for integrator, dts in STEPS.items():
            title = f"{speed:g} km/h, {angle:g}°, {wind:g} m/s, ballasted track, `{integrator}`"
            print(f"\n### {title}\n")
            head = " | ".join(f"{dt:g} s" for dt in dts)
            print(f"| criterion | {head} | 1st halving | 2nd halving | monotone | wind +1e-5 m/s at {dts[1]:g} s |")
            print("|---|---|---|---|---|---|---|---|")
            base = got[(integrator, dts[0], wind)]
            for k in base:
                v = [got[(integrator, dt, wind)][k] for dt in dts]
                d1, d2 = pct(v[0], v[1]), pct(v[1], v[2])
                small = abs(d1) < 0.1 and abs(d2) < 0.1
                mono = "yes" if small or ((v[1] - v[0]) * (v[2] - v[1]) >= 0 and abs(d2) <= abs(d1)) else "no"
                dw = pct(v[1], got[(integrator, dts[1], wind + 1e-5)][k])
                cells = " | ".join(f"{x:.5g}" for x in v)
                print(f"| {k} | {cells} | {d1:+.2f} % | {d2:+.2f} % | {mono} | {dw:+.2f} % |")


if __name__ == "__main__":
    main()
