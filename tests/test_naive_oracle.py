"""The compiled loop agrees with a straightforward numpy implementation of the same equations."""

from __future__ import annotations

import numpy as np
import pytest

from auv_mujoco import naive, runner
from tests.conftest import make_spec, short


@pytest.mark.parametrize("scenario", ["paper-s2", "paper-s3"])
def test_compiled_loop_matches_naive_numpy(scenario: str) -> None:
    spec = make_spec(short(scenario, 1.0))
    fast = runner.run(spec)
    slow = naive.simulate(spec.vehicle, spec.gains, spec.observer, spec.scenario)
    assert fast.eta.shape == slow.shape
    assert np.max(np.abs(fast.eta - slow)) < 1e-9
    assert np.max(np.abs(fast.eta[-1, :2])) > 1e-3  # the vehicle moved
