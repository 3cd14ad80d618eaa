"""The Python package from outside, as a notebook uses it: fig3's figures agree with the
`pmo` command's (the Rust API), errors are ScriptError with their place, sessions are
independent and repeatable in one process."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import pmo

REPO = pathlib.Path(__file__).resolve().parents[3]
FIG3 = REPO / "examples" / "fig3.pmo"
PMO_BIN = os.environ.get("PMO_BIN", str(REPO / "target" / "debug" / "pmo"))


@pytest.fixture(scope="module")
def rust():
    """fig3 as the `pmo` command compiles it: the reference."""
    out = subprocess.run([PMO_BIN, "compile", str(FIG3)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)["program"]


def test_fig3_figures_match_the_rust_api(rust):
    p = pmo.compile(FIG3)
    runs = rust["runs"]
    assert p.cycles == sum(r["repeat"] for r in runs)
    axes = [a["axis"] for a in rust["header"]["axes"]]
    assert p.axes == [(a["axis"], a["joint"]) for a in rust["header"]["axes"]]
    net = [sum(r["pulses"][a - 1] * r["repeat"] for r in runs) for a in axes]
    assert p.net_pulses == net
    assert p.pulses.shape == (p.cycles, len(axes))
    assert p.pulses.dtype == np.int32
    assert list(p.pulses.sum(axis=0)) == net
    t, q, lam = p.trajectory
    assert t.shape == (p.cycles + 1,) and q.shape == (p.cycles + 1, 3) and lam.shape == t.shape
    assert abs(t[-1] - p.duration_s) < 1e-9
    assert np.isnan(lam[0]) and np.nanmax(lam) > 0.5  # the path is longer than 500 mm


def test_a_script_as_text_compiles_the_same(rust):
    assert pmo.compile(FIG3.read_text()).cycles == pmo.compile(str(FIG3)).cycles


def test_simulate_gives_the_following_error_traces():
    r = pmo.compile(FIG3).simulate()
    assert r.completed and r.outcome == "completed"
    assert r.following_error.shape[1] == 3 and r.following_error.dtype == np.int32
    assert r.max_following_error == int(np.abs(r.following_error).max())
    assert r.joint_angles.shape == r.following_error.shape
    assert json.loads(r.json())["outcome"] == "completed"


def test_errors_are_script_errors_with_their_place():
    with pytest.raises(pmo.ScriptError) as e:
        pmo.compile("let a = 1;\ngoto (5000 mm, 0 mm);")
    err = e.value
    assert err.code.startswith("E06") and err.line == 2 and err.column >= 1
    assert err.diagnostics and err.diagnostics[0]["code"] == err.code
    assert err.message in str(err)


def test_sessions_run_statements_and_share_nothing():
    a = pmo.Session()
    a.run("let y = 300 mm;")
    a.run("goto (y, 300 mm);")
    assert a.program().cycles > 0
    with pytest.raises(pmo.ScriptError):
        a.run("goto (y, nope);")
    assert a.run("1 + 2") == "3"
    # A new session does not see the first one's variables or motion.
    b = pmo.Session()
    with pytest.raises(pmo.ScriptError):
        b.run("goto (y, 300 mm);")
    assert b.program().cycles == 0


def test_repeated_compiles_in_one_process_are_identical():
    first = [pmo.compile(FIG3).pulses for _ in range(3)]
    assert all(np.array_equal(first[0], f) for f in first)
