"""The detailed multibody model of the suspension on MuJoCo (thesis 3.10.2-3.10.3).

- :mod:`~activecab.mechanics.multibody.linkage`: geometry, exact rod kinematics, bushing
  rates;
- :mod:`~activecab.mechanics.multibody.model`: the MJCF and the step-wise
  :class:`~activecab.mechanics.multibody.model.DetailedModel`;
- :mod:`~activecab.mechanics.multibody.compare`: the comparison with the 3-DOF model;
- :mod:`~activecab.mechanics.multibody.render`: headless pictures and animations.

MuJoCo picks its OpenGL back end when it is first imported, and ``import mujoco`` itself
fails (AttributeError from PyOpenGL) when the back end named by ``MUJOCO_GL`` lacks its
library. So, unless the environment already names one, this package asks for EGL
(headless) when libEGL and libOpenGL/libGL are installed, and otherwise disables MuJoCo's
GL: the model runs everywhere, and only rendering reports that it cannot.
"""

import ctypes.util
import os

if "MUJOCO_GL" not in os.environ:
    _has_egl = ctypes.util.find_library("EGL") is not None and (
        ctypes.util.find_library("OpenGL") is not None
        or ctypes.util.find_library("GL") is not None)
    os.environ["MUJOCO_GL"] = "egl" if _has_egl else "disable"

from activecab.mechanics.multibody.model import DetailedModel, Numerics, mjcf  # noqa: E402

__all__ = ["DetailedModel", "Numerics", "mjcf"]
