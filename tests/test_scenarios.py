"""Scenarios: the paper's three and user TOML files with their errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from auv_mujoco.errors import ConfigError
from auv_mujoco.scenarios import PAPER_SCENARIOS, resolve_scenario


def test_paper_scenarios_match_section_4() -> None:
    s1, s2, s3 = (PAPER_SCENARIOS[f"paper-s{i}"] for i in (1, 2, 3))
    assert [r.offset for r in s1.reference] == [11.0, 8.0, -5.0, 0.6]
    assert not s1.disturbance.enabled
    assert [r.offset for r in s2.reference] == [8.0, 5.0, -12.0, 0.0]
    t = np.array([0.0, 37.0, 150.0])
    np.testing.assert_allclose(s3.reference[0].value(t), 3 * np.sin(0.01 * t), atol=1e-15)
    np.testing.assert_allclose(s3.reference[1].value(t), 2 * np.cos(0.01 * t), atol=1e-15)
    d = s2.disturbance_table()
    assert d[0, 0] * math.sin(d[0, 1] * 10 + d[0, 2]) == pytest.approx(20 * math.sin(0.1))
    assert d[1, 0] * math.sin(d[1, 1] * 10 + d[1, 2]) == pytest.approx(10 * math.cos(0.1))
    assert all(s.duration_s == 200.0 and s.n_control_steps == 200000 for s in (s1, s2, s3))


def test_user_scenario_file(tmp_path: Path) -> None:
    path = tmp_path / "mine.toml"
    path.write_text(
        'base = "paper-s2"\nduration_s = 20.0\nseed = 3\n'
        "[reference]\nx = 2.0\ny = { amplitude = 1.0, omega_rad_s = 0.1 }\n"
        "[disturbance]\nx = { amplitude_n = 5.0 }\n"
        "[initial]\neta = [0.0, 0.0, -1.0, 0.0]\n"
    )
    sc, src = resolve_scenario(str(path))
    assert src == f"file:{path}"
    assert sc.duration_s == 20.0 and sc.seed == 3 and sc.eta0 == (0.0, 0.0, -1.0, 0.0)
    assert sc.reference[0].offset == 2.0 and sc.reference[1].amplitude == 1.0
    assert sc.reference[2].offset == -12.0  # inherited from paper-s2
    assert sc.disturbance.x.amplitude_n == 5.0 and sc.disturbance.x.omega_rad_s == 0.01


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("duration_s = 10.0\ncontrol_dt_s = 0.001\nphysics_dt_s = 0.0007\n", "not an integer multiple"),
        ("duration_s = -1.0\n", "duration_s must be positive"),
        ("duration_s = nan\n", "duration_s must be a finite number"),
        ("[reference]\nw = 3.0\n", "unknown field 'reference.w'"),
        ("[reference]\nx = { amplitude = inf }\n", "reference.x.amplitude must be a finite number"),
        ("[initial]\neta = [0.0, 1.0]\n", "initial.eta must be a list of 4 finite numbers"),
        ("[disturbance]\nframe = 'ned'\n", "disturbance.frame must be 'body' or 'world'"),
        ("speed = 3\n", "unknown scenario field 'speed'"),
        ("seed = -4\n", "seed must be a non-negative integer"),
        ("[limits]\nposition_m = 0.0\n", "limits.position_m must be a positive"),
        ("[initial]\neta = [20.0, 0.0, 0.0, 0.0]\n[limits]\nposition_m = 10.0\n", "outside limits"),
        ("duration_s = \n", "malformed TOML"),
    ],
)
def test_bad_scenario_files(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=message) as info:
        resolve_scenario(str(path))
    assert str(path) in str(info.value)


def test_unknown_scenario_name() -> None:
    with pytest.raises(ConfigError, match="unknown scenario 'paper-s4'"):
        resolve_scenario("paper-s4")
