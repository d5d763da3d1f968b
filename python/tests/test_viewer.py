"""The interactive viewer (``cfree.plot.view``, the page ``cfree plan --html`` writes): the
page and its data from Python, then the page in a real browser — headless Chromium driven by
Selenium, WebGL on SwiftShader — drawing the obstacles and moving the robot with the slider.

The browser tests skip, saying why, where Chromium, its driver or Selenium is missing
(``scripts/test.sh`` installs them where it can: apt-get for chromium and chromium-driver,
pip for selenium)."""

from __future__ import annotations

import base64
import io
import json
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

import cfree
import cfree.plot

SCENES = Path(__file__).resolve().parents[2] / "scenes"
BACKGROUND = np.array([244, 245, 247])


def page_data(html: str) -> dict:
    m = re.search(r'<script type="application/json" id="cfree-data">(.*?)</script>', html, re.S)
    assert m, "the page embeds its data"
    return json.loads(m.group(1))


def f32(s: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(s), dtype="<f4")


@pytest.fixture(scope="module")
def maze():
    scene = cfree.Scene.load(SCENES / "maze.toml")
    return scene, cfree.plan(scene, planner="rrtconnect", seed=1, time_limit=10)


def test_view_is_the_page_with_the_plan_in_it(maze, tmp_path):
    scene, r = maze
    assert r.solved
    v = cfree.plot.view(scene, r)
    assert v.html.startswith("<!DOCTYPE html>") and "CFREE_THREE" in v.html
    assert "<script src" not in v.html and "<link" not in v.html, "self-contained"
    d = page_data(v.html)
    assert d["format"] == "cfree-view" and d["solved"] and d["planar"]
    assert d["waypoints"] == len(r.path)
    assert d["tree"]["vertices"] == len(r.planner_data["vertices"])
    assert d["tree"]["edges"] == len(r.planner_data["edges"])
    assert len(d["obstacles"]) == 12
    poses = f32(d["bodies"][0]["poses"]).reshape(-1, 7)
    assert len(poses) == d["frames"] >= len(r.path)
    np.testing.assert_allclose(poses[0, :2], r.path[0][:2], atol=1e-6)
    np.testing.assert_allclose(poses[-1, :2], r.path[-1][:2], atol=1e-6)
    # Inline in Jupyter: a sandboxed iframe holding the escaped page.
    inline = v._repr_html_()
    assert inline.startswith("<iframe srcdoc=") and 'sandbox="allow-scripts"' in inline
    assert "<script" not in inline, "the page is escaped into the attribute"
    out = v.save(tmp_path / "maze.html")
    assert out.read_text(encoding="utf-8") == v.html
    assert "caption text" in cfree.plot.view(scene, r, caption="caption text").html


def test_view_names_a_result_that_does_not_fit_the_scene(maze):
    _, r = maze
    other = cfree.Scene.load(SCENES / "rigid_3d.toml")
    with pytest.raises(ValueError, match="view state"):
        cfree.plot.view(other, r)


# ───────────────────────────── in a browser ─────────────────────────────

