#!/usr/bin/env bash
# Runs every benchmark in one go and rewrites the figures table of BENCHMARKS.md from
# criterion's estimates: ratios measured side by side, plus the machine they ran on.
#
#   benches/report.sh              run the benches (≈ 11 min) and whole `quadlab run`
#                                  processes (benches/whole_process.py), then rewrite the table
#   benches/report.sh --no-run     only rewrite the table from the last run's estimates
#   BENCH_ARGS="--warm-up-time 1" benches/report.sh   extra arguments for criterion
#
# Honours CARGO_TARGET_DIR (criterion writes under $CARGO_TARGET_DIR/criterion).
set -euo pipefail
cd "$(dirname "$0")/.."

target_dir="${CARGO_TARGET_DIR:-target}"
criterion_dir="${CRITERION_HOME:-$target_dir/criterion}"
# What the run was measured on is saved beside criterion's estimates, so --no-run reports the
# machine and load of the run, not of the moment the table is rewritten.
run_info="$criterion_dir/quadlab-run.env"
if [[ "${1:-}" != "--no-run" ]]; then
    load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
    pauses_before="$(benches/host_pauses.py)"
    # shellcheck disable=SC2086
    cargo bench --bench tick --bench flight --bench campaign --bench multibody --bench fleet \
        --bench articulated -- --noplot ${BENCH_ARGS:-}
    # What a user feels: the whole process, interleaved rounds of `--rerun off` and `save`.
    cargo build --release --bin quadlab
    benches/whole_process.py --json "$criterion_dir/quadlab-whole-process.json"
    {
        echo "WHEN='$(date '+%Y-%m-%d %H:%M')'"
        echo "LOAD_BEFORE='$load_before'"
        echo "LOAD_AFTER='$(cut -d' ' -f1-3 /proc/loadavg)'"
        echo "PAUSES_BEFORE='$pauses_before'"
        echo "PAUSES_AFTER='$(benches/host_pauses.py)'"
        echo "COMMIT='$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src benches Cargo.toml || echo '+dirty')'"
        echo "RUSTC='$(rustc --version)'"
        echo "NPROC='$(nproc)'"
        echo "CPU='$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')'"
    } > "$run_info"
fi
# shellcheck disable=SC1090
source "$run_info"
# Tables from before the host-pause probe have none.
PAUSES_BEFORE="${PAUSES_BEFORE:-not measured}"
PAUSES_AFTER="${PAUSES_AFTER:-not measured}"
export WHEN LOAD_BEFORE LOAD_AFTER COMMIT RUSTC NPROC CPU PAUSES_BEFORE PAUSES_AFTER

CRITERION_DIR="$criterion_dir" python3 - <<'PY'
import json, os, re

root = os.environ["CRITERION_DIR"]
try:
    with open(os.path.join(root, "quadlab-whole-process.json")) as f:
        whole = json.load(f)
except FileNotFoundError:
    whole = None

def median_ns(group, name):
    path = os.path.join(root, group, name, "new", "estimates.json")
    with open(path) as f:
        e = json.load(f)["median"]
    return e["point_estimate"], e["confidence_interval"]["lower_bound"], e["confidence_interval"]["upper_bound"]

