#!/usr/bin/env bash
# Mutation testing of one module of the physics and control core with cargo-mutants (installed by
# tests/mutation/install.sh). Not part of CI: a module takes from many minutes to hours.
#
#   tests/mutation/run.sh MODULE [cargo-mutants options…]
#   tests/mutation/run.sh sensors
#   tests/mutation/run.sh sim --re body_wrench              # one function of a module
#   tests/mutation/run.sh sensors --list                    # what would be tried, no build
#   tests/mutation/run.sh sensors --iterate                 # only what was missed last time
#
# MODULE is one of: wind sensors metrics reference actuation plant control sim batch.
# Each module is tested by the lib's unit tests plus the few integration test binaries that
# exercise it (TESTS below); building every test binary for every mutant would cost more than the
# run. `--no-fail-fast` runs every binary, so each mutant's log names all the tests that caught it.
#
# The machine is shared, so the run is niced (one job: cargo-mutants builds in place) with a
# timeout per mutant (QUADLAB_MUTANT_TIMEOUT_S for the tests, default 300 s;
# QUADLAB_MUTANT_BUILD_TIMEOUT_S for the build, default 900 s: a loaded machine builds slowly).
# In-place mutation must not touch the tree you edit, so the tree is first copied to a scratch
# directory (QUADLAB_MUTANTS_DIR, default ${TMPDIR:-/tmp}/quadlab-mutants) whose target/ is seeded
# once from this repository's target/: dependencies stay built and only quadlab recompiles per
# mutant. Results: target/mutants/MODULE/mutants.out/ (outcomes.json, caught.txt, missed.txt,
# timeout.txt, unviable.txt and a log per mutant).
set -euo pipefail

if [ $# -lt 1 ]; then
    sed -n '2,23p' "$0" >&2
    exit 2
fi
module="$1"
shift

# Per module: the files where a wrong sign or factor is a wrong simulation (validation and serde
# specs are left to the bad-input tests), and the test binaries that exercise them.
case "$module" in
wind)
    FILES=(src/wind/constant.rs src/wind/gust.rs src/wind/sinusoid.rs src/wind/dryden.rs
        src/wind/shaping.rs src/wind/mod.rs)
    TESTS=(--lib)
    ;;
sensors)
    FILES=(src/sensors/suite.rs src/sensors/spec.rs)
    TESTS=(--lib)
    ;;
metrics)
    FILES=(src/metrics/step.rs src/metrics/tracking.rs src/metrics/chattering.rs
        src/metrics/effort.rs src/metrics/series.rs src/metrics/flight.rs)
    TESTS=(--lib)
    ;;
reference)
    FILES=(src/reference/hover.rs src/reference/step.rs src/reference/helix.rs
        src/reference/min_jerk.rs src/reference/waypoints.rs)
    TESTS=(--lib)
    ;;
actuation)
    FILES=(src/actuation/rotor.rs src/actuation/motor.rs src/actuation/allocation.rs)
    TESTS=(--lib --test motor_dynamics --test airframe_paper_model --test plant_invariants
        --test disturbance_directions)
    ;;
plant)
    FILES=(src/plant/world.rs src/plant/truth.rs src/plant/convert.rs src/plant/mid_step.rs)
    TESTS=(--lib --test plant_invariants --test plant_vs_rk4 --test ground_contact)
    ;;
control)
    FILES=(src/control/law.rs src/control/fuzzy.rs src/control/reaching.rs src/control/desired.rs
        src/control/thrust.rs src/control/model.rs src/control/pid.rs)
    TESTS=(--lib --test controllers_closed_loop --test disturbance_directions)
    ;;
sim)
    # The tick: sim/flight.rs (faults and the schedule are plumbing around it).
    # tests/fleet.rs: the fleet's tick (several vehicles, their plants and names) lives here too.
    FILES=(src/sim/flight.rs)
    # tests/multibody_physics.rs: a payload flight's world figures (observed and reported);
    # downwash, body_sensors, joint_sensors: the tick's wake, body and joint sensor paths;
    # wall_crash (with ground_contact): what touching a crash or an allowed surface does.
    TESTS=(--lib --test disturbance_directions --test numerical_faults --test ground_contact
        --test fleet --test fly_announcements --test multibody_physics --test downwash
        --test body_sensors --test joint_sensors --test wall_crash)
    ;;