FLAGS = ["--headless=new", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--no-sandbox", "--disable-dev-shm-usage", "--window-size=900,700"]


def _browser_or_reason():
    try:
        from selenium import webdriver  # noqa: F401
    except ImportError:
        return None, "selenium is not installed (pip install selenium)"
    chrome = next((p for p in map(shutil.which, ["chromium", "chromium-browser", "google-chrome"]) if p), None)
    driver = shutil.which("chromedriver") or ("/usr/bin/chromedriver" if Path("/usr/bin/chromedriver").exists() else None)
    if chrome is None or driver is None:
        return None, "no headless browser here (apt-get install chromium chromium-driver)"
    return (chrome, driver), None


@pytest.fixture(scope="module")
def browser():
    found, why = _browser_or_reason()
    if found is None:
        pytest.skip(why)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    chrome, driver = found
    opts = webdriver.ChromeOptions()
    opts.binary_location = chrome
    for f in FLAGS:
        opts.add_argument(f)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        d = webdriver.Chrome(service=Service(driver), options=opts)
    except Exception as e:  # pragma: no cover - depends on the machine
        pytest.skip(f"chromium did not start: {str(e).splitlines()[0]}")
    d.set_script_timeout(20)
    yield d
    d.quit()


def _wait(d, script: str, timeout: float = 20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        v = d.execute_script(script)
        if v:
            return v
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for: {script}")


def _canvas(d) -> np.ndarray:
    """The canvas's pixels (RGB), as WebGL drew them (the page keeps its drawing buffer)."""
    from PIL import Image

    url = d.execute_script("return document.getElementById('cfree-canvas').toDataURL('image/png')")
    img = Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB")
    return np.asarray(img).astype(int)


def _open(d, html_path: Path) -> None:
    d.get(html_path.as_uri())
    _wait(d, "return window.cfreeViewer && window.cfreeViewer.ready")


def _errors(d) -> list:
    logs = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
    return logs + d.execute_script("return window.cfreeViewer ? window.cfreeViewer.errors : ['no viewer']")


def _near(img: np.ndarray, xy, r: int = 2) -> np.ndarray:
    x, y = int(round(xy[0])), int(round(xy[1]))
    return img[max(y - r, 0):y + r + 1, max(x - r, 0):x + r + 1].reshape(-1, 3)


def _obstacle_pixels_drawn(d, img: np.ndarray) -> int:
    """How many box obstacles' top-face centres inside the canvas are drawn in a colour other
    than the background; asserts each one is."""
    h, w, _ = img.shape
    checked = 0
    for o in d.execute_script("return JSON.parse(document.getElementById('cfree-data').textContent).obstacles"):
        if o["shape"]["type"] != "box":
            continue
        p = o["pose"]
        top = [p[0], p[1], p[2] + o["shape"]["half_extents"][2]]
        x, y = d.execute_script("return window.cfreeViewer.toScreen(arguments[0])", top)
        if not (3 <= x < w - 3 and 3 <= y < h - 3):
            continue
        px = _near(img, (x, y), 1)
        assert np.abs(px - BACKGROUND).sum(axis=1).min() > 30, f"obstacle at {top} not drawn at ({x:.0f}, {y:.0f})"
        checked += 1
    return checked


def _slide_to_end(d) -> None:
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    before = d.execute_script("return window.cfreeViewer.renders")
    d.find_element(By.ID, "cfree-slider").send_keys(Keys.END)
    _wait(d, f"return window.cfreeViewer.renders > {before}")


def test_the_page_draws_the_maze_and_the_slider_moves_the_robot(browser, maze, tmp_path):
    scene, r = maze
    page = cfree.plot.view(scene, r).save(tmp_path / "maze.html")
    _open(browser, page)
    assert _errors(browser) == []
    img0 = _canvas(browser)
    assert (np.abs(img0 - BACKGROUND).sum(axis=2) > 30).mean() > 0.05, "the scene is drawn"
    assert _obstacle_pixels_drawn(browser, img0) >= 6
    frames = browser.execute_script("return window.cfreeViewer.frames")
    p0 = browser.execute_script("return window.cfreeViewer.bodyPosition(0)")
    s0 = browser.execute_script("return window.cfreeViewer.toScreen(arguments[0])", p0)
    np.testing.assert_allclose(p0[:2], r.path[0][:2], atol=1e-6)
    _slide_to_end(browser)
    assert browser.execute_script("return window.cfreeViewer.frame") == frames - 1
    p1 = browser.execute_script("return window.cfreeViewer.bodyPosition(0)")
    np.testing.assert_allclose(p1[:2], r.path[-1][:2], atol=1e-6)
    s1 = browser.execute_script("return window.cfreeViewer.toScreen(arguments[0])", p1)
    assert np.hypot(s1[0] - s0[0], s1[1] - s0[1]) > 50, (s0, s1)
    img1 = _canvas(browser)
    # The robot (orange) is drawn where it now is, and the pixels where it was changed.
    rob = _near(img1, s1, 1)
    assert ((rob[:, 0] - rob[:, 2]) > 60).any(), f"no robot colour at {s1}: {rob}"
    assert np.abs(_near(img1, s0, 2) - _near(img0, s0, 2)).sum() > 100, "the robot left its start"
    assert np.abs(_near(img1, s1, 2) - _near(img0, s1, 2)).sum() > 100, "the robot reached the goal"
    # Play from the end starts over and runs the frames forward; a second click pauses.
    from selenium.webdriver.common.by import By

    play = browser.find_element(By.ID, "cfree-play")
    play.click()
    _wait(browser, "return window.cfreeViewer.frame > 0 && window.cfreeViewer.frame < window.cfreeViewer.frames - 1")
    assert play.text == "Pause"
    play.click()
    assert play.text == "Play"
    assert _errors(browser) == []


def test_a_3d_mesh_scene_draws_and_animates(browser, tmp_path):
    scene = cfree.Scene.load(SCENES / "mesh_ring.toml")
    r = cfree.plan(scene, seed=1, time_limit=10)
    assert r.solved
    page = cfree.plot.view(scene, r).save(tmp_path / "ring.html")
    _open(browser, page)
    assert _errors(browser) == []
    img0 = _canvas(browser)
    assert (np.abs(img0 - BACKGROUND).sum(axis=2) > 30).mean() > 0.05
    assert _obstacle_pixels_drawn(browser, img0) >= 1
    p0 = browser.execute_script("return window.cfreeViewer.bodyPosition(0)")
    _slide_to_end(browser)
    p1 = browser.execute_script("return window.cfreeViewer.bodyPosition(0)")
    assert np.linalg.norm(np.subtract(p1, p0)) > 0.5
    np.testing.assert_allclose(p1, r.path[-1][:3], atol=1e-5)
    img1 = _canvas(browser)
    assert (np.abs(img1 - img0).sum(axis=2) > 30).sum() > 200, "the robot's move changed the picture"
    # The mouse orbits (drag) and zooms (wheel): the camera moves, the picture changes.
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    canvas = browser.find_element(By.ID, "cfree-canvas")
    n = browser.execute_script("return window.cfreeViewer.renders")
    ActionChains(browser).move_to_element(canvas).click_and_hold().move_by_offset(120, 40).release().perform()
    _wait(browser, f"return window.cfreeViewer.renders > {n}")
    img2 = _canvas(browser)
    assert (np.abs(img2 - img1).sum(axis=2) > 30).sum() > 1000, "the drag orbits the camera"
    n = browser.execute_script("return window.cfreeViewer.renders")
    ActionChains(browser).scroll_to_element(canvas).scroll_by_amount(0, -400).perform()
    _wait(browser, f"return window.cfreeViewer.renders > {n}")
    img3 = _canvas(browser)
    assert (np.abs(img3 - img2).sum(axis=2) > 30).sum() > 1000, "the wheel zooms"
    assert _errors(browser) == []


def test_the_inline_frame_runs_the_page(browser, maze, tmp_path):
    # What Jupyter shows: _repr_html_ in a notebook's output, here in a bare page.
    from selenium.webdriver.common.by import By

    scene, r = maze
    host = tmp_path / "notebook.html"
    host.write_text("<!DOCTYPE html><html><body><div>output</div>"
                    + cfree.plot.view(scene, r, height=400)._repr_html_() + "</body></html>", encoding="utf-8")
    browser.get(host.as_uri())
    browser.switch_to.frame(browser.find_element(By.TAG_NAME, "iframe"))
    try:
        _wait(browser, "return window.cfreeViewer && window.cfreeViewer.ready")
        assert _errors(browser) == []
        assert (np.abs(_canvas(browser) - BACKGROUND).sum(axis=2) > 30).mean() > 0.05
    finally:
        browser.switch_to.default_content()
