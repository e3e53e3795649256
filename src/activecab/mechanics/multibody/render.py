"""Pictures of the multibody suspension: a still (PNG) and an animation (GIF), headless.

MuJoCo renders off-screen through EGL (``MUJOCO_GL=egl``, Debian packages ``libegl1``,
``libegl-mesa0``, ``libgl1-mesa-dri``, ``libgbm1``) or OSMesa (``MUJOCO_GL=osmesa``,
``libosmesa6``). :func:`gl_status` says whether this machine can; the writers raise
:class:`RuntimeError` with that reason when it cannot.
"""

from __future__ import annotations

import io
import math
from functools import lru_cache
from pathlib import Path

import mujoco
import numpy as np

from activecab.mechanics.frame import static_forces
from activecab.mechanics.multibody.model import DetailedModel, Numerics
from activecab.params.schema import ParameterSet
from activecab.outputs import write_bytes

__all__ = ["gl_status", "render_frame", "write_png", "write_animation", "ANIMATION_MOTION"]

# lower-frame motion of the animation: roll 5 deg at 1.5 Hz, pitch 3 deg at 1 Hz
ANIMATION_MOTION = {"roll": (math.radians(5.0), 1.5), "pitch": (math.radians(3.0), 1.0)}


@lru_cache(maxsize=1)
def gl_status() -> tuple[bool, str]:
    """(True, back end) when off-screen rendering works here, else (False, reason)."""
    import os

    backend = os.environ.get("MUJOCO_GL", "(default)")
    try:
        m = mujoco.MjModel.from_xml_string(
            '<mujoco><worldbody><geom type="sphere" size="0.1"/></worldbody></mujoco>')
        with mujoco.Renderer(m, 16, 16) as r:
            r.update_scene(mujoco.MjData(m))
            r.render()
    except Exception as err:  # any GL failure means: no rendering here
        return False, f"MUJOCO_GL={backend}: {type(err).__name__}: {err}"
    return True, f"MUJOCO_GL={backend}"


def _require_gl() -> None:
    ok, why = gl_status()
    if not ok:
        raise RuntimeError(f"off-screen OpenGL unavailable ({why})")


def render_frame(model: DetailedModel, renderer: mujoco.Renderer,
                 camera: str = "iso") -> np.ndarray:
    """One RGB image (H, W, 3) of the model's present state.

    Parameters
    ----------
    model : DetailedModel
        Rendered as it stands (its derived quantities are recomputed first).
    renderer : mujoco.Renderer
        Made for ``model.model``; its height and width give H and W.
    camera : str
        Name of a camera of the model: ``"iso"`` (close) or ``"wide"`` (room for a cabin).
    """
    mujoco.mj_forward(model.model, model.data)
    renderer.update_scene(model.data, camera=camera)
    return renderer.render().copy()


def _png_bytes(img: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG")
    return buf.getvalue()


def write_png(params: ParameterSet, path: str | Path, width: int = 960, height: int = 720,
              pose: tuple[float, float, float] = (0.0, math.radians(6.0), math.radians(3.0))
              ) -> Path:
    """A still of the suspension, upper frame statically rolled and pitched (rad) and
    heaved (m) by ``pose`` = (z_d, phi_d, theta_d) relative to the level lower frame.

    Parameters
    ----------
    params : ParameterSet
        With a cabin the ``"wide"`` camera is used, else ``"iso"``.
    path : str or Path
        PNG file to write (atomically); returned as a Path.
    width, height : int
        Image size (pixels).
    pose : tuple of float
        (z_d, phi_d, theta_d): relative heave (m), roll and pitch (rad); default no heave,
        6 deg of roll and 3 deg of pitch.

    Raises
    ------
    RuntimeError
        When off-screen rendering is unavailable (:func:`gl_status`).
    """
    _require_gl()
    model = DetailedModel(params)
    model.place_upper(*pose)
    with mujoco.Renderer(model.model, height, width) as r:
        img = render_frame(model, r, "wide" if params.cabin is not None else "iso")
    return write_bytes(path, _png_bytes(img))


def write_animation(params: ParameterSet, path: str | Path, duration: float = 2.0,
                    fps: int = 20, width: int = 480, height: int = 360,
                    numerics: Numerics = Numerics()) -> Path:
    """A GIF of a simulated run: the lower frame in :data:`ANIMATION_MOTION`, the
    cylinders holding the static forces (a passive, force-controlled suspension), gravity
    acting.

    Parameters
    ----------
    params : ParameterSet
    path : str or Path
        GIF file to write (atomically); returned as a Path.
    duration : float
        Simulated time (s), stepped at 1 ms.
    fps : int
        Frames per second, of simulated time and of playback: a frame is taken every
        round(1000 / ``fps``) steps of 1 ms, so at most 1000.
    width, height : int
        Frame size (pixels), from the ``"iso"`` camera.
    numerics : Numerics
        Settings of the detailed model; its time step must divide 1 ms.

    Raises
    ------
    RuntimeError
        When off-screen rendering is unavailable (:func:`gl_status`).
    """
    _require_gl()
    from PIL import Image

    model = DetailedModel(params, numerics)
    model.set_cylinder_forces(static_forces(params))
    (a_r, f_r), (a_p, f_p) = ANIMATION_MOTION["roll"], ANIMATION_MOTION["pitch"]
    w_r, w_p = 2 * math.pi * f_r, 2 * math.pi * f_p
    h = 1e-3
    per_frame = int(round(1.0 / (fps * h)))
    frames = []
    with mujoco.Renderer(model.model, height, width) as r:
        for k in range(int(round(duration / h))):
            t = k * h
            model.set_lower_frame(
                [0.0, a_r * math.sin(w_r * t), a_p * math.sin(w_p * t)],
                [0.0, a_r * w_r * math.cos(w_r * t), a_p * w_p * math.cos(w_p * t)],
                [0.0, -a_r * w_r**2 * math.sin(w_r * t), -a_p * w_p**2 * math.sin(w_p * t)])
            if k % per_frame == 0:
                frames.append(Image.fromarray(render_frame(model, r)))
            model.step(h)
    buf = io.BytesIO()
    frames[0].save(buf, format="GIF", save_all=True, append_images=frames[1:],
                   duration=int(1000 / fps), loop=0)
    return write_bytes(path, buf.getvalue())
