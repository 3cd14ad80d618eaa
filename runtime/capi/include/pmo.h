/*
 * pmo.h: the C ABI of pmo, a motion language for PUMA 560 robots on a PCL-832 DDA card.
 * Generated from runtime/capi/src by cbindgen (`BLESS=1 cargo test -p pmo-capi --test header`);
 * a test fails when this file and the code disagree. Do not edit by hand.
 *
 * Ownership: every `pmo_*_new`/`pmo_compile*` result is owned by the caller and freed with its
 * `pmo_*_free`. Strings returned (`const char *`) belong to the handle they came from and stay
 * valid until the next call on that handle or its free; copy them to keep them.
 * Freed or foreign handles are refused with PMO_STATUS_INVALID_HANDLE, not dereferenced.
 *
 * Threads: a handle is used by one thread at a time; different handles may be used from
 * different threads at once. pmo_last_error() is per thread.
 *
 * Errors: every function that can fail returns a PmoStatus (PMO_STATUS_OK is 0); the message of the
 * last failure on this thread is pmo_last_error(). No function aborts the host: null pointers,
 * invalid UTF-8, small buffers and internal panics are reported as statuses.
 */

#ifndef PMO_H
#define PMO_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

// A callback's answer: go on.
#define PMO_CONTINUE 0

// A callback's answer: stop along the path within the limits (feed hold).
#define PMO_HOLD 1

// A callback's answer: stop at once.
#define PMO_STOP 2

// What a pmo function reports. `PMO_STATUS_OK` is 0; on any other status,
// `pmo_last_error()` says what went wrong.
typedef enum PmoStatus {
  // It worked.
  PMO_STATUS_OK = 0,
  // The script has errors: the session's diagnostics JSON lists them.
  PMO_STATUS_SCRIPT_ERROR = 1,
  // A null pointer, invalid UTF-8 or a value out of range was passed.
  PMO_STATUS_INVALID_ARGUMENT = 2,
  // The handle is null, freed already, or not one of this library's.
  PMO_STATUS_INVALID_HANDLE = 3,
  // The caller's buffer is too small; `*needed` says how many elements it needs.
  PMO_STATUS_BUFFER_TOO_SMALL = 4,
  // A file could not be read.
  PMO_STATUS_IO = 5,
  // The program ran but its execution stopped on a fault or a stop request (the report says which).
  PMO_STATUS_FAULT = 6,
  // A bug in pmo (a panic inside was caught).
  PMO_STATUS_INTERNAL = 7,
} PmoStatus;

// A compiled pulse program (and the simulator settings its script gave).
typedef struct PmoProgram PmoProgram;

// An execution report.
typedef struct PmoReport PmoReport;

// A script session and the diagnostics of its last call.
typedef struct PmoSession PmoSession;

// What the host's callback sees after each DDA cycle.
typedef struct PmoCycle {
  // Cycles run so far, this one included.
  uint64_t index;
  // The program cycle that ran (0-based), or −1 in a hold or while settling.
  int64_t program_cycle;
  // Pulses sent per card axis 1–3.
  int32_t pulses[3];
  // Error counters per card axis 1–3 at the end of the cycle.
  int32_t errors[3];
  // 1 while a controlled stop (feed hold) runs.
  uint8_t holding;
} PmoCycle;

// Called after every cycle with the host's `user` pointer; returns
// PMO_CONTINUE, PMO_HOLD (a controlled stop along the path) or PMO_STOP (at once).
// It runs on the thread that called pmo_program_simulate().
typedef int32_t (*PmoCycleCallback)(void *user, const struct PmoCycle *cycle);

