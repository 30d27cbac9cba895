"""dm_control Physics with a force hook that runs before every single ``mj_step``.

dm_control's ``Environment.step`` calls ``physics.step(n_sub_steps)`` once per control period;
a force written in ``Task.before_step`` would then be frozen over all sub-steps.  Overriding
``step`` here is what makes aerodynamics and disturbances "every physics step".
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
from dm_control import mujoco as dm_mujoco


class FlightPhysics(dm_mujoco.Physics):
    """Physics whose ``step(n)`` runs n calls of ``mj_step``, calling ``force_hook(self)`` before
    every ``force_every``-th one (1: every physics step; the wrench is held in between).

    Stepping is plain ``mj_step`` (never dm_control's legacy step1/step2 split), which is
    what ``mujoco.batch.Batch.step`` does too, so a single episode and a batch trial agree bit
    for bit given the same inputs.
    """

    force_hook: Callable[[FlightPhysics], None] | None = None
    force_every: int = 1

    def step(self, nstep: int = 1) -> None:
        with self.check_invalid_state():
            for i in range(nstep):
                if self.force_hook is not None and i % self.force_every == 0:
                    self.force_hook(self)
                mujoco.mj_step(self.model.ptr, self.data.ptr)
