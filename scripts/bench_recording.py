"""Recording overhead: median wall time of execute(spec) against execute + record_run.

Both are measured side by side in one process (alternating, after one warm-up of each, so
JIT compilation, ``import rerun`` and Rerun's first-use start-up are not counted; the
one-off cold cost is printed separately). The recording is of the trajectory as
``write_run`` stores it, sampled at ``scenario.sample_dt_s`` (100 Hz for the paper
scenarios); the resolved configuration is computed once beforehand, since ``write_run``
computes it for ``config.json`` with or without a recording. Acceptance (issue 4): the ratio is at most 1.10.

    .venv/bin/python scripts/bench_recording.py [--scenario paper-s1] [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from auv_mujoco.experiment import execute, resolved_config
from auv_mujoco.reproduce import make_spec


def _execute_only(spec) -> float:
    start = time.perf_counter()
    execute(spec)
    return time.perf_counter() - start


def _execute_and_record(spec, path: Path, config: dict) -> tuple[float, float]:
    from auv_mujoco.recording import record_run

    start = time.perf_counter()
    result = execute(spec)
    mid = time.perf_counter()
    record_run(path, result.trajectory.sampled(spec.scenario.sample_every), config)
    end = time.perf_counter()
    return end - start, end - mid


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper-s1")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    spec = make_spec(args.scenario, "paper-corrected", "paper-text", "paper-corrected", "analytic")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "run.rrd"
        _execute_only(spec)  # JIT warm-up
        # config.json's content, which write_run computes anyway (git and package look-ups).
        config = resolved_config(spec)
        start = time.perf_counter()
        import rerun  # noqa: F401 - record_run imports it lazily; this is its one-off cost
        import_s = time.perf_counter() - start
        cold = _execute_and_record(spec, path, config)[1]
        base, with_rec, rec_only = [], [], []
        for _ in range(args.repeats):
            base.append(_execute_only(spec))
            total, rec = _execute_and_record(spec, path, config)
            with_rec.append(total)
            rec_only.append(rec)
        size_mb = path.stat().st_size / 1e6
    m_base, m_rec = statistics.median(base), statistics.median(with_rec)
    print(f"scenario {args.scenario}, {args.repeats} repeats, recording {size_mb:.1f} MB")
    print(f"execute                 median {m_base:.3f} s  (runs: {_fmt(base)})")
    print(f"execute + record_run    median {m_rec:.3f} s  (runs: {_fmt(with_rec)})")
    print(f"record_run alone        median {statistics.median(rec_only):.3f} s")
    print(f"ratio                   {m_rec / m_base:.3f}  (acceptance: <= 1.10)")
    print(f"one-off costs: import rerun {import_s:.3f} s, first record_run {cold:.3f} s")
    return 0


def _fmt(values: list[float]) -> str:
    return ", ".join(f"{v:.3f}" for v in values)


if __name__ == "__main__":
    raise SystemExit(main())
