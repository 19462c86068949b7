"""Campaigns: same results serial / process pool / Dask, interrupt and resume, sampling."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from auv_mujoco.campaign import read_log, run_campaign
from auv_mujoco.campaign_spec import campaign_from_mapping, load_campaign
from auv_mujoco.errors import ConfigError

SMALL = """
name = "small"
scenario = "paper-s2"
duration_s = {duration}
controllers = ["adaptive-hsmc", "pid"]
plants = ["analytic"]
draws = {draws}
seed = 7
[parameters]
X_u = {{ relative = 0.2 }}
N_r = {{ relative = 0.2, distribution = "normal" }}
[current]
vx = {{ absolute = 0.1 }}
gm_sigma_m_s = [0.02, 0.02]
gm_time_constant_s = 30.0
[grid]
"gains.sigma" = [5.0, 50.0]
[criteria]
final_xy_error_m = 1.0
peak_thrust_n = {{ max = 2000 }}
"""


def _campaign(tmp_path: Path, duration: float = 5.0, draws: int = 2) -> Path:
    path = tmp_path / "small.toml"
    path.write_text(SMALL.format(duration=duration, draws=draws))
    return path


def _by_key(out: Path) -> dict[str, dict]:
    return {r["key"]: r for r in read_log(out / "runs.jsonl")}


def test_serial_pool_and_dask_give_identical_runs(tmp_path: Path) -> None:
    spec = load_campaign(_campaign(tmp_path))
    assert len(spec.tasks()) == 2 * 2 * 2
    serial = tmp_path / "serial"
    run_campaign(spec, serial, workers=1, progress=False)
    run_campaign(spec, tmp_path / "pool", workers=2, progress=False)
    run_campaign(spec, tmp_path / "dask", workers=2, scheduler="local", progress=False)
    reference = _by_key(serial)
    assert len(reference) == 8
    for other in ("pool", "dask"):
        assert _by_key(tmp_path / other) == reference, other
    # the grid point changes sigma only; the same draw shares its inputs across controllers
    rs = sorted(reference.values(), key=lambda r: r["index"])
    assert rs[0]["inputs"]["grid.gains.sigma"] == 5.0 and rs[2]["inputs"]["grid.gains.sigma"] == 50.0
    assert rs[0]["inputs"]["vehicle.X_u"] == rs[1]["inputs"]["vehicle.X_u"]
    summary = json.loads((serial / "summary.json").read_text())
    assert summary["finished_runs"] == 8 and set(summary["groups"]) == {
        "adaptive-hsmc on analytic", "pid on analytic"}
    assert (serial / "runs.csv").read_text().count("\n") == 9
    assert (serial / "figures" / "hist_final_xy_error_m.png").stat().st_size > 1000


def test_interrupted_campaign_resumes_with_every_run_once(tmp_path: Path) -> None:
    path = _campaign(tmp_path, duration=20.0, draws=3)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "auv_mujoco.cli", "sweep", str(path), "--out", str(out), "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log = out / "runs.jsonl"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if log.exists() and log.read_text().count("\n") >= 2:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "rerun the same command to resume" in err
    kept = read_log(log)
    assert 2 <= len(kept) < 12
    # a run killed mid-write leaves a torn line: resume drops it
    with log.open("a") as fh:
        fh.write('{"key": "d0000')
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    keys = [r["key"] for r in read_log(log)]
    assert len(keys) == 12 and len(set(keys)) == 12
    assert set(keys) == {t.key for t in load_campaign(path).tasks()}


def test_resume_refuses_a_different_campaign(tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_campaign(load_campaign(_campaign(tmp_path, duration=1.0, draws=1)), out, workers=1, progress=False)
    other = load_campaign(_campaign(tmp_path, duration=2.0, draws=1))
    with pytest.raises(ConfigError, match="holds a different campaign"):
        run_campaign(other, out, workers=1, progress=False)


def _spec(extra: str, draws: int = 4000):
    import tomllib

    return campaign_from_mapping(tomllib.loads(f'draws = {draws}\nseed = 3\n{extra}'), "test")


def test_drawn_parameters_follow_their_distributions() -> None:
    spec = _spec('[parameters]\nX_u = { relative = 0.2 }\n'
                 'N_r = { absolute = 1.5, distribution = "normal" }\n')
    xu = np.array([spec.draw_inputs(d)[0]["vehicle.X_u"] for d in range(spec.draws)])
    nr = np.array([spec.draw_inputs(d)[0]["vehicle.N_r"] for d in range(spec.draws)])
    x0, n0 = spec.vehicle.X_u, spec.vehicle.N_r
    assert xu.min() >= 0.8 * x0 and xu.max() <= 1.2 * x0
    assert abs(xu.mean() / x0 - 1.0) < 0.01
    assert abs(xu.std() / (0.2 * x0 / math.sqrt(3.0)) - 1.0) < 0.05  # uniform: std = a / sqrt(3)
    assert abs(nr.mean() - n0) < 0.1
    assert abs(nr.std() / 1.5 - 1.0) < 0.05
    kurtosis = np.mean((nr - nr.mean()) ** 4) / nr.var() ** 2
    assert abs(kurtosis - 3.0) < 0.3  # normal, not uniform (1.8)


def test_gauss_markov_current_has_declared_variance_and_correlation_time() -> None:
    from auv_mujoco.scenarios import PAPER_SCENARIOS, Current

    sigma, tc = 0.1, 1.0
    sc = replace(PAPER_SCENARIOS["paper-s1"], duration_s=2000.0, control_dt_s=0.01, physics_dt_s=0.01,
                 sample_dt_s=0.01, current=Current(velocity_m_s=(0.3, -0.1), gm_sigma_m_s=(sigma, sigma),
                                                   gm_time_constant_s=tc))
    v = sc.current_samples()
    assert v.shape == (200000, 2)
    b = v - np.array([0.3, -0.1])
    assert abs(b.mean()) < 0.01
    assert abs(b.var() / sigma**2 - 1.0) < 0.1
    lag = round(tc / 0.01)
    for axis in range(2):
        x = b[:, axis]
        rho = np.mean(x[:-lag] * x[lag:]) / np.mean(x * x)
        assert abs(rho - math.exp(-1.0)) < 0.06
    # the same seed gives the same current; another seed another one
    assert np.array_equal(v, sc.current_samples())
    assert not np.array_equal(v, replace(sc, seed=1).current_samples())


def _drift(vehicle, nu0: np.ndarray, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    from auv_mujoco.plants.analytic import AnalyticPlant
    from auv_mujoco.scenarios import PAPER_SCENARIOS, Current

    sc = replace(PAPER_SCENARIOS["paper-s1"], current=Current(velocity_m_s=(0.3, 0.0)))
    plant = AnalyticPlant(vehicle, sc)
    plant.reset(np.zeros(4), nu0)
    plant.advance(0.0, np.zeros(2), round(seconds / 0.001), 0.001)
    psi = plant.eta()[3]
    u, v = plant.nu()[0], plant.nu()[1]
    return np.array([np.cos(psi) * u - np.sin(psi) * v, np.sin(psi) * u + np.cos(psi) * v]), plant.eta()


def test_vehicle_moving_with_the_water_feels_no_force() -> None:
    """nu = nu_c is an equilibrium of the relative-velocity model (Fossen 2011, Property 8.1)."""
    from auv_mujoco import params as P

    ground, eta = _drift(P.PAPER_CORRECTED_VEHICLE, np.array([0.3, 0.0, 0.0, 0.0]), 60.0)
    np.testing.assert_allclose(ground, [0.3, 0.0], atol=1e-12)
    np.testing.assert_allclose(eta, [18.0, 0.0, 0.0, 0.0], atol=1e-9)


def test_vehicle_at_rest_is_carried_by_a_constant_current() -> None:
    """Damping acts on the relative velocity: with tau = 0 the vehicle ends up moving with the water."""
    from auv_mujoco import params as P

    damped = replace(P.PAPER_CORRECTED_VEHICLE, Y_v=20.0, N_r=20.0)  # fast transient, same physics
    ground, _ = _drift(damped, np.zeros(4), 60.0)
    np.testing.assert_allclose(ground, [0.3, 0.0], atol=1e-4)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('controllers = ["lqr"]', "unknown controller 'lqr'"),
        ("[parameters]\nmass = { relative = 0.1 }", "parameters.mass is not a vehicle parameter"),
        ("[parameters]\nX_u = { relative = 0.1, absolute = 1 }", "exactly one of"),
        ('[parameters]\nX_u = { relative = 0.1, distribution = "cauchy" }', "distribution must be one of"),
        ("[criteria]\nfun = 1", "unknown criterion 'fun'"),
        ('[grid]\n"gains.k1" = [0.0]', "k1 must be positive"),
        ("draws = 0", "draws must be a positive integer"),
        ("speed = 1", "unknown campaign field 'speed'"),
    ],
)
def test_bad_campaigns(text: str, message: str) -> None:
    import tomllib

    with pytest.raises(ConfigError, match=message):
        campaign_from_mapping(tomllib.loads(text), "bad.toml")


def test_sweep_cli_bad_file_is_one_line(tmp_path: Path) -> None:
    path = tmp_path / "c.toml"
    path.write_text("draws = = 2\n")
    res = subprocess.run([sys.executable, "-m", "auv_mujoco.cli", "sweep", str(path)], capture_output=True,
                         text=True, env={**os.environ})
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1
    assert "malformed TOML" in res.stderr