#ifdef __cplusplus
extern "C" {
#endif // __cplusplus

// The message of the last failure on this thread ("" if none). Valid until
// the next failing call on this thread.
const char *pmo_last_error(void);

// The library's version, e.g. "0.1.0" (static, never freed).
const char *pmo_version(void);

// Frees a program (NULL is ignored).
enum PmoStatus pmo_program_free(struct PmoProgram *program);

// The program's duration on the card, seconds (every cycle at its DDA period).
enum PmoStatus pmo_program_duration(const struct PmoProgram *p, double *seconds);

// The number of DDA cycles.
enum PmoStatus pmo_program_cycles(const struct PmoProgram *p, uint64_t *cycles);

// The number of card axes the program drives (the columns of pmo_program_pulses()).
enum PmoStatus pmo_program_axes(const struct PmoProgram *p, uint32_t *axes);

// Column `index` (0-based) of the pulse buffers: its card axis and the joint it drives (1-based).
enum PmoStatus pmo_program_axis(const struct PmoProgram *p,
                                uint32_t index,
                                uint8_t *axis,
                                uint8_t *joint);

// Writes the pulses of every cycle into `buffer`, cycle by cycle, one column
// per program axis (cycles × axes int32 values). With a `len` too small it
// writes nothing and returns PMO_STATUS_BUFFER_TOO_SMALL; `*needed` (if not NULL)
// always receives the number of elements needed.
//
// # Safety
// `buffer` must point to `len` writable int32 values (or be NULL with `len` 0).
enum PmoStatus pmo_program_pulses(const struct PmoProgram *p,
                                  int32_t *buffer,
                                  size_t len,
                                  size_t *needed);

// The run-length encoding: run i repeats `pulses[i·axes .. (i+1)·axes]` for
// `repeats[i]` cycles. `len` is the number of runs both buffers hold.
//
// # Safety
// `pulses` must point to `len × axes` writable int32 values and `repeats` to
// `len` uint32 values (or both be NULL with `len` 0).
enum PmoStatus pmo_program_runs(const struct PmoProgram *p,
                                int32_t *pulses,
                                uint32_t *repeats,
                                size_t len,
                                size_t *needed);

// The program as pmo's JSON (docs/program-format.md); owned by the program.
const char *pmo_program_json(struct PmoProgram *p);

// Runs the program on the simulator of card, servos and arm (as `pmo run`),
// calling `callback` (may be NULL) after every cycle. The report is written
// to `*report` also when the execution stopped; then the status is PMO_STATUS_FAULT.
enum PmoStatus pmo_program_simulate(const struct PmoProgram *program,
                                    PmoCycleCallback callback,
                                    void *user,
                                    struct PmoReport **report);

// Whether every cycle ran and every axis ended on target (1) or not (0).
enum PmoStatus pmo_report_completed(const struct PmoReport *report, uint8_t *completed);

// The report as JSON (outcome, cycles, per-axis following error, faults,
// hold; without the per-cycle traces). Owned by the report.
const char *pmo_report_json(struct PmoReport *report);

// Frees a report (NULL is ignored).
enum PmoStatus pmo_report_free(struct PmoReport *report);

// A new session with the default robot, card and sandbox limits; NULL only
// if pmo failed internally (see pmo_last_error()). Free it with pmo_session_free().
struct PmoSession *pmo_session_new(void);

// Frees a session (NULL is ignored; a freed one is PMO_STATUS_INVALID_HANDLE).
enum PmoStatus pmo_session_free(struct PmoSession *session);

// Compiles a whole script (UTF-8 text) into a program, independent of the
// statements the session ran. PMO_STATUS_SCRIPT_ERROR: see pmo_session_diagnostics_json().
enum PmoStatus pmo_compile(struct PmoSession *session,
                           const char *source,
                           struct PmoProgram **program);

// Compiles the script in the file at `path` (UTF-8 path); PMO_STATUS_IO if it cannot be read.
enum PmoStatus pmo_compile_file(struct PmoSession *session,
                                const char *path,
                                struct PmoProgram **program);

// Runs statements in the session (variables, functions, paths and the
// robot's pose carry over to the next call). PMO_STATUS_SCRIPT_ERROR leaves the
// session as it was; see pmo_session_diagnostics_json().
enum PmoStatus pmo_session_run(struct PmoSession *session, const char *statements);

// The program of every motion the session's statements ran so far.
enum PmoStatus pmo_session_program(struct PmoSession *session, struct PmoProgram **program);

// What the script printed (`print`, `debug`) in the session's last compile
// or run, one line each. Owned by the session; NULL for an invalid handle.
const char *pmo_session_printed(const struct PmoSession *session);

// The diagnostics of the session's last compile or run (line and column
// count from the session's transcript of every statement run), as a JSON array of
// {code, severity, message, line, column, end_line, end_column, span, help, labels}.
// Owned by the session; NULL for an invalid handle.
const char *pmo_session_diagnostics_json(struct PmoSession *session);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

#endif  /* PMO_H */
