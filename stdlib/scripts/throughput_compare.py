#!/usr/bin/env python3
"""Issue 14's throughput bars, measured in one run on this machine.

1. The whole `pmo compile` process on a zigzag raster of 10^5 path samples
   at `resolution 1 mm` (250 legs of 400 mm, 0.2 mm apart) against toppra's
   TOPPRA solve on the same grid: the same joint samples, velocity and
   acceleration limits (0.5 rad/s, 1 rad/s^2), one cubic spline per segment.
   (Every 1000 legs the raster starts again, as in runtime/benches/samples.rs,
   so that a long scan stays in reach.)
   toppra is timed on `compute_parameterization` alone, best of 3; pmo on
   the wall time of the whole process (start-up, script, sampling, inverse
   kinematics, planning, DDA, pulses, binary output), best of 7. toppra does
   not know the corners are stops, so its duration is not compared here;
   `toppra_compare.py` compares durations.
2. The whole process on 10^6 and 2*10^6 samples at 0.5 mm, in samples per
   second (the bar: 5 M/s).

Installs toppra into target/toppra-venv as toppra_compare.py does, builds the
release `pmo`. Prints the figures; exits 0 (a benchmark, not a test).

Usage: python3 stdlib/scripts/throughput_compare.py
"""
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import toppra_compare  # noqa: E402

ROOT = toppra_compare.ROOT
PMO = os.path.join(ROOT, "target", "release", "pmo")


def script(legs, resolution):
    """The zigzag of `topp_paths STEP zigzag LEGS` as a pmo script (the samples bench's)."""
    with open(os.path.join(ROOT, "runtime", "benches", "common", "zigzag.pmo.in")) as f:
        return f.read().replace("{legs}", str(legs)).replace("{resolution}", resolution)


def pmo_compile_seconds(source, repeats):
    """Best wall time of the whole `pmo compile` process, seconds."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "zigzag.pmo")
        with open(path, "w") as f:
            f.write(source)
        best = float("inf")
        for _ in range(repeats):
            t0 = time.perf_counter()
            subprocess.run([PMO, "compile", path, "--format", "binary", "-o", os.path.join(d, "z.bin"),
                            "--max-memory", "0"], check=True, capture_output=True)
            best = min(best, time.perf_counter() - t0)
        return best


def main():
    py = toppra_compare.ensure_toppra()
    subprocess.run(["cargo", "build", "-q", "--release", "-p", "pmo-runtime", "--bin", "pmo"], cwd=ROOT, check=True)
    legs = 250
    r = subprocess.run(
        ["cargo", "run", "-q", "--release", "-p", "pmo-stdlib", "--example", "topp_paths", "--", "0.001", "zigzag", str(legs)],
        cwd=ROOT, capture_output=True, text=True, check=True)
    case = json.loads(r.stdout)[0]
    case["repeats"] = 3
    points = len(case["lambda"])
    _, toppra_per_point = toppra_compare.toppra_durations(py, [case])[0]
    toppra_solve = toppra_per_point * points
    ours = pmo_compile_seconds(script(legs, "1 mm"), 7)
    print(f"zigzag of {legs} legs at 1 mm, {points} grid points")
    print(f"  toppra solve            {toppra_solve * 1e3:10.1f} ms")
    print(f"  pmo compile, whole      {ours * 1e3:10.1f} ms   ({toppra_solve / ours:.1f}x faster; bar 100x)")
    print(f"  pmo planner alone       {case['seconds_per_point'] * points * 1e3:10.1f} ms   "
          f"({toppra_per_point / case['seconds_per_point']:.0f}x faster per grid point)")
    # 802 samples a leg at 0.5 mm (800 along it, 2 on the step).
    for samples in (10**6, 2 * 10**6):
        legs = samples // 802
        s = pmo_compile_seconds(script(legs, "0.5 mm"), 3)
        n = legs * 802 + 1
        print(f"zigzag of {legs} legs at 0.5 mm, {n} samples: {s:.3f} s, {n / s / 1e6:.2f} M samples/s (bar 5)")


if __name__ == "__main__":
    main()
