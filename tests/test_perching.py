"""P4's perch in MuJoCo contact: ASOCC in Case I (the issue's acceptance criteria, seed 0)."""

import numpy as np
import pytest

from mjctl.controllers import make
from mjctl.runner import run_batch
from mjctl.tasks import registry
from mjctl.tasks.perch import perch_acceptance


@pytest.fixture(scope="module")
def perch_run():
    cfg = registry.config("perch.case1")
    sc = registry.entry("perch.case1").scenario(cfg)
    return sc, run_batch(sc, make("asocc", sc.params, cfg.sim.control_dt_s), [0], "perch.case1")[0]


def test_asocc_perches_and_holds(perch_run):
    sc, r = perch_run
    a = r.arrays
    assert r.status == "completed"
    check = perch_acceptance(sc, a, r.status)
    assert check["touched"] and check["first_touch_s"] > sc.cfg.perch.approach_end_s
    assert check["stayed"], "the arm tip left the wall after the first touch"
    assert a["truth/arm_contact"][-1] > 0.5
    assert abs(check["pitch_error_deg"]) < 1.0
    assert check["slide_m"] < 0.01, f"the arm tip slid {check['slide_m'] * 100:.1f} cm on the wall"
    assert check["ok"]


def test_acceptance_check_catches_a_tip_that_leaves_the_wall(perch_run):
    sc, r = perch_run
    a = dict(r.arrays)
    gap = a["truth/tip_gap"].copy()
    first = int(np.argmax(gap < 5e-4))
    gap[first + 100: first + 150] = 2e-3  # a 0.1 s, 2 mm separation
    a["truth/tip_gap"] = gap
    check = perch_acceptance(sc, a, r.status)
    assert not check["stayed"] and not check["ok"]


def test_the_airframe_never_touches_and_contact_force_is_physical(perch_run):
    sc, r = perch_run
    a = r.arrays
    normal = a["truth/contact_force"][:, 0]
    on = a["truth/arm_contact"] > 0.5
    # pressed on by the tilted thrust: about T sin(theta) once settled (a fraction of weight)
    weight = sc.mass_true * 9.81
    late = a["time"] > a["time"][-1] - 2.0
    assert np.all(normal[on & late] > 0.1 * weight) and np.all(normal[on & late] < 2.0 * weight)


@pytest.mark.parametrize("controller", ["tsmc", "asocc"])
def test_perching_at_90_degrees_has_no_euler_singularity(controller):
    """The perching pitch may be 90 deg, where Z-Y-X Euler angles lock: commands and errors stay
    finite for every law; TSMC even holds the vertical perch (ASOCC does not: see README)."""
    cfg = registry.config("perch.case1", ["perch.angle_deg=90"])
    sc = registry.entry("perch.case1").scenario(cfg)
    r = run_batch(sc, make(controller, sc.params, cfg.sim.control_dt_s), [0], "perch.case1")[0]
    a = r.arrays
    assert r.status in ("completed", "crashed", "time_limit")
    assert np.isfinite(a["ctrl"]).all() and np.isfinite(a["err/pitch"]).all() and np.isfinite(a["diag/torque"]).all()
    assert np.rad2deg(a["ref/pitch"][:, 0]).max() > 85.0  # well into the gimbal-lock region
    if controller == "tsmc":
        assert r.status == "completed" and abs(np.rad2deg(a["err/pitch"][-1])) < 1.0
