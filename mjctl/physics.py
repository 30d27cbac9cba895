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
    """Physics whose ``step(n)`` calls ``force_hook(self)`` and then one ``mj_step``, n times.

    Stepping is plain ``mj_step`` (never dm_control's legacy step1/step2 split), which is
    what ``mujoco.batch.Batch.step`` does too, so a single episode and a batch trial agree bit
    for bit given the same inputs.
    """

    force_hook: Callable[[FlightPhysics], None] | None = None

    def step(self, nstep: int = 1) -> None:
        with self.check_invalid_state():
            for _ in range(nstep):
                if self.force_hook is not None:
                    self.force_hook(self)
                mujoco.mj_step(self.model.ptr, self.data.ptr)
