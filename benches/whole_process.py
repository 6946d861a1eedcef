#!/usr/bin/env python3
"""Whole `quadlab run` processes timed as a user runs them: load, fly, write, exit.

    benches/whole_process.py [--rounds N] [--quadlab PATH] [--json FILE]

Flies the bench scenario (10 s at 1 kHz, CSV at 100 Hz) with `--rerun off` and with
`--rerun save`, alternating the two in every round so that a machine that speeds up or slows
down during the run shifts both alike, each into a run directory that does not exist yet (as a
user's first run: overwriting last round's files costs ext4 a truncation the user does not
pay). Prints, and with `--json` saves, each variant's median and quartiles, the real-time
factor of the median `off` process and what saving adds to it. `benches/report.sh` runs it
after criterion and puts both figures in the table of BENCHMARKS.md.

The binary is `$CARGO_TARGET_DIR/release/quadlab` (or `target/release/quadlab`) unless
`--quadlab` names one: build it first with `cargo build --release`.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

SCENARIO = "scenarios/bench_full_loop.toml"
SIMULATED_S = 10.0
VARIANTS = {
    "off": ["--rerun", "off"],
    "save": ["--rerun", "save"],
}


def quantile(sorted_values, q):
    """The `q` quantile of `sorted_values` by linear interpolation."""
    pos = q * (len(sorted_values) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (pos - lo)


def run_once(quadlab, out_dir, extra):
    shutil.rmtree(out_dir, ignore_errors=True)
    argv = [quadlab, "run", SCENARIO, "--out", out_dir, "--no-progress", *extra]
    start = time.perf_counter()
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - start
    if done.returncode not in (0, 3):
        sys.exit(f"{' '.join(argv)} exited {done.returncode}:\n{done.stderr.decode()}")
    return elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=60, help="interleaved rounds (default 60)")
    parser.add_argument("--quadlab", help="the quadlab binary (default: the release build)")
    parser.add_argument("--json", help="also write the figures to this file")
    args = parser.parse_args()

    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.chdir(repo)
    target = os.environ.get("CARGO_TARGET_DIR", "target")
    quadlab = os.path.abspath(args.quadlab or os.path.join(target, "release", "quadlab"))
    if not os.access(quadlab, os.X_OK):
        sys.exit(f"{quadlab}: no such binary; build it with `cargo build --release`")

    times = {name: [] for name in VARIANTS}
    with tempfile.TemporaryDirectory(prefix="quadlab-whole-process-") as scratch:
        for name, extra in VARIANTS.items():  # one untimed warm-up each (page cache)
            run_once(quadlab, os.path.join(scratch, name), extra)
        for _ in range(args.rounds):
            for name, extra in VARIANTS.items():
                times[name].append(run_once(quadlab, os.path.join(scratch, name), extra))

    figures = {"rounds": args.rounds, "scenario": SCENARIO, "simulated_s": SIMULATED_S}
    for name, values in times.items():
        values.sort()
        figures[name] = {
            "median_ms": statistics.median(values) * 1e3,
            "p25_ms": quantile(values, 0.25) * 1e3,
            "p75_ms": quantile(values, 0.75) * 1e3,
        }
        f = figures[name]
        print(f"{name:>5}: median {f['median_ms']:.2f} ms "
              f"(quartiles {f['p25_ms']:.2f} – {f['p75_ms']:.2f}), {args.rounds} rounds")
    off, save = figures["off"]["median_ms"], figures["save"]["median_ms"]
    figures["real_time_factor"] = SIMULATED_S * 1e3 / off
    figures["save_added"] = save / off - 1
    print(f"real-time factor {figures['real_time_factor']:.0f}×, "
          f"saving the recording adds {figures['save_added']:+.1%}")
    if args.json:
        with open(args.json, "w") as out:
            json.dump(figures, out, indent=2)


if __name__ == "__main__":
    main()