def fmt_time(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"

rows = [
    ("tick", "full_loop", "full closed-loop tick (recording off)"),
    ("tick", "rapier_bare_step", "rapier's bare step, same world"),
    ("tick", "rapier_bare_step_with_colliders", "rapier's bare step, body with its 7 colliders"),
    ("tick", "plant_wrench_step", "plant: set wrench + step + checks"),
    ("tick", "rk4_floor", "RK4 floor (nalgebra, 13 + 4 states)"),
    ("part", "motors_dc", "DC motors (RK4 × 4) + driver"),
    ("part", "wind_dryden", "wind: mean + Dryden"),
    ("part", "sensors", "sensors (noise, bias walk, delay)"),
    ("part", "reference", "reference (helix)"),
    ("part", "controller_fuzzy_bsmc", "reference + fuzzy BSMC update"),
    ("part", "mixer", "mixer"),
    ("part", "body_wrench", "rotor aerodynamics + drag + friction"),
    ("flight_10s", "record_off", "10 s flight, recording off"),
    ("flight_10s", "record_csv_100hz", "10 s flight, CSV at 100 Hz"),
    ("flight_10s", "record_rerun_save_100hz", "10 s flight, rerun save at 100 Hz"),
    ("campaign_200", "threads_1", "200 flights, 1 thread"),
    ("campaign_200", "threads_2", "200 flights, 2 threads"),
    ("campaign_mismatch_40", "alone", "40 standard-mismatch campaign flights, each alone, 1 thread"),
    ("campaign_mismatch_40", "side_by_side", "the same 40, eight side by side in one world, 1 thread"),
    ("payload_flight_10s", "vehicle_only_record_off", "multi-body: 10 s flight, the vehicle alone"),
    ("payload_flight_10s", "rope_payload_record_off", "multi-body: 10 s flight, 0.1 kg payload on a 1 m rope"),
    ("fleet_world_step", "payload_each_record_off/1", "fleet: one tick, 1 vehicle with its rope payload"),
    ("fleet_world_step", "payload_each_record_off/4", "fleet: one tick, 4 vehicles, each with its payload"),
    ("fleet_world_step", "payload_each_record_off/16", "fleet: one tick, 16 vehicles, each with its payload"),
    ("articulated_flight_10s", "rigid_record_off", "articulated: 10 s flight, the rigid airframe"),
    ("articulated_flight_10s", "arm_record_off", "articulated: 10 s flight, the arm vehicle (2 driven joints)"),
    ("articulated_tick", "rigid", "articulated: one tick, rigid airframe"),
    ("articulated_tick", "arm", "articulated: one tick, arm vehicle"),
    ("articulated_tick", "arm_unprojected", "articulated: one tick, arm vehicle without the momentum projection"),
]
t = {}
lines = ["| benchmark | what | median | 95 % CI |", "|---|---|---:|---|"]
for group, name, what in rows:
    try:
        m, lo, hi = median_ns(group, name)
    except FileNotFoundError:
        lines.append(f"| `{group}/{name}` | {what} | not run | |")
        continue
    t[f"{group}/{name}"] = m
    lines.append(f"| `{group}/{name}` | {what} | {fmt_time(m)} | {fmt_time(lo)} – {fmt_time(hi)} |")
if whole:
    for name, what in (("off", "--rerun off"), ("save", "--rerun save")):
        w = whole[name]
        lines.append(
            f"| whole process, `{what}` | `quadlab run {whole['scenario']} {what}`, median of "
            f"{whole['rounds']} interleaved rounds (quartiles in the CI column) | "
            f"{fmt_time(w['median_ms'] * 1e6)} | {fmt_time(w['p25_ms'] * 1e6)} – {fmt_time(w['p75_ms'] * 1e6)} |"
        )
times = "\n".join(lines)

def ratio(a, b):
    return t[a] / t[b] if a in t and b in t else float("nan")

full, bare = "tick/full_loop", "tick/rapier_bare_step"

def rtf(flight):
    return 10e9 / t[flight] if flight in t else float("nan")

def per_vehicle(n):
    return ratio(f"fleet_world_step/payload_each_record_off/{n}", "fleet_world_step/payload_each_record_off/1") / n

figures = [
    ("full closed-loop tick, µs", t.get(full, float("nan")) / 1e3, "≤ 2.0 (issue 17)", lambda v: v <= 2.0, "{:.2f}"),
    ("full tick ÷ rapier's bare step", ratio(full, bare), "≤ 1.3 (issue 8)", lambda v: v <= 1.3, "{:.2f}"),
    ("full tick ÷ rapier's bare step of the body with its colliders", ratio(full, "tick/rapier_bare_step_with_colliders"), "—", None, "{:.2f}"),
    ("full tick ÷ RK4 floor", ratio(full, "tick/rk4_floor"), "—", None, "{:.1f}"),
    ("rapier's bare step ÷ RK4 floor", ratio(bare, "tick/rk4_floor"), "—", None, "{:.1f}"),
    ("real-time factor, 10 s flight at 1 kHz, recording off", rtf("flight_10s/record_off"), "≥ 500 (issue 17)", lambda v: v >= 500, "{:.0f}"),
    ("2-thread campaign speed-up (1 thread ÷ 2 threads)", ratio("campaign_200/threads_1", "campaign_200/threads_2"), "≥ 1.9", lambda v: v >= 1.9, "{:.2f}"),
    ("campaign flights side by side ÷ alone (1 thread)", ratio("campaign_mismatch_40/side_by_side", "campaign_mismatch_40/alone"), "—", None, "{:.2f}"),
    ("CSV at 100 Hz: added wall time", ratio("flight_10s/record_csv_100hz", "flight_10s/record_off") - 1, "—", None, "{:+.1%}"),
    ("rerun save at 100 Hz: added wall time", ratio("flight_10s/record_rerun_save_100hz", "flight_10s/record_off") - 1, "≤ +30 %", lambda v: v <= 0.30, "{:+.1%}"),
    ("whole process `quadlab run` of the bench scenario (load, fly, CSV, metrics, summary), × real time", whole["real_time_factor"] if whole else float("nan"), "≥ 300 (issue 17)", lambda v: v >= 300, "{:.0f}"),
    ("whole process: rerun save at 100 Hz, added wall time", whole["save_added"] if whole else float("nan"), "≤ +30 % (issue 17)", lambda v: v <= 0.30, "{:+.1%}"),
    ("multi-body: real-time factor, vehicle + rope payload", rtf("payload_flight_10s/rope_payload_record_off"), "—", None, "{:.0f}"),
    ("multi-body: rope payload flight ÷ the vehicle alone", ratio("payload_flight_10s/rope_payload_record_off", "payload_flight_10s/vehicle_only_record_off"), "—", None, "{:.2f}"),
    ("fleet: tick per vehicle, 4 vehicles ÷ 1", per_vehicle(4), "—", None, "{:.2f}"),
    ("fleet: tick per vehicle, 16 vehicles ÷ 1", per_vehicle(16), "—", None, "{:.2f}"),
    ("articulated: real-time factor, arm vehicle", rtf("articulated_flight_10s/arm_record_off"), "—", None, "{:.0f}"),
    ("articulated: arm tick ÷ rigid tick", ratio("articulated_tick/arm", "articulated_tick/rigid"), "—", None, "{:.2f}"),
    ("articulated: momentum projection's cost (arm ÷ arm unprojected)", ratio("articulated_tick/arm", "articulated_tick/arm_unprojected") - 1, "—", None, "{:+.1%}"),
]
lines = ["| figure | measured | target | met |", "|---|---:|---|---|"]
for what, v, target, ok, f in figures:
    met = "—" if ok is None or v != v else ("yes" if ok(v) else "**no**")
    val = "n/a" if v != v else f.format(v)
    lines.append(f"| {what} | {val} | {target} | {met} |")
ratios = "\n".join(lines)

when = os.environ["WHEN"]
machine = (
    f"Measured {when} at commit `{os.environ['COMMIT']}` with {os.environ['RUSTC']}, "
    f"bench profile, on {os.environ['NPROC']} × {os.environ['CPU']}; "
    f"load average (1/5/15 min) {os.environ['LOAD_BEFORE']} before the run, "
    f"{os.environ['LOAD_AFTER']} after; host pauses (`benches/host_pauses.py`) "
    f"{os.environ['PAUSES_BEFORE']} before, {os.environ['PAUSES_AFTER']} after."
)
block = f"{machine}\n\n{ratios}\n\nThe times behind them (criterion medians):\n\n{times}\n"

path = "BENCHMARKS.md"
text = open(path).read()
begin, end = "<!-- figures:begin (benches/report.sh) -->", "<!-- figures:end -->"
text = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{block}{end}", text, flags=re.S)
open(path, "w").write(text)
print(block)
PY
