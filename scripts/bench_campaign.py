"""Campaign throughput on 1 and 2 workers, measured side by side.

Runs the first --runs runs of a campaign (default: the example campaign) into fresh
temporary directories, once with --workers 1 and once with --workers 2, and prints the wall
times, runs per minute and the speed-up. Each pass is repeated --repeats times (median).

    python scripts/bench_campaign.py [campaigns/paper-s2-robustness.toml] [--runs 12]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from auv_mujoco.campaign import run_campaign
from auv_mujoco.campaign_spec import load_campaign


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("campaign", nargs="?", default="campaigns/paper-s2-robustness.toml", type=Path)
    ap.add_argument("--runs", type=int, default=12, help="runs per pass (the first N of the campaign)")
    ap.add_argument("--repeats", type=int, default=1)
    args = ap.parse_args()
    spec = load_campaign(args.campaign)
    times: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(args.repeats):
        for workers in (1, 2):
            with tempfile.TemporaryDirectory() as tmp:
                t0 = time.perf_counter()
                run_campaign(spec, Path(tmp) / "out", workers=workers, progress=False, limit=args.runs)
                times[workers].append(time.perf_counter() - t0)
    for workers, ts in times.items():
        med = statistics.median(ts)
        print(f"{workers} worker(s): {med:.1f} s for {args.runs} runs = {60 * args.runs / med:.1f} runs/min "
              f"(runs: {[round(t, 1) for t in ts]})")
    print(f"speed-up 2 vs 1 workers: {statistics.median(times[1]) / statistics.median(times[2]):.2f}x")


if __name__ == "__main__":
    main()