batch)
    # Flights side by side in one world, and the idle constraint passes: both must leave every
    # flight bit for bit its flight alone.
    FILES=(src/sim/batch.rs src/world/solver_passes.rs)
    TESTS=(--lib --test batch_flights)
    ;;
recording)
    # What a rerun recording holds: each plotted line and 3D value, read back with rerun's own
    # Python reader and compared with the flight's CSVs; the .rrd file sink (its footer, its
    # write errors); and the recorder itself (when what it buffers goes out).
    FILES=(src/telemetry/rerun/columns.rs src/telemetry/rerun/series.rs
        src/telemetry/rerun/vehicle.rs src/telemetry/rerun/world.rs src/telemetry/rerun/trail.rs
        src/telemetry/rerun/rrd_file.rs src/telemetry/rerun.rs)
    TESTS=(--lib --test rerun_readback)
    ;;
csv)
    # The CSV writer thread: every row, in order, byte for byte; errors reported, not lost.
    FILES=(src/telemetry/csv/rows.rs)
    TESTS=(--lib)
    ;;
*)
    echo "tests/mutation/run.sh: unknown module '$module'" \
        "(wind sensors metrics reference actuation plant control sim batch recording csv)" >&2
    exit 2
    ;;
esac
# QUADLAB_MUTANT_TESTS overrides the test binaries (e.g. "--lib" for a quick run).
if [ -n "${QUADLAB_MUTANT_TESTS:-}" ]; then
    read -r -a TESTS <<<"$QUADLAB_MUTANT_TESTS"
fi
file_args=()
for f in "${FILES[@]}"; do file_args+=(--file "$f"); done
# --cargo-arg reaches the build (`cargo test --no-run`) as well as the test phase; arguments after
# `--` would reach only the tests, and the build would compile every test target of the crate.
cargo_args=()
for a in --no-fail-fast "${TESTS[@]}"; do cargo_args+=("--cargo-arg=$a"); done

# Whole-value replacements that cannot be a simulation: nalgebra has no one-argument vector or
# matrix constructors (these never compile), `from_iter([x])` of one element panics on first use,
# and `Box::leak(Default)` needs a Default the types do not have. Each would cost a build and say
# nothing.
EXCLUDE='(Vector[0-9]|Matrix[0-9]|UnitQuaternion)::(new|from|from_iter)\(|Box::leak'

repo="$(cd "$(dirname "$0")/../.." && pwd)"
scratch="${QUADLAB_MUTANTS_DIR:-${TMPDIR:-/tmp}/quadlab-mutants}"
timeout_s="${QUADLAB_MUTANT_TIMEOUT_S:-300}"
build_timeout_s="${QUADLAB_MUTANT_BUILD_TIMEOUT_S:-900}"
# QUADLAB_MUTANTS_OUT: where the results go instead (two runs of one module side by side).
out="${QUADLAB_MUTANTS_OUT:-$repo/target/mutants/$module}"

mkdir -p "$scratch" "$out"
# A fresh copy of the tracked and untracked-but-not-ignored files; target/ is kept between runs.
find "$scratch" -mindepth 1 -maxdepth 1 ! -name target -exec rm -rf {} +
(cd "$repo" && git ls-files -z --cached --others --exclude-standard |
    tar --null --ignore-failed-read -cf - -T - 2>/dev/null) | tar -xf - -C "$scratch"
listing=false
for a in "$@"; do [ "$a" = --list ] && listing=true; done
if ! $listing && [ ! -d "$scratch/target" ] && [ -d "$repo/target/debug" ]; then
    echo "seeding $scratch/target from $repo/target/debug (once)" >&2
    mkdir -p "$scratch/target"
    cp -a "$repo/target/debug" "$scratch/target/debug"
fi

cd "$scratch"
nice -n 19 cargo mutants \
    --in-place \
    --timeout "$timeout_s" \
    --build-timeout "$build_timeout_s" \
    --no-shuffle \
    --output "$out" \
    --exclude-re "$EXCLUDE" \
    "${file_args[@]}" \
    "${cargo_args[@]}" \
    "$@"
