"""Headless rendering: exercised where off-screen GL works, skipped with the reason."""

import pytest

from activecab.mechanics.multibody.render import gl_status, write_animation, write_png
from activecab.params import default

OK, WHY = gl_status()
pytestmark = pytest.mark.skipif(not OK, reason=f"no off-screen OpenGL here: {WHY}")


def test_png_and_gif(tmp_path):
    from PIL import Image
    import numpy as np

    png = write_png(default("frame"), tmp_path / "s.png", width=160, height=120)
    img = np.asarray(Image.open(png))
    assert img.shape[:2] == (120, 160) and img.std() > 5
    gif = write_animation(default("frame"), tmp_path / "s.gif", duration=0.2, fps=10,
                          width=80, height=60)
    with Image.open(gif) as im:
        assert im.n_frames == 2
    assert not list(tmp_path.glob(".*tmp*"))
