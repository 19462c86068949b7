"""The reproduction matrix: serial and parallel give identical results."""

from __future__ import annotations

from pathlib import Path

from auv_mujoco.reproduce import jobs, run_reproduce
from auv_mujoco.trajectory import Trajectory


def test_matrix_covers_presets_and_printed_observer() -> None:
    assert len(jobs()) == 54  # three plants by default
    all_jobs = jobs(("analytic",))
    assert len(all_jobs) == 18
    printed = [j for j in all_jobs if j.group == "printed-observer"]
    assert {j.spec.vehicle for j in printed} == {j.spec.vehicle for j in all_jobs}
    assert all(j.spec.observer.a_c == ((4.0, 2.0), (1.0, 3.0)) for j in printed)
    assert len({j.run_id for j in all_jobs}) == 18


def test_serial_and_parallel_reproduce_are_bit_identical(tmp_path: Path) -> None:
    serial = run_reproduce(tmp_path / "serial", plants=("analytic",), workers=1, progress=False,
                           artifacts=False)
    parallel = run_reproduce(tmp_path / "parallel", plants=("analytic",), workers=2, progress=False,
                             artifacts=False)
    for run_id in serial["runs"]:
        assert serial["runs"][run_id]["metrics"] == parallel["runs"][run_id]["metrics"]
        a = Trajectory.load_npz(tmp_path / "serial" / "runs" / run_id / "trajectory.npz")
        b = Trajectory.load_npz(tmp_path / "parallel" / "runs" / run_id / "trajectory.npz")
        assert a.equal(b), run_id
    assert serial["claims"] == parallel["claims"]
