"""The detailed multibody model of the suspension on MuJoCo (thesis 3.10.2-3.10.3).

- :mod:`~activecab.mechanics.multibody.linkage`: geometry, exact rod kinematics, bushing
  rates;
- :mod:`~activecab.mechanics.multibody.model`: the MJCF and the step-wise
  :class:`~activecab.mechanics.multibody.model.DetailedModel`;
- :mod:`~activecab.mechanics.multibody.compare`: the comparison with the 3-DOF model;
- :mod:`~activecab.mechanics.multibody.render`: headless pictures and animations.

MuJoCo picks its OpenGL back end when it is first imported; for headless rendering this
package asks for EGL unless the environment already names one (``MUJOCO_GL``).
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from activecab.mechanics.multibody.model import DetailedModel, Numerics, mjcf  # noqa: E402

__all__ = ["DetailedModel", "Numerics", "mjcf"]
