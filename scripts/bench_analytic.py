"""Speed of one 200-s scenario at 1 kHz with the NN in the loop, and of the whole reproduction.

Measures, in one process: the compiled closed loop (median of --repeats runs, after one
warm-up that loads the numba cache), the straightforward numpy implementation
(auv_mujoco.naive) over --naive-seconds of simulated time, scaled to the scenario's duration
(its cost per step is constant), and `auv-testbed reproduce --plants analytic --no-artifacts`
end to end (median of --reproduce-repeats runs, in a subprocess, as a user runs it). The full
default reproduction (three plants, all artifacts) is timed by scripts/bench_reproduce.py.

    python scripts/bench_analytic.py [--scenario paper-s1] [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from auv_mujoco import naive
from auv_mujoco.reproduce import make_spec
from auv_mujoco.runner import run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="paper-s1")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--naive-seconds", type=float, default=20.0,
                    help="simulated seconds for the numpy baseline (scaled to the full run)")
    ap.add_argument("--reproduce-repeats", type=int, default=3)
    args = ap.parse_args()

    spec = make_spec(args.scenario, "paper-corrected", "paper-text", "paper-corrected", "analytic")
    run(spec)  # warm-up: loads (or compiles) the numba cache
    fast = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        run(spec)
        fast.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    naive.simulate(spec.vehicle, spec.gains, spec.observer, spec.scenario, args.naive_seconds)
    naive_full = (time.perf_counter() - t0) * spec.scenario.duration_s / args.naive_seconds
    fast_median = statistics.median(fast)
    print(f"compiled loop, {spec.scenario.duration_s:.0f}-s {args.scenario} at 1 kHz with the NN: "
          f"median {fast_median:.3f} s over {args.repeats} runs (min {min(fast):.3f}, max {max(fast):.3f})")
    print(f"straightforward numpy: {naive_full:.1f} s for the same run "
          f"(measured over {args.naive_seconds:.0f} s of simulated time)")
    print(f"speed-up: {naive_full / fast_median:.0f}x")

    walls = []
    for _ in range(args.reproduce_repeats):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "auv_mujoco.cli", "reproduce", "--out",
                            str(Path(tmp) / "rep"), "--plants", "analytic", "--no-artifacts"],
                           check=True, capture_output=True)
            walls.append(time.perf_counter() - t0)
    print("auv-testbed reproduce --plants analytic --no-artifacts (18 runs, all cores): "
          f"median {statistics.median(walls):.1f} s "
          f"over {args.reproduce_repeats} runs {[round(w, 1) for w in walls]}")


if __name__ == "__main__":
    main()
