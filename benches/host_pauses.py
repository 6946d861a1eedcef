#!/usr/bin/env python3
"""How often this machine stops running us: spins on every CPU at once for a few seconds and
counts the gaps between successive clock reads longer than 1 ms.

On a virtual machine the host can pause a vCPU for milliseconds (another guest runs), which
neither the load average nor the guest's steal time shows. A 50 ms process that meets such a
pause on its critical path is 10-20 % slower, so whole-process timings and criterion medians
are read together with this line (benches/report.sh prints it before and after its run).

    benches/host_pauses.py [SECONDS]     prints e.g. "12 pauses > 1 ms in 3 s × 2 CPUs, longest 7.7 ms"
"""
import os
import sys
import time
from multiprocessing import Pool


def spin(args):
    cpu, seconds = args
    os.sched_setaffinity(0, {cpu})
    clock = time.perf_counter_ns
    end = clock() + int(seconds * 1e9)
    last = clock()
    pauses, longest = 0, 0
    while last < end:
        now = clock()
        gap = now - last
        if gap > 1_000_000:
            pauses += 1
            longest = max(longest, gap)
        last = now
    return pauses, longest


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 3.0
    cpus = sorted(os.sched_getaffinity(0))
    with Pool(len(cpus)) as pool:
        results = pool.map(spin, [(c, seconds) for c in cpus])
    pauses = sum(p for p, _ in results)
    longest = max(l for _, l in results) / 1e6
    print(f"{pauses} pauses > 1 ms in {seconds:g} s × {len(cpus)} CPUs, longest {longest:.1f} ms")


if __name__ == "__main__":
    main()
