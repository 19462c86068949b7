"""The command line: happy paths, exit codes, and one-line errors with nothing half-written."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from auv_mujoco.trajectory import ARRAY_KEYS

CLI = [sys.executable, "-m", "auv_mujoco.cli"]


def cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, *args], capture_output=True, text=True, cwd=cwd, timeout=300,
                          env={**os.environ, "MUJOCO_GL": "disable"})


def _short_scenario(tmp_path: Path, extra: str = "") -> Path:
    path = tmp_path / "short.toml"
    path.write_text(f'base = "paper-s1"\nduration_s = 2.0\n{extra}')
    return path


def test_run_writes_trajectory_config_metrics(tmp_path: Path) -> None:
    out = tmp_path / "run"
    res = cli("run", "--scenario", str(_short_scenario(tmp_path)), "--params", "paper-corrected",
              "--gains", "paper-table", "--controller", "adaptive-hsmc", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in out.iterdir()) == ["config.json", "metrics.json", "trajectory.npz"]
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["t_end"] == pytest.approx(2.0)
    assert set(metrics["dof"]) == {"x", "y", "z", "psi"}
    for key in ("final_error", "settling_time_s", "overshoot_pct", "max_abs_error"):
        assert key in metrics["dof"]["x"]
    for key in ("max_abs_tau", "tau_tv_per_s", "s_sign_flips_per_s", "w_norm_max", "w_norm_final",
                "heave_invariant_drift"):
        assert key in metrics
    config = json.loads((out / "config.json").read_text())
    assert config["gains"]["k2"] == 5.0 and config["seed"] == 0
    assert config["sources"]["gains"] == "preset:paper-table"
    assert "E-AC" in config["errata_in_force"] and config["versions"]["numpy"]
    with np.load(out / "trajectory.npz") as data:
        assert set(ARRAY_KEYS) <= set(data.files)
        assert data["t"].shape == (201,)  # 100 Hz samples of a 2-s run
        assert data["eta"].shape == (201, 4)


def test_run_with_printed_observer_reports_divergence(tmp_path: Path) -> None:
    out = tmp_path / "run"
    res = cli("run", "--scenario", "paper-s2", "--params", "paper-corrected", "--gains", "paper-text",
              "--observer", "paper-printed", "--controller", "adaptive-hsmc", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("diverged")
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "diverged" and metrics["t_end"] < 10.0
    assert "at t = " in metrics["cause"]


def _assert_one_line_error(res: subprocess.CompletedProcess[str], needle: str) -> None:
    assert res.returncode == 2, (res.stdout, res.stderr)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert "Traceback" not in res.stderr
    assert needle in lines[0], lines[0]


def _bad_file(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    ("case", "needle"),
    [
        ("unknown-scenario", "unknown scenario 'paper-s9'"),
        ("unknown-params", "unknown vehicle parameter set 'paper-fixed'"),
        ("unknown-controller", "invalid choice: 'lqr'"),
        ("unknown-plant", "unknown plant 'submarine'"),
        ("malformed-toml", "malformed TOML"),
        ("nan-mass", "mass_kg must be finite"),
        ("negative-mass", "mass_kg must be positive"),
        ("non-dividing-step", "is not an integer multiple"),
        ("unwritable-out", "cannot write output directory"),
        ("missing-option", "required: --controller"),
    ],
)
def test_bad_input_one_line_exit_2_no_outputs(tmp_path: Path, case: str, needle: str) -> None:
    out = tmp_path / "out"
    args = {"--scenario": "paper-s1", "--params": "paper-corrected", "--gains": "paper-text",
            "--controller": "adaptive-hsmc", "--out": str(out)}
    if case == "unknown-scenario":
        args["--scenario"] = "paper-s9"
    elif case == "unknown-params":
        args["--params"] = "paper-fixed"
    elif case == "unknown-controller":
        args["--controller"] = "lqr"
    elif case == "malformed-toml":
        args["--scenario"] = _bad_file(tmp_path, "s.toml", "duration_s = [\n")
    elif case == "nan-mass":
        args["--params"] = _bad_file(tmp_path, "v.toml", 'base = "paper-corrected"\nmass_kg = nan\n')
    elif case == "negative-mass":
        args["--params"] = _bad_file(tmp_path, "v.toml", 'base = "paper-corrected"\nmass_kg = -18.5\n')
    elif case == "non-dividing-step":
        args["--scenario"] = _bad_file(tmp_path, "s.toml", 'base = "paper-s1"\nphysics_dt_s = 0.0003\n')
    elif case == "unwritable-out":
        blocker = tmp_path / "file"
        blocker.write_text("x")
        out = blocker / "sub" / "out"
        args["--out"] = str(out)
    elif case == "missing-option":
        del args["--controller"]
    argv = ["run", *[x for kv in args.items() for x in kv]]
    if case == "unknown-plant":
        argv += ["--plant", "submarine"]
    before = sorted(p.name for p in tmp_path.iterdir())
    res = cli(*argv)
    _assert_one_line_error(res, needle)
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no temporary left behind


def test_refuses_to_overwrite_a_foreign_directory(tmp_path: Path) -> None:
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    res = cli("run", "--scenario", "paper-s1", "--params", "paper-corrected", "--gains", "paper-text",
              "--controller", "ideal-hsmc", "--out", str(out))
    _assert_one_line_error(res, "not empty and was not written by auv-testbed")
    assert (out / "thesis.tex").read_text() == "precious"


def test_reproduce_writes_claims_for_every_configuration(tmp_path: Path) -> None:
    out = tmp_path / "rep"
    res = cli("reproduce", "--out", str(out), "--workers", "2", "--no-artifacts",
              "--plants", "analytic", "mujoco-4dof")
    assert res.returncode == 0, res.stderr
    summary = json.loads((out / "claims.json").read_text())
    assert len(summary["runs"]) == 36
    assert summary["configurations"] == [
        f"{plant}:{vehicle}/{gains}" for plant in ("analytic", "mujoco-4dof")
        for vehicle in ("paper-printed", "paper-corrected") for gains in ("paper-text", "paper-table")]
    for row in summary["claims"]:
        assert set(row["results"]) == set(summary["configurations"])
    printed = {p["configuration"]: p["status"] for p in summary["printed_observer"]}
    assert set(printed.values()) == {"diverged", "unrepresentable"}
    assert all(v == "unrepresentable" for k, v in printed.items()
               if k.startswith("mujoco-4dof:paper-printed"))
    assert len(list((out / "runs").iterdir())) == 36
    # the matched plant gives the analytic plant's verdicts on every representable configuration
    for row in summary["claims"]:
        for vehicle_gains in ("paper-corrected/paper-text", "paper-corrected/paper-table"):
            a = row["results"][f"analytic:{vehicle_gains}"]
            b = row["results"][f"mujoco-4dof:{vehicle_gains}"]
            assert a["verdict"] == b["verdict"], row["id"]
        assert row["results"]["mujoco-4dof:paper-printed/paper-text"]["verdict"] == "not measured"
    assert "| x reaches 11 m after about 30 s |" in (out / "claims.md").read_text()
    # depth is never held: the heave invariant (PAPER_NOTES) makes every depth claim fail
    depth = [r for r in summary["claims"] if r["id"] in ("s1-z-settling", "s3-z-settling")]
    assert all(v["verdict"] in ("fails", "not measured") for r in depth for v in r["results"].values())
    assert sum(v["verdict"] == "fails" for r in depth for v in r["results"].values()) == 12


def test_audit_exit_codes_and_json(tmp_path: Path) -> None:
    printed = cli("audit", "--params", "paper-printed", "--observer", "paper-printed", "--json")
    assert printed.returncode == 1
    report = json.loads(printed.stdout)
    failed = {c["name"] for c in report["checks"] if not c["passed"]}
    assert {"inertia_positive", "mass_matrix_symmetric", "mass_matrix_positive_definite",
            "observer_ac_hurwitz"} <= failed
    # a scenario that asks for no depth change and has no disturbance: every check passes
    level = _bad_file(tmp_path, "level.toml", '[reference]\nx = 3.0\ny = 1.0\nz = 0.0\npsi = 0.2\n')
    clean = cli("audit", "--params", "paper-corrected", "--scenario", level)
    assert clean.returncode == 0, clean.stdout
    assert "14/14 checks pass" in clean.stdout


def test_crossval_reports_unrepresentable_plants_and_writes_json(tmp_path: Path) -> None:
    path = tmp_path / "xv" / "crossval.json"
    short = _bad_file(tmp_path, "s.toml", 'base = "paper-s1"\nduration_s = 2.0\n')
    res = cli("crossval", "--scenario", short, "--params", "paper-printed", "--json", str(path))
    assert res.returncode == 0, res.stderr
    data = json.loads(path.read_text())
    assert set(data["unrepresentable"]) == {"mujoco-4dof", "mujoco-6dof"}
    assert any("yaw inertia" in r for r in data["unrepresentable"]["mujoco-4dof"])
    assert (path.parent / "crossval_open_loop.png").stat().st_size > 1000


def test_pid_gains_from_a_file_change_the_run(tmp_path: Path) -> None:
    gains = _bad_file(tmp_path, "pid.toml", 'base = "baseline-pid"\nkp = [50.0, 50.0]\n')
    sc = _short_scenario(tmp_path)
    outs = {}
    for name, extra in (("default", []), ("file", ["--pid-gains", gains])):
        out = tmp_path / name
        res = cli("run", "--scenario", str(sc), "--params", "paper-corrected", "--gains", "paper-text",
                  "--controller", "pid", "--out", str(out), *extra)
        assert res.returncode == 0, res.stderr
        outs[name] = json.loads((out / "config.json").read_text())
    assert outs["default"]["pid_gains"]["kp"] == [5.0, 5.0]
    assert outs["file"]["pid_gains"]["kp"] == [50.0, 50.0]
    assert outs["file"]["sources"]["pid_gains"] == f"file:{gains}"
    bad = cli("run", "--scenario", str(sc), "--params", "paper-corrected", "--gains", "paper-text",
              "--controller", "pid", "--out", str(tmp_path / "bad"), "--pid-gains", "fast-pid")
    _assert_one_line_error(bad, "unknown PID gain set 'fast-pid'")


def test_run_via_dm_control_gives_the_same_metrics(tmp_path: Path) -> None:
    sc = _short_scenario(tmp_path)
    metrics = []
    for name, extra in (("direct", []), ("dm", ["--via-dm-control"])):
        out = tmp_path / name
        res = cli("run", "--scenario", str(sc), "--params", "paper-corrected", "--gains", "paper-text",
                  "--controller", "adaptive-hsmc", "--plant", "mujoco-4dof", "--out", str(out), *extra)
        assert res.returncode == 0, res.stderr
        metrics.append(json.loads((out / "metrics.json").read_text()))
    assert metrics[0] == metrics[1]
    bad = cli("run", "--scenario", str(sc), "--params", "paper-corrected", "--gains", "paper-text",
              "--controller", "pid", "--out", str(tmp_path / "x"), "--via-dm-control")
    _assert_one_line_error(bad, "--via-dm-control needs a MuJoCo plant")


@pytest.mark.parametrize(("record", "needle"), [("x.txt", "must end in .rrd"),
                                                 ("missing/dir/x.rrd", "no such directory")])
def test_bad_record_path_leaves_nothing(tmp_path: Path, record: str, needle: str) -> None:
    before = sorted(p.name for p in tmp_path.iterdir())
    res = cli("run", "--scenario", "paper-s1", "--params", "paper-corrected", "--gains", "paper-text",
              "--controller", "ideal-hsmc", "--out", str(tmp_path / "out"),
              "--record", str(tmp_path / record))
    _assert_one_line_error(res, needle)
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_run_record_and_figures(tmp_path: Path) -> None:
    out, rrd = tmp_path / "run", tmp_path / "run.rrd"
    res = cli("run", "--scenario", str(_short_scenario(tmp_path)), "--params", "paper-corrected",
              "--gains", "paper-text", "--controller", "adaptive-hsmc", "--out", str(out),
              "--record", str(rrd), "--figures")
    assert res.returncode == 0, res.stderr
    assert rrd.stat().st_size > 10_000 and not (out / "recording.rrd").exists()
    assert (out / "figures" / "response.png").stat().st_size > 10_000
    assert (out / "figures" / "response.svg").exists()
