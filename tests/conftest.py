"""Shared fixtures: short perching episodes keep the suite quick."""

import os

# before any test module imports mujoco: its GL backend is chosen at its first import (mjctl
# sets the same default, but a test that imports mujoco first would otherwise get GLFW)
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

# a 3 s perching episode: staging 1 s, approach 1 s, perching 1 s (for equality tests)
SHORT = ["perch.staging_end_s=1.0", "perch.approach_end_s=2.0", "perch.duration_s=3.0",
         "perch.climb_ramp_s=0.8", "perch.approach_ramp_s=0.8"]


# a 3 s carrier approach, 2 s from the deck: the same for every carrier task
SHORT_CARRIER = ["approach.duration_s=3.0", "approach.time_to_touchdown_s=2.0"]


@pytest.fixture
def short_overrides():
    return list(SHORT)


@pytest.fixture
def short_for():
    """Short-episode overrides of any registered task: ``short_for(task) -> [--set ...]``."""
    return lambda task: list(SHORT_CARRIER if task.startswith("carrier.") else SHORT)


@pytest.fixture
def rng():
    return np.random.default_rng(1234)
