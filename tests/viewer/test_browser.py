# SPDX-License-Identifier: GPL-3.0-or-later
"""The viewer's pages (NAME.html, write_html_viewer) drawn by a real browser.

viewer-pages (tests/viewer_pages.cpp; DELFS_VIEWER_PAGES) writes a page per scene of
tests/viewer_scenes.h. Debian's chromium opens each headless, with WebGL in software
(SwiftShader), takes a screenshot and dumps the DOM; the test then reads:
- <html data-delfs-viewer>: "ready" once the page drew its first picture, "error" when a
  script failed (the page's window.onerror also logs "delfs-viewer error: ...");
- the browser's log (--enable-logging=stderr): no uncaught exception, no script error;
- the screenshot: not blank, the colour bar's two end colours (colour_map.h's
  thin_colour(0) and thin_colour(1), computed by viewer-pages into expect.json), and the
  model's surface in the colours its values give.

Without chromium the test is skipped, except under CI=true, where that is an error.
Run: ctest -R viewer.browser (a few seconds per page).
"""
import html
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from PIL import Image

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
PAGES = pathlib.Path(os.environ.get("DELFS_VIEWER_PAGES", SOURCE_DIR / "build" / "release" / "viewer-pages"))
WIDTH, HEIGHT = 1000, 700
PANEL = 300  # the side panel's width (viewer.css: #panel)
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def require_chromium():
    if CHROMIUM:
        return
    if os.environ.get("CI") == "true":
        pytest.fail("chromium is not installed (CI=true: it must be; run scripts/install-deps.sh)")
    pytest.skip("chromium is not installed (scripts/install-deps.sh installs it)")


class Shot:
    """One page as the browser drew it."""

    def __init__(self, page, work, hash=""):
        self.page = page
        profile = work / (page.stem + ".profile")
        self.png = work / (page.stem + ".png")
        # The page draws its first picture while it loads (viewer.js runs in the page, not
        # later), so the screenshot chromium takes once the page has loaded shows it (no
        # --virtual-time-budget, which made chromium hang now and then on a busy machine).
        # --use-angle=swiftshader: WebGL in software, no GPU needed.
        command = [CHROMIUM, "--headless", "--no-sandbox", "--no-first-run",
                   "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                   "--force-device-scale-factor=1", "--hide-scrollbars",
                   f"--user-data-dir={profile}", f"--window-size={WIDTH},{HEIGHT}",
                   f"--screenshot={self.png}", "--dump-dom",
                   "--enable-logging=stderr", "--v=0", page.as_uri() + hash]
        # A browser that hangs (seen once, with the whole suite running beside it) is
        # stopped with its child processes and tried once more; a page that fails fails
        # both times.
        for attempt in (1, 2):
            p = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True, start_new_session=True)
            try:
                out, err = p.communicate(timeout=60)
                break
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.communicate()
                shutil.rmtree(profile, ignore_errors=True)
                if attempt == 2:
                    raise
        shutil.rmtree(profile, ignore_errors=True)
        assert p.returncode == 0, f"chromium failed on {page.name}: {err[-2000:]}"
        self.dom = out
        self.console = [line for line in err.splitlines() if ":CONSOLE" in line]
        state = re.search(r'<html[^>]*\bdata-delfs-viewer="([a-z]+)"', self.dom)
        self.state = state.group(1) if state else None
        self.image = np.asarray(Image.open(self.png).convert("RGB")).astype(int)

    def errors(self):
        """The log lines that say a script failed."""
        bad = re.compile(r"Uncaught|delfs-viewer error|TypeError|ReferenceError|SyntaxError|"
                         r"THREE\.WebGL(Program|Shader)|WebGL: INVALID")
        return [line for line in self.console if bad.search(line)]

    def view(self):
        return self.image[:, : WIDTH - PANEL]

    def panel(self):
        return self.image[:, WIDTH - PANEL:]

    def text_of(self, element_id):
        m = re.search(rf'id="{element_id}"[^>]*>(.*?)</', self.dom, re.S)
        return html.unescape(m.group(1)) if m else None


def count(pixels, rgb, tolerance):
    """How many pixels are within `tolerance` of `rgb` in every channel."""
    return int(np.all(np.abs(pixels - np.array(rgb)) <= tolerance, axis=-1).sum())


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    require_chromium()
    assert PAGES.is_file(), f"{PAGES} is missing: build the target viewer-pages"
    work = tmp_path_factory.mktemp("viewer")
    subprocess.run([str(PAGES), str(work)], check=True)
    # A page whose scene is broken on purpose: the page must say so (the checks below can fail).
    cube = (work / "cube-3d.html").read_text()
    assert '"positions":"' in cube
    (work / "broken.html").write_text(cube.replace('"positions":"', '"positions":"!', 1))
    (work / "spot-2d.html").write_bytes((work / "three-squares-2d.html").read_bytes())
    names = ["three-squares-2d", "cube-3d", "cube-far-3d", "one-triangle-3d", "empty", "broken", "spot-2d"]
    # The pointer at the middle of the drawing (viewer.js: "#pointer=X,Y"); spot-2d centred
    # on spot 1 as a click in the list does ("#spot=1").
    with ThreadPoolExecutor(max_workers=2) as pool:
        done = list(pool.map(lambda n: Shot(work / f"{n}.html", work,
                                            ("#spot=1&" if n == "spot-2d" else "#") + "pointer=0.5,0.5"),
                             names))
    expect = json.loads((work / "expect.json").read_text())
    return dict(zip(names, done)), expect


