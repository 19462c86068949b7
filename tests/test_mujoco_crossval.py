"""``auv_mujoco.crossval``: parts (a)-(d) on a short horizon, and the figures."""

from __future__ import annotations

import json
from dataclasses import replace

from auv_mujoco import crossval as cv
from auv_mujoco.params import (
    GAIN_PRESETS,
    OBSERVER_PRESETS,
    PAPER_CORRECTED_VEHICLE,
    PAPER_PRINTED_VEHICLE,
)
from auv_mujoco.scenarios import PAPER_SCENARIOS


def test_crossval_parts_and_figures(tmp_path):
    sc = replace(PAPER_SCENARIOS["paper-s2"], duration_s=10.0)
    res = cv.run_crossval(sc, PAPER_CORRECTED_VEHICLE, gains=GAIN_PRESETS["paper-text"],
                          observer=OBSERVER_PRESETS["paper-corrected"], open_loop_duration_s=10.0)
    ol = res["open_loop"]["mujoco-4dof"]
    assert ol["asserted"] and max(ol["max_abs"][k] for k in ("x", "y", "z")) < 1e-6
    assert ol["max_abs"]["psi"] < 1e-6
    assert set(ol["rms"]) == set(cv.STATE_NAMES)
    assert res["open_loop"]["mujoco-6dof"]["asserted"] is False
    assert "max_abs_roll" in res["open_loop"]["mujoco-6dof"]
    cl = res["closed_loop"]["mujoco-4dof"]
    assert cl["status"] == "ok" and cl["max_abs"]["x"] < 1e-3
    assert "mujoco-6dof" in res["closed_loop"]
    conv = res["convergence"]
    assert [c["physics_dt_s"] for c in conv] == [0.004, 0.002, 0.001]
    errs = [c["mujoco_vs_reference_pos_m"] for c in conv]
    assert errs[0] > errs[1] > errs[2]
    json.dumps(cv.summary(res))  # JSON-ready without the series
    paths = cv.write_crossval_figures(res, tmp_path)
    assert {p.name for p in paths} == {"crossval_open_loop.png", "crossval_closed_loop.png",
                                      "crossval_convergence.png"}
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_unrepresentable_vehicle_is_reported_not_raised():
    sc = PAPER_SCENARIOS["paper-s1"]
    res = cv.run_crossval(sc, PAPER_PRINTED_VEHICLE, open_loop_duration_s=1.0)
    assert set(res["unrepresentable"]) == {"mujoco-4dof", "mujoco-6dof"}
    assert res["open_loop"] == {} and res["convergence"] == []
