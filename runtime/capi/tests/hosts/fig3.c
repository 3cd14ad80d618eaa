/* A C host of libpmo: compiles examples/fig3.pmo, reads the program's figures and pulses,
 * simulates it with a per-cycle callback, and checks that misuse is refused, not a crash.
 * Prints `key=value` lines that tests/c_host.rs compares with the Rust API. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pmo.h"

#define CHECK(cond, ...) do { if (!(cond)) { fprintf(stderr, __VA_ARGS__); fputc('\n', stderr); return 1; } } while (0)

static int32_t count_cycles(void *user, const PmoCycle *cycle) {
    (void)cycle;
    ++*(uint64_t *)user;
    return PMO_CONTINUE;
}

/* Asks for a controlled stop at the 200th cycle. */
static int32_t hold_at_200(void *user, const PmoCycle *cycle) {
    (void)user;
    return cycle->index == 200 ? PMO_HOLD : PMO_CONTINUE;
}

int main(int argc, char **argv) {
    CHECK(argc == 2, "usage: fig3 path/to/fig3.pmo");
    printf("version=%s\n", pmo_version());
    PmoSession *s = pmo_session_new();
    CHECK(s != NULL, "no session: %s", pmo_last_error());

    PmoProgram *p = NULL;
    CHECK(pmo_compile_file(s, argv[1], &p) == PMO_STATUS_OK, "compile: %s", pmo_last_error());
    uint64_t cycles = 0;
    double duration = 0;
    uint32_t axes = 0;
    CHECK(pmo_program_cycles(p, &cycles) == PMO_STATUS_OK, "cycles");
    CHECK(pmo_program_duration(p, &duration) == PMO_STATUS_OK, "duration");
    CHECK(pmo_program_axes(p, &axes) == PMO_STATUS_OK, "axes");
    printf("cycles=%llu\nduration=%.9f\naxes=%u\n", (unsigned long long)cycles, duration, axes);

    /* Ask for the size, then fill a buffer of exactly that size. */
    size_t needed = 0;
    CHECK(pmo_program_pulses(p, NULL, 0, &needed) == PMO_STATUS_BUFFER_TOO_SMALL, "size query");
    CHECK(needed == cycles * axes, "needed %zu", needed);
    int32_t *pulses = malloc(needed * sizeof *pulses);
    CHECK(pmo_program_pulses(p, pulses, needed - 1, &needed) == PMO_STATUS_BUFFER_TOO_SMALL, "one short");
    CHECK(pmo_program_pulses(p, pulses, needed, &needed) == PMO_STATUS_OK, "pulses: %s", pmo_last_error());
    for (uint32_t a = 0; a < axes; ++a) {
        uint8_t axis = 0, joint = 0;
        CHECK(pmo_program_axis(p, a, &axis, &joint) == PMO_STATUS_OK, "axis");
        long long net = 0;
        for (uint64_t k = 0; k < cycles; ++k) net += pulses[k * axes + a];
        printf("net_axis%u=%lld\n", axis, net);
    }
    free(pulses);
    size_t runs = 0;
    CHECK(pmo_program_runs(p, NULL, NULL, 0, &runs) == PMO_STATUS_BUFFER_TOO_SMALL, "runs size");
    int32_t *run_pulses = malloc(runs * axes * sizeof *run_pulses);
    uint32_t *repeats = malloc(runs * sizeof *repeats);
    CHECK(pmo_program_runs(p, run_pulses, repeats, runs, NULL) == PMO_STATUS_OK, "runs");
    uint64_t expanded = 0;
    for (size_t i = 0; i < runs; ++i) expanded += repeats[i];
    CHECK(expanded == cycles, "runs expand to %llu", (unsigned long long)expanded);
    printf("runs=%zu\n", runs);
    free(run_pulses);
    free(repeats);

    /* Simulate, counting the callback's calls. */
    uint64_t seen = 0;
    PmoReport *r = NULL;
    CHECK(pmo_program_simulate(p, count_cycles, &seen, &r) == PMO_STATUS_OK, "simulate: %s", pmo_last_error());
    uint8_t completed = 0;
    CHECK(pmo_report_completed(r, &completed) == PMO_STATUS_OK && completed == 1, "completed");
    CHECK(strstr(pmo_report_json(r), "\"outcome\":\"completed\"") != NULL, "report json");
    printf("callback_cycles=%llu\n", (unsigned long long)seen);
    pmo_report_free(r);

    /* A callback that asks to stop: the run holds, the status says so, the report is there. */
    r = NULL;
    CHECK(pmo_program_simulate(p, hold_at_200, NULL, &r) == PMO_STATUS_FAULT, "hold status");
    CHECK(r != NULL && strstr(pmo_report_json(r), "\"outcome\":\"held\"") != NULL, "held: %s", r ? pmo_report_json(r) : "no report");
    printf("held=1\n");
    pmo_report_free(r);

    /* Misuse: nulls, invalid UTF-8, freed handles, a script error. */
    CHECK(pmo_program_cycles(NULL, &cycles) == PMO_STATUS_INVALID_HANDLE, "null handle");
    CHECK(pmo_program_cycles(p, NULL) == PMO_STATUS_INVALID_ARGUMENT, "null out");
    CHECK(strlen(pmo_last_error()) > 0, "a message");
    CHECK(pmo_compile(s, NULL, &p) == PMO_STATUS_INVALID_ARGUMENT, "null source");
    CHECK(pmo_compile(s, "goto (1 mm, 2 mm);", NULL) == PMO_STATUS_INVALID_ARGUMENT, "null out-pointer");
    CHECK(pmo_compile(s, "\xff\xfe goto;", &p) == PMO_STATUS_INVALID_ARGUMENT, "invalid UTF-8");
    CHECK(strstr(pmo_last_error(), "UTF-8") != NULL, "utf-8 message: %s", pmo_last_error());
    PmoProgram *bad = NULL;
    CHECK(pmo_compile(s, "goto (5000 mm, 0 mm);", &bad) == PMO_STATUS_SCRIPT_ERROR && bad == NULL, "script error");
    CHECK(strstr(pmo_session_diagnostics_json(s), "\"code\"") != NULL, "diagnostics: %s", pmo_session_diagnostics_json(s));
    CHECK(pmo_compile_file(s, "/nonexistent/x.pmo", &bad) == PMO_STATUS_IO, "io");
    CHECK(pmo_program_free(p) == PMO_STATUS_OK, "free");
    CHECK(pmo_program_free(p) == PMO_STATUS_INVALID_HANDLE, "double free");
    CHECK(pmo_program_cycles(p, &cycles) == PMO_STATUS_INVALID_HANDLE, "use after free");
    CHECK(pmo_program_cycles((PmoProgram *)s, &cycles) == PMO_STATUS_INVALID_HANDLE, "a session is not a program");

    /* Statements one at a time, as the REPL does. */
    CHECK(pmo_session_run(s, "let y = 300 mm;") == PMO_STATUS_OK, "run: %s", pmo_last_error());
    CHECK(pmo_session_run(s, "goto (y, 300 mm);") == PMO_STATUS_OK, "run goto: %s", pmo_last_error());
    CHECK(pmo_session_run(s, "goto (y, nope);") == PMO_STATUS_SCRIPT_ERROR, "run error");
    CHECK(pmo_session_program(s, &p) == PMO_STATUS_OK, "session program");
    CHECK(pmo_program_cycles(p, &cycles) == PMO_STATUS_OK && cycles > 0, "session cycles");
    pmo_program_free(p);
    CHECK(pmo_session_free(s) == PMO_STATUS_OK, "session free");
    printf("misuse=refused\n");
    return 0;
}
