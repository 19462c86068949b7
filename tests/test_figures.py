"""Figures: the plotted data are the trajectory's, files are written, PNG and SVG."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from auv_mujoco import figures as F
from auv_mujoco import reproduce
from auv_mujoco.experiment import execute, resolved_config
from auv_mujoco.trajectory import Trajectory
from tests.conftest import make_mini_reproduce

SHORT_S = 5.0


def _short(job: reproduce.Job) -> reproduce.Job:
    sc = dataclasses.replace(job.spec.scenario, duration_s=SHORT_S)
    return dataclasses.replace(job, spec=dataclasses.replace(job.spec, scenario=sc))


@pytest.fixture(scope="module")
def run() -> tuple[Trajectory, dict, dict]:
    jobs = [j for j in reproduce.jobs() if j.run_id == "paper-s2__analytic__paper-corrected__paper-text"]
    job = _short(jobs[0])
    result = execute(job.spec)
    tr = result.trajectory.sampled(job.spec.scenario.sample_every)
    return tr, result.metrics, resolved_config(job.spec)


def _lines(fig) -> dict:
    out = {}
    for ax in fig.axes:
        for line in ax.lines:
            if line.get_gid():
                out[line.get_gid()] = line
    return out


def test_response_figure_plots_the_trajectory(run) -> None:
    tr, metrics, _ = run
    lines = _lines(F.response_figure(tr, metrics, "t"))
    for i, d in enumerate(F.DOF):
        np.testing.assert_array_equal(lines[d].get_xdata(), tr.t)
        np.testing.assert_array_equal(lines[d].get_ydata(), tr.eta[:, i])
        np.testing.assert_array_equal(lines[f"{d}_d"].get_ydata(), tr.eta_d[:, i])
    np.testing.assert_array_equal(lines["tau_X"].get_ydata(), tr.tau[:, 0])
    np.testing.assert_array_equal(lines["tau_Y"].get_ydata(), tr.tau[:, 1])
    np.testing.assert_array_equal(lines["w_norm"].get_ydata(), tr.w_norm)


def test_depth_axis_is_labelled_up(run) -> None:
    tr, metrics, _ = run
    fig = F.response_figure(tr, metrics, "t")
    z_axes = [ax for ax in fig.axes if any(line.get_gid() == "z" for line in ax.lines)]
    assert z_axes[0].get_ylabel() == "z (m, up; depth = -z)"


def test_every_axis_has_units(run) -> None:
    tr, metrics, config = run
    for name, fig in F.build_run_figures(tr, metrics, "t", config=config).items():
        for ax in fig.axes:
            assert "(" in ax.get_ylabel() and ")" in ax.get_ylabel(), (name, ax.get_ylabel())
            assert ax.get_xlabel() == "t (s)", name


def test_diagnostic_figures_plot_the_trajectory(run) -> None:
    tr, metrics, config = run
    figs = F.build_run_figures(tr, metrics, "t", config=config)
    assert set(figs) == {"disturbance", "response", "sliding", "heave", "tradeoff"}
    lines = _lines(figs["disturbance"])
    np.testing.assert_array_equal(lines["Delta_X"].get_ydata(), tr.disturbance[:, 0])
    np.testing.assert_array_equal(lines["Delta_Y"].get_ydata(), tr.disturbance[:, 1])
    lines = _lines(figs["sliding"])
    for name in ("S", "s1", "s2"):
        for j in range(2):
            np.testing.assert_array_equal(lines[f"{name}_{j + 1}"].get_ydata(),
                                          getattr(tr, name)[:, j])
    lines = _lines(figs["heave"])
    np.testing.assert_array_equal(lines["phi"].get_ydata(), tr.phi)
    np.testing.assert_allclose(lines["z_rest"].get_ydata(), tr.phi / config["vehicle"]["Z_w"])
    lines = _lines(figs["tradeoff"])
    g = config["gains"]
    ratio = g["beta"] * g["k2"] / (g["lam"] * g["k1"])
    np.testing.assert_array_equal(lines["e_x"].get_ydata(), tr.eta[:, 0] - tr.eta_d[:, 0])
    np.testing.assert_allclose(lines["pred_e_x"].get_ydata(),
                               -ratio * (tr.eta[:, 2] - tr.eta_d[:, 2]), rtol=1e-12)
    np.testing.assert_allclose(lines["pred_e_y"].get_ydata(),
                               -ratio * (tr.eta[:, 3] - tr.eta_d[:, 3]), rtol=1e-12)


def test_tradeoff_holds_on_s_equal_zero_at_rest() -> None:
    """Closed form: with lam k1 e_x + beta k2 e_z = 0 the predicted e_x equals e_x exactly."""
    gains = {"k1": 0.1, "k2": 0.05, "lam": 600.0, "beta": 2.5}
    e_z = np.linspace(-5.0, 0.0, 11)
    e_x = -(2.5 * 0.05) / (600.0 * 0.1) * e_z
    n = e_z.size
    zeros = np.zeros((n, 4))
    eta = np.column_stack([e_x, np.zeros(n), e_z, np.zeros(n)])
    tr = Trajectory(t=np.arange(n, dtype=float), eta=eta, nu=zeros, tau=zeros[:, :2],
                    eta_d=zeros, eta_d_dot=zeros, S=zeros[:, :2], s1=zeros[:, :2],
                    s2=zeros[:, :2], w_norm=np.full(n, np.nan), phi=np.zeros(n),
                    disturbance=zeros[:, :2])
    err = F.tradeoff_errors(tr, gains)
    np.testing.assert_allclose(err["pred_e_x"], err["e_x"], rtol=1e-12)
    assert F.tradeoff_ratio(gains) == pytest.approx(0.125 / 60.0)


def test_run_figures_writes_png_and_svg(tmp_path: Path, run) -> None:
    tr, metrics, config = run
    paths = F.run_figures(tmp_path / "figs", tr, metrics, "paper-s2 (5 s)", config=config)
    assert {p.name for p in paths} >= {"response.png", "response.svg", "heave.png", "tradeoff.svg"}
    for p in paths:
        data = p.read_bytes()
        assert len(data) > 1000, p
        if p.suffix == ".png":
            assert data[:8] == b"\x89PNG\r\n\x1a\n"
        else:
            assert b"<svg" in data[:2000]
    # atomic writes leave no temporary files behind
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == sorted(p.name for p in paths)


def test_figures_without_observer_or_config(run) -> None:
    tr, metrics, _ = run
    no_obs = dataclasses.replace(tr, w_norm=np.full(tr.n, np.nan))
    figs = F.build_run_figures(no_obs, None, "ideal")
    assert "tradeoff" not in figs and "w_norm" not in _lines(figs["response"])


def test_attitude_figure_when_plant_records_it(run) -> None:
    tr, metrics, _ = run
    tr6 = dataclasses.replace(tr, extra={"roll": np.sin(tr.t), "pitch": np.cos(tr.t)})
    fig = F.build_run_figures(tr6, metrics, "6dof")["attitude"]
    lines = _lines(fig)
    np.testing.assert_array_equal(lines["roll"].get_ydata(), np.sin(tr.t))
    np.testing.assert_array_equal(lines["pitch"].get_ydata(), np.cos(tr.t))


def test_label_styles_by_preset_and_plant() -> None:
    labels = ["analytic:a/x", "analytic:b/x", "mujoco:a/x", "mujoco:b/x"]
    st = F.label_styles(labels)
    assert st["analytic:a/x"]["color"] == st["mujoco:a/x"]["color"]
    assert st["analytic:a/x"]["linestyle"] != st["mujoco:a/x"]["linestyle"]
    assert st["analytic:a/x"]["color"] != st["analytic:b/x"]["color"]


def test_reproduce_figures_overlay_each_configuration(tmp_path: Path) -> None:
    summary = make_mini_reproduce(tmp_path)
    figs = F.build_reproduce_figures(summary, tmp_path / "runs")
    assert set(figs) == {"paper-s1_response", "printed_observer"}
    lines = _lines(figs["paper-s1_response"])
    for run_id, info in summary["runs"].items():
        if info["group"] != "main":
            continue
        tr = Trajectory.load_npz(tmp_path / "runs" / run_id / "trajectory.npz")
        np.testing.assert_array_equal(lines[f"{info['label']}:x"].get_ydata(), tr.eta[:, 0])
        np.testing.assert_array_equal(lines[f"{info['label']}:z"].get_ydata(), tr.eta[:, 2])
    printed = _lines(figs["printed_observer"])
    assert len([g for g in printed if g.endswith(":w_norm")]) == 2
    paths = F.reproduce_figures(tmp_path / "figures", summary, tmp_path / "runs")
    assert len(paths) == 4 and all(p.stat().st_size > 1000 for p in paths)
