#!/usr/bin/env python3
"""Compare pmo's time_optimal profile with toppra (Pham & Pham 2018) on the
same joint paths and the same grid.

Installs toppra into its own virtual environment (target/toppra-venv), asks
`cargo run --example topp_paths` for the joint paths and pmo's durations, and
runs toppra's TOPPRA with the same velocity and acceleration limits, the grid
points being pmo's samples. On fine grids (step ≤ 0.5 mm, pmo's default
resolution) it passes when every pmo duration is within 0.2 % of toppra's and
not longer than it (1e-6 relative for rounding); coarser grids are printed for
information, since the two discretise q'' differently (pmo: finite differences
of exact inverse kinematics; toppra: a cubic spline through the same samples).

It also reports each planner's time per grid point, measured in the same run
(best of a few repetitions): pmo's time_optimal in a release build against
toppra's TOPPRA with its default solver.

Then the bar of issue 7: pmo at its default resolution (0.5 mm), the move
the compiler really makes (retimed where its DDA samples needed it), within
0.05 % of toppra on a fine grid (0.025 mm, 10^4–4·10^4 points), on every
path: a line, an arc, fig3, arcs by radius, centre and via point with a full
circle, a 3-D path; and issue 12's 0.2 % on a welding seam of 20 pieces
with its corners blended within 1 mm. The blended seam goes to toppra as one
cubic spline per segment, joined at the segments' boundaries: its joint path
has 38 jumps of q'' where the blend arcs meet the lines, and one C² spline
through all the samples overshoots at each (4 % slower than the path, 2.6 %
still at 0.025 mm). Its acceleration constraint takes, at the end of each
interval, the derivatives of the piece the interval lies on (toppra's own
would use the next piece's there, a constraint the path does not have).

Usage: python3 stdlib/scripts/toppra_compare.py [STEP_M ...]
"""
import json
import os
import subprocess
import sys
import venv

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV = os.path.join(ROOT, "target", "toppra-venv")


def ensure_toppra():
    py = os.path.join(VENV, "bin", "python")
    if not os.path.exists(py):
        venv.create(VENV, with_pip=True)
    check = subprocess.run([py, "-c", "import toppra"], capture_output=True)
    if check.returncode != 0:
        subprocess.run([py, "-m", "pip", "install", "-q", "toppra==0.6.10", "numpy", "scipy"], check=True)
    return py


def toppra_durations(py, cases):
    code = r"""
import json, sys, time
import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint
from scipy.interpolate import CubicSpline
ta.setup_logging("WARNING")

class PiecewiseSpline(ta.interpolator.AbstractGeometricPath):
    # One cubic spline per path segment, the pieces meeting at the segments'
    # boundary samples: q'' may jump there, as it does where an arc meets a line.
    # At a boundary sample the path is evaluated on the piece that starts there.
    def __init__(self, ss, qs, breaks):
        self.ss = ss
        self.bounds = [0] + list(breaks) + [len(ss) - 1]
        self.starts = np.array([ss[a] for a in self.bounds[:-1]])
        self.pieces = [CubicSpline(ss[a:b + 1], qs[a:b + 1], axis=0) for a, b in zip(self.bounds[:-1], self.bounds[1:])]
    def piece(self, s):
        return np.clip(np.searchsorted(self.starts, s, side="right") - 1, 0, len(self.pieces) - 1)
    def __call__(self, s, order=0):
        s = np.atleast_1d(s)
        return np.array([self.pieces[w](x, order) for w, x in zip(self.piece(s), s)])
    @property
    def dof(self):
        return self.pieces[0].c.shape[2]
    @property
    def path_interval(self):
        return np.array([self.ss[0], self.ss[-1]])

class OneSidedAcceleration(constraint.JointAccelerationConstraint):
    # toppra's interpolation discretisation bounds the acceleration at the end
    # of interval i with the derivatives at node i+1; at a boundary sample
    # those are the next piece's, so the interval before it would be held to
    # the next segment's q'' with its own u, a constraint the path does not
    # have (0.5 % slower on the blended seam). Here each interval's end takes
    # the derivatives of the piece it lies on, as the path's own.
    def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
        a, b, c, F, g, ub, xb = super().compute_constraint_params(path, gridpoints, *args, **kwargs)
        dof = path.dof
        for k in path.bounds[1:-1]:
            own = path.pieces[path.piece(gridpoints[k - 1])]
            s, h = gridpoints[k], gridpoints[k] - gridpoints[k - 1]
            a[k - 1, dof:] = own(s, 1) + 2 * h * own(s, 2)
            b[k - 1, dof:] = own(s, 2)
        return a, b, c, F, g, ub, xb

cases = json.load(sys.stdin)
out = []
for c in cases:
    ss = np.array(c["lambda"]); qs = np.array(c["q"])
    v = np.array(c["vmax"]); a = np.array(c["amax"])
    if c.get("breaks"):
        path = PiecewiseSpline(ss, qs, c["breaks"])
        acceleration = OneSidedAcceleration(np.stack([-a, a], axis=1))
    else:
        path = ta.SplineInterpolator(ss, qs)
        acceleration = constraint.JointAccelerationConstraint(np.stack([-a, a], axis=1))
    cons = [constraint.JointVelocityConstraint(np.stack([-v, v], axis=1)), acceleration]
    inst = algo.TOPPRA(cons, path, gridpoints=ss, parametrizer="ParametrizeConstAccel")
    best = float("inf")
    for _ in range(c.get("repeats", 3)):
        t0 = time.perf_counter()
        res = algo.TOPPRA(cons, path, gridpoints=ss, parametrizer="ParametrizeConstAccel").compute_parameterization(0, 0)
        best = min(best, time.perf_counter() - t0)
    sd = np.maximum(res[1], 0.0)
    t = float(np.sum(2.0 * np.diff(ss) / (sd[:-1] + sd[1:])))
    out.append([t, best / len(ss)])
print(json.dumps(out))
"""
    r = subprocess.run([py, "-c", code], input=json.dumps(cases), capture_output=True, text=True, check=True)
    return json.loads(r.stdout)


