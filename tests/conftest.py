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


@pytest.fixture
def short_overrides():
    return list(SHORT)


@pytest.fixture
def rng():
    return np.random.default_rng(1234)
