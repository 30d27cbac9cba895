"""mjctl: a MuJoCo physics sandbox for flight-control research.

The engine room (this package) never imports ``mjctl.tasks`` or ``mjctl.controllers``; those
namespaces come from the repository's top-level ``tasks/`` and ``controllers/`` folders.
"""

import os

# Offscreen rendering is EGL (Mesa llvmpipe without a GPU); it must be chosen before MuJoCo or
# dm_control is imported, and it also keeps dm_control from probing GLFW on a headless machine.
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
