"""The cost of the Python package: pmo.compile(fig3) against the same compile through the C ABI
(ctypes, the thinnest Python call), in one run. runtime/capi/benches/embedding.rs gives the C ABI
against Rust; together they give Python against Rust.

Usage: python compile_fig3.py path/to/libpmo.so   (with the pmo package installed)"""
import ctypes as C
import pathlib
import statistics
import sys
import time

import pmo

FIG3 = (pathlib.Path(__file__).resolve().parents[3] / "examples" / "fig3.pmo").read_text()
lib = C.CDLL(sys.argv[1])
lib.pmo_session_new.restype = C.c_void_p
lib.pmo_compile.argtypes = [C.c_void_p, C.c_char_p, C.POINTER(C.c_void_p)]
lib.pmo_program_free.argtypes = [C.c_void_p]
session = lib.pmo_session_new()
source = FIG3.encode()


def c_abi():
    p = C.c_void_p()
    assert lib.pmo_compile(session, source, C.byref(p)) == 0
    lib.pmo_program_free(p)


def python():
    pmo.compile(FIG3)


def best_of(f, rounds=15, n=20):
    """Median over rounds of the mean time per call; interleaved callers share the noise."""
    times = []
    for _ in range(rounds):
        t = time.perf_counter()
        for _ in range(n):
            f()
        times.append((time.perf_counter() - t) / n)
    return statistics.median(times)


for f in (c_abi, python):
    f()
c, p = [], []
for _ in range(5):
    c.append(best_of(c_abi))
    p.append(best_of(python))
c, p = statistics.median(c), statistics.median(p)
print(f"compile fig3: C ABI (ctypes) {c * 1e3:.3f} ms, Python package {p * 1e3:.3f} ms, ratio {p / c:.3f}")
