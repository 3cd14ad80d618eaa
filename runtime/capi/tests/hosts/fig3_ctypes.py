"""A Python host of libpmo through ctypes (no build step): the same checks as fig3.c.

Usage: fig3_ctypes.py path/to/libpmo.so path/to/fig3.pmo; prints key=value lines."""
import ctypes as C
import sys

lib = C.CDLL(sys.argv[1])
OK, SCRIPT_ERROR, INVALID_ARGUMENT, INVALID_HANDLE, BUFFER_TOO_SMALL, IO, FAULT = range(7)


class Cycle(C.Structure):
    _fields_ = [("index", C.c_uint64), ("program_cycle", C.c_int64),
                ("pulses", C.c_int32 * 3), ("errors", C.c_int32 * 3), ("holding", C.c_uint8)]


CALLBACK = C.CFUNCTYPE(C.c_int32, C.c_void_p, C.POINTER(Cycle))
P = C.c_void_p
for name, args in {
    "pmo_session_new": [], "pmo_session_free": [P], "pmo_compile": [P, C.c_char_p, C.POINTER(P)],
    "pmo_compile_file": [P, C.c_char_p, C.POINTER(P)], "pmo_program_free": [P],
    "pmo_program_cycles": [P, C.POINTER(C.c_uint64)], "pmo_program_duration": [P, C.POINTER(C.c_double)],
    "pmo_program_axes": [P, C.POINTER(C.c_uint32)],
    "pmo_program_axis": [P, C.c_uint32, C.POINTER(C.c_uint8), C.POINTER(C.c_uint8)],
    "pmo_program_pulses": [P, C.POINTER(C.c_int32), C.c_size_t, C.POINTER(C.c_size_t)],
    "pmo_program_runs": [P, C.POINTER(C.c_int32), C.POINTER(C.c_uint32), C.c_size_t, C.POINTER(C.c_size_t)],
    "pmo_program_simulate": [P, CALLBACK, P, C.POINTER(P)], "pmo_report_json": [P], "pmo_report_free": [P],
    "pmo_session_diagnostics_json": [P],
}.items():
    getattr(lib, name).argtypes = args
lib.pmo_session_new.restype = P
for name in ["pmo_last_error", "pmo_version", "pmo_report_json", "pmo_session_diagnostics_json"]:
    getattr(lib, name).restype = C.c_char_p


def check(status, expected=OK, what=""):
    if status != expected:
        raise SystemExit(f"{what}: status {status}, expected {expected}: {lib.pmo_last_error().decode()}")


print(f"version={lib.pmo_version().decode()}")
s = lib.pmo_session_new()
p = P()
check(lib.pmo_compile_file(s, sys.argv[2].encode(), C.byref(p)), what="compile")
cycles, duration, axes = C.c_uint64(), C.c_double(), C.c_uint32()
check(lib.pmo_program_cycles(p, C.byref(cycles)))
check(lib.pmo_program_duration(p, C.byref(duration)))
check(lib.pmo_program_axes(p, C.byref(axes)))
print(f"cycles={cycles.value}\nduration={duration.value:.9f}\naxes={axes.value}")
needed = C.c_size_t()
check(lib.pmo_program_pulses(p, None, 0, C.byref(needed)), BUFFER_TOO_SMALL, "size query")
buf = (C.c_int32 * needed.value)()
check(lib.pmo_program_pulses(p, buf, needed.value, None), what="pulses")
for a in range(axes.value):
    axis, joint = C.c_uint8(), C.c_uint8()
    check(lib.pmo_program_axis(p, a, C.byref(axis), C.byref(joint)))
    print(f"net_axis{axis.value}={sum(buf[a::axes.value])}")
runs = C.c_size_t()
check(lib.pmo_program_runs(p, None, None, 0, C.byref(runs)), BUFFER_TOO_SMALL, "runs size")
print(f"runs={runs.value}")

seen = []
callback = CALLBACK(lambda user, cycle: seen.append(cycle.contents.index) or 0)
r = P()
check(lib.pmo_program_simulate(p, callback, None, C.byref(r)), what="simulate")
assert b'"outcome":"completed"' in lib.pmo_report_json(r)
print(f"callback_cycles={len(seen)}")
lib.pmo_report_free(r)

# Misuse is refused with a status, never a crash.
check(lib.pmo_program_cycles(None, C.byref(cycles)), INVALID_HANDLE, "null handle")
check(lib.pmo_compile(s, b"\xff goto;", C.byref(P())), INVALID_ARGUMENT, "invalid UTF-8")
check(lib.pmo_compile(s, b"goto (5000 mm, 0 mm);", C.byref(P())), SCRIPT_ERROR, "script error")
assert b"E06" in lib.pmo_session_diagnostics_json(s), lib.pmo_session_diagnostics_json(s)
check(lib.pmo_program_free(p), what="free")
check(lib.pmo_program_free(p), INVALID_HANDLE, "double free")
check(lib.pmo_session_free(s))
print("misuse=refused")
