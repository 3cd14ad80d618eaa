#!/usr/bin/env bash
# cyclictest (Debian's rt-tests) against `pmo latency` on this machine, in one run: both at the
# same SCHED_FIFO priority and period, idle and under `stress-ng --cpu 2`. Prints p50, p99,
# p99.9 and max wake-up lateness of each, and pmo's p99.9 as a multiple of cyclictest's (the
# bar: within 1.5x).
#
#   runtime/scripts/latency_compare.sh [SECONDS per measurement, default 60]
#
# Env: PRIORITY (80), PERIOD_MS (15: the card runs 29 ticks = 14.844 ms, and cyclictest gets
# that interval too), PMO (the pmo binary; default: a release build of this checkout).
# Needs root (SCHED_FIFO, mlockall, apt-get). Installs rt-tests, stress-ng and python3 if missing.
set -euo pipefail

SECONDS_EACH=${1:-60}
PRIORITY=${PRIORITY:-80}
PERIOD_MS=${PERIOD_MS:-15}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PMO=${PMO:-$ROOT/target/release/pmo}

need() { command -v "$1" >/dev/null || { apt-get update -qq && apt-get install -y -qq "$2" >/dev/null; }; }
need cyclictest rt-tests
need stress-ng stress-ng
need python3 python3
if [ ! -x "$PMO" ]; then
    (cd "$ROOT" && cargo build --release -p pmo-runtime --bin pmo)
fi

# The card's real period: the nearest multiple of its 0.511875 ms tick.
INTERVAL_US=$(python3 -c "t=0.511875e-3; n=round($PERIOD_MS*1e-3/t); print(round(n*t*1e6))")
WORK=$(mktemp -d)
trap 'kill "${STRESS:-}" 2>/dev/null || true; rm -rf "$WORK"' EXIT

# cyclictest's histogram (1 µs bins, one line "bin count") → p50 p99 p99.9 max in µs.
cyclic() {
    cyclictest -m -q -t 1 -p "$PRIORITY" --policy=fifo -i "$INTERVAL_US" -D "$SECONDS_EACH" \
        -h 20000 >"$WORK/cyclic.txt"
    python3 - "$WORK/cyclic.txt" <<'PY'
import math, sys
bins, mx = [], None
for line in open(sys.argv[1]):
    if line.startswith("# Max Latencies:"):
        mx = int(line.split()[-1])
    elif line[:1].isdigit():
        b, c = line.split()[:2]
        bins.append((int(b), int(c)))
n = sum(c for _, c in bins)
def q(p):
    rank, seen = max(1, math.ceil(p * n)), 0
    for b, c in bins:
        seen += c
        if seen >= rank:
            return b
print(f"{q(0.5)} {q(0.99)} {q(0.999)} {mx} {n}")
PY
}

# pmo latency --json → p50 p99 p99.9 max in µs, cycles, missed.
pmo() {
    "$PMO" latency --dda "${PERIOD_MS}ms" --duration "$SECONDS_EACH" --rt-priority "$PRIORITY" \
        --source "$1" --json >"$WORK/pmo.json" || true
    python3 - "$WORK/pmo.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
l = r["execution"]["lateness"]; w = l["wake"]
us = lambda s: round(s * 1e6, 1)
print(f'{us(w["p50_s"])} {us(w["p99_s"])} {us(w["p999_s"])} {us(w["max_s"])} {w["count"]} {l["late_count"]} {r["verdict"]}')
PY
}

row() { printf '%-10s %-22s %9s %9s %9s %9s %8s  %s\n' "$@"; }

measure() {
    local load=$1
    read -r c50 c99 c999 cmax cn <<<"$(cyclic)"
    read -r p50 p99 p999 pmax pn pmiss pverdict <<<"$(pmo pc-clock)"
    read -r i50 i99 i999 imax in imiss iverdict <<<"$(pmo interrupt)"
    row "$load" "cyclictest" "$c50" "$c99" "$c999" "$cmax" "$cn" ""
    row "$load" "pmo latency pc-clock" "$p50" "$p99" "$p999" "$pmax" "$pn" "missed $pmiss, $pverdict"
    row "$load" "pmo latency interrupt" "$i50" "$i99" "$i999" "$imax" "$in" "missed $imiss, $iverdict"
    python3 -c "c=max($c999,1); print(f'{\"\":10} pmo p99.9 / cyclictest p99.9: pc-clock {$p999/c:.2f}x, interrupt {$i999/c:.2f}x (bar: 1.5x)')"
}

echo "machine: $(nproc) CPUs, $(uname -r); SCHED_FIFO $PRIORITY, period $INTERVAL_US us, $SECONDS_EACH s each"
row "load" "tool" "p50 us" "p99 us" "p99.9 us" "max us" "samples" ""
measure idle
stress-ng --cpu 2 --quiet &
STRESS=$!
sleep 2
measure "cpu 2"
kill "$STRESS"
wait "$STRESS" 2>/dev/null || true
