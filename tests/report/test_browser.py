"""Every report opened in a real headless browser (Chromium from the Debian packages).

``make test`` installs Chromium where root and apt-get are available (``make
browser-deps``); elsewhere these tests are skipped, saying why. Per report: the page loads
with no script or resource error, asks for nothing outside itself, every image decodes,
and a screenshot has the window's size and is not blank.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

BROWSER = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome")
                if shutil.which(b)), None)
pytestmark = pytest.mark.skipif(
    BROWSER is None, reason="no Chromium on PATH: `make browser-deps` installs Debian's "
                            "chromium where root and apt-get are available")

WINDOW = (1280, 1600)
# run in the page once it has loaded: the errors seen and each image's decoded size
_PROBE = """<script>
window.__errors = [];
window.addEventListener('error', function (e) {
  var t = e.target || {};
  window.__errors.push(t.tagName ? ('resource ' + t.tagName + ' ' + (t.src || t.href))
                                 : ('script ' + e.message));
}, true);
window.addEventListener('load', function () {
  var images = Array.prototype.map.call(document.images, function (im) {
    return [im.complete, im.naturalWidth, im.naturalHeight];
  });
  var out = document.createElement('pre');
  out.id = '__probe';
  out.textContent = JSON.stringify({errors: window.__errors, images: images});
  document.body.appendChild(out);
});
</script>"""


def _chromium(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([BROWSER, "--headless=new", "--no-sandbox", "--disable-gpu",
                           "--no-first-run", "--disable-extensions", "--hide-scrollbars",
                           # any request for another host fails (and shows as an error)
                           "--host-resolver-rules=MAP * ~NOTFOUND",
                           "--enable-logging=stderr", "--v=0", *args],
                          capture_output=True, text=True, timeout=120)


def _check(report: Path, tmp_path: Path) -> None:
    text = report.read_text(encoding="utf-8")
    # nothing outside the file: every src and href is embedded data or a fragment
    for ref in re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)["']""", text):
        assert ref.startswith(("data:", "#")), ref
    assert "@import" not in text and "url(http" not in text
    probed = tmp_path / f"probed_{report.name}"
    probed.write_text(text.replace("<head>", "<head>" + _PROBE, 1), encoding="utf-8")
    proc = _chromium("--virtual-time-budget=10000", "--dump-dom", probed.as_uri())
    assert proc.returncode == 0, proc.stderr[-2000:]
    found = re.search(r'<pre id="__probe">(.*?)</pre>', proc.stdout, re.S)
    assert found, proc.stderr[-2000:]
    probe = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    assert probe["errors"] == []
    assert probe["images"] and all(ok and w > 100 and h > 100 for ok, w, h in probe["images"])
    console = [line for line in proc.stderr.splitlines()
               if "CONSOLE" in line and ("ERROR" in line or "error" in line.lower())]
    assert not console, console
    shot = tmp_path / f"{report.stem}.png"
    proc = _chromium(f"--window-size={WINDOW[0]},{WINDOW[1]}", f"--screenshot={shot}",
                     report.as_uri())
    assert proc.returncode == 0 and shot.is_file(), proc.stderr[-2000:]
    import matplotlib.image as mpimg

    pixels = mpimg.imread(shot)
    assert pixels.shape[:2] == (WINDOW[1], WINDOW[0])
    assert float(np.std(pixels[..., :3])) > 0.02  # not a blank page


def test_simulation_report_in_a_browser(tmp_path):
    from activecab.cli import main

    out = tmp_path / "sim"
    assert main(["simulate", "--duration", "3", "--out", str(out)]) == 0
    _check(out / "report.html", tmp_path)


def test_sweep_report_in_a_browser(tmp_path):
    from sweep.sweep_rows import rows, spec

    from activecab.sweep.report import write_sweep_report
    _check(write_sweep_report(tmp_path / "sweep.html", spec(), rows()), tmp_path)


def test_comparison_report_in_a_browser(tmp_path):
    from activecab.cli import main

    out = tmp_path / "cmp"
    assert main(["compare-controllers", "--laws", "thesis", "--duration", "2",
                 "--out", str(out)]) == 0
    _check(out / "report.html", tmp_path)