DEFAULT_STEP = "0.0005"
REFERENCE_STEP = "0.000025"


def pmo_cases(step):
    r = subprocess.run(
        ["cargo", "run", "-q", "--release", "-p", "pmo-stdlib", "--example", "topp_paths", "--", step],
        cwd=ROOT, capture_output=True, text=True, check=True)
    return json.loads(r.stdout)


def reference_check(py):
    """pmo's compiled move at the default resolution against toppra on a fine grid."""
    ours = {c["name"]: c for c in pmo_cases(DEFAULT_STEP)}
    fine = pmo_cases(REFERENCE_STEP)
    for c in fine:
        c["repeats"] = 1
    theirs = toppra_durations(py, fine)
    failed = False
    print(f"\npmo at {float(DEFAULT_STEP) * 1e3} mm (compiled) against toppra at {float(REFERENCE_STEP) * 1e3} mm")
    print(f"{'path':6} {'toppra pts':>10} {'pmo s':>10} {'toppra s':>10} {'pmo/toppra':>11}")
    for c, (t, _) in zip(fine, theirs):
        mine = ours[c["name"]]["compiled_duration"]
        ratio = mine / t
        # Issue 7's bar for smooth paths; issue 12's for the blended seam,
        # whose 38 jumps of q'' each cost the grid O(h) (0.12 % at 0.5 mm,
        # 0.006 % at 0.025 mm, where toppra's grid is).
        bar = 1.002 if c.get("breaks") else 1.0005
        ok = ratio <= bar
        failed |= not ok
        print(f"{c['name']:6} {len(c['lambda']):10d} {mine:10.6f} {t:10.6f} {ratio:11.6f}{'' if ok else f'  FAIL (> {bar})'}")
    return failed


def main():
    steps = sys.argv[1:] or ["0.002", DEFAULT_STEP, "0.00025"]
    py = ensure_toppra()
    failed = False
    print(f"{'path':6} {'step mm':>8} {'points':>7} {'pmo s':>10} {'toppra s':>10} {'pmo/toppra':>11}"
          f" {'pmo µs/pt':>10} {'toppra µs/pt':>13} {'speed-up':>9}")
    for step in steps:
        cases = pmo_cases(step)
        theirs = toppra_durations(py, cases)
        for c, (t, their_cost) in zip(cases, theirs):
            ratio = c["duration"] / t
            fine = float(step) <= 0.0005 + 1e-12
            ok = not fine or (abs(ratio - 1.0) <= 2e-3 and ratio <= 1.0 + 1e-6)
            failed |= not ok
            ours = c["seconds_per_point"]
            print(f"{c['name']:6} {float(step) * 1e3:8.2f} {len(c['lambda']):7d} {c['duration']:10.6f} {t:10.6f} {ratio:11.6f}"
                  f" {ours * 1e6:10.3f} {their_cost * 1e6:13.2f} {their_cost / ours:8.0f}x"
                  f"{'' if ok else '  FAIL'}{'' if fine else '  (coarse: not checked)'}")
    failed |= reference_check(py)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
