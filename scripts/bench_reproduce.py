"""Wall time of the full default `auv-testbed reproduce` (three plants, all artifacts).

Runs the command as a user does, in a subprocess, --repeats times into fresh temporary
directories, and prints each wall time and the median.

    python scripts/bench_reproduce.py [--repeats 2]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    walls = []
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            cmd = [sys.executable, "-m", "auv_mujoco.cli", "reproduce", "--out", str(Path(tmp) / "rep")]
            subprocess.run(cmd, check=True, capture_output=True)
            walls.append(time.perf_counter() - t0)
            size = sum(p.stat().st_size for p in (Path(tmp) / "rep").rglob("*") if p.is_file())
    print(f"auv-testbed reproduce (54 runs, 3 plants, recordings, figures, report): median "
          f"{statistics.median(walls):.1f} s over {args.repeats} runs {[round(w, 1) for w in walls]}; "
          f"output {size / 1e6:.0f} MB")


if __name__ == "__main__":
    main()