@pytest.mark.parametrize("name", ["three-squares-2d", "cube-3d", "cube-far-3d", "one-triangle-3d", "empty"])
def test_page_is_ready_without_script_errors(shots, name):
    shot = shots[0][name]
    assert shot.errors() == [], "\n".join(shot.console)
    assert shot.state == "ready", "\n".join(shot.console)
    assert any("delfs-viewer: ready" in line for line in shot.console), "\n".join(shot.console)


def test_broken_page_reports_its_error(shots):
    shot = shots[0]["broken"]
    assert shot.state == "error"
    assert any("delfs-viewer error" in line for line in shot.console), "\n".join(shot.console)
    assert shot.text_of("error"), "the error is shown on the page"


def test_squares_show_their_values_on_the_log_scale(shots):
    """0.01, 0.1 and 1 on the scale from 0.01 to 1: thin_colour(0), (0.5) and (1), each a
    square of some 140 x 140 pixels, unlit; the colour bar's ends in the panel."""
    shot, expect = shots[0]["three-squares-2d"], shots[1]
    view = shot.view()
    assert count(view, [255, 255, 255], 0) < 0.9 * view.shape[0] * view.shape[1], "the drawing is blank"
    for key in ("thin", "middle", "thick"):
        assert count(view, expect[key], 3) > 10000, f"no square in the {key} colour {expect[key]}"
    # The colour bar: 24 pixels wide, thin_colour(0) at the bottom row, (1) at the top.
    for key in ("thin", "thick"):
        assert count(shot.panel(), expect[key], 3) >= 24, f"the colour bar has no {key} end"


def test_cube_is_drawn_lit_with_its_colour_bar(shots):
    shot, expect = shots[0]["cube-3d"], shots[1]
    view = shot.view()
    surface = ~np.all(view >= 250, axis=-1)
    assert surface.mean() > 0.2, "the cube covers less than a fifth of the drawing"
    # The surface shows the thin end (reddish) and the thick end (bluish).
    red = (view[..., 0] > view[..., 2] + 60) & surface
    blue = (view[..., 2] > view[..., 0] + 60) & surface
    assert red.sum() > 2000 and blue.sum() > 2000
    for key in ("thin", "thick"):
        assert count(shot.panel(), expect[key], 3) >= 24, f"the colour bar has no {key} end"
    # Strings with quotes and </script> are shown as text.
    assert shot.text_of("title") == "cube \"quoted\" </script><script>window.broken=1</script> & <!-- 'x'"
    assert "window.broken=1</script>" not in shot.dom.replace("&lt;", "<").split("<body")[0]


def test_far_cube_looks_like_the_cube(shots):
    """The cube 10^9 away from the origin is drawn as the one at the origin: the page takes
    the centre off before coordinates become float32."""
    near, far = shots[0]["cube-3d"].view(), shots[0]["cube-far-3d"].view()
    assert np.abs(near - far).mean() < 1.0


def test_triangle_without_values_is_drawn(shots):
    shot = shots[0]["one-triangle-3d"]
    assert (~np.all(shot.view() >= 250, axis=-1)).mean() > 0.05


def test_empty_scene_says_so(shots):
    shot = shots[0]["empty"]
    assert "empty" in (shot.text_of("readout") or "")


def test_value_under_the_pointer(shots):
    """The pointer at the middle of the drawing: the middle square of the 2D scene (0.1
    everywhere; the drawing is centred on the squares' box, whose centre is (1.75, 0.5));
    on the cube, a point of one of its faces 1..6 with a value between its extremes."""
    assert shots[0]["three-squares-2d"].text_of("readout") == "estimated lfs 0.1 at (1.75, 0.5)"
    text = shots[0]["cube-3d"].text_of("readout")
    m = re.fullmatch(r"estimated lfs ([0-9.e+-]+) at \(([-0-9.e+]+), ([-0-9.e+]+), ([-0-9.e+]+)\), face ([0-9]+)", text)
    assert m, text
    assert 0.02 <= float(m.group(1)) <= 2
    assert all(-1e-6 <= float(m.group(k)) <= 1 + 1e-6 for k in (2, 3, 4))
    assert 1 <= int(m.group(5)) <= 6
    # The same point of the cube 10^9 away reads 10^9 more in each coordinate, to 10^-4.
    far = re.fullmatch(m.re, shots[0]["cube-far-3d"].text_of("readout"))
    assert far, shots[0]["cube-far-3d"].text_of("readout")
    assert abs(float(far.group(1)) - float(m.group(1))) <= 1e-3 * float(m.group(1))
    for k in (2, 3, 4):
        assert abs(float(far.group(k)) - 1e9 - float(m.group(k))) < 1e-3, (text, far.group(0))
    assert far.group(5) == m.group(5)


def test_spot_in_the_list_centres_the_view(shots):
    """Spot 1 of the squares is at (0.5, 0.5), in the thin square: centred on it, the middle
    of the drawing reads the thin square's value there, and its colour fills the drawing's
    middle."""
    shot, expect = shots[0]["spot-2d"], shots[1]
    assert shot.errors() == [] and shot.state == "ready", "\n".join(shot.console)
    assert shot.text_of("readout") == "estimated lfs 0.01 at (0.5, 0.5)"
    assert "the first square, width 0.01" in shot.dom
    h, w = shot.view().shape[:2]
    middle = shot.view()[h // 2 - 40: h // 2 + 40, w // 2 - 60: w // 2 - 20]
    assert count(middle, expect["thin"], 3) == middle.shape[0] * middle.shape[1]
