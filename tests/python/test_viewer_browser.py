"""The replay page in a real browser (headless Chromium, tests/python/browser.py): it loads from disk without an
error, draws the robot where the simulator put it, shows the record's decisions, answers the keys, and its pixels
show walls and robot.

Without Chromium these tests are skipped with a line naming the package; under ``make test``
(EVITE_REQUIRE_BROWSER=1, after the Makefile has installed it) a missing browser fails them.
"""

import io
import os
import time

import numpy as np
import pytest

import browser
from evite import _core, arenas
from evite.experiment.replay import build_controller, sources_of
from evite.viewer.page import MODES

#: the step the tests look at besides the first (the small reproduction's epochs have 200 steps)
N = 137
#: the small reproduction's last epoch, which its page shows
EPOCH = 2
#: the EvITE panel of the page (Curiosity, IM, EvITE)
EVITE = 2


@pytest.fixture(scope="module")
def driver():
    why = browser.missing()
    if why:
        if os.environ.get("EVITE_REQUIRE_BROWSER") == "1":
            pytest.fail(f"{why}; EVITE_REQUIRE_BROWSER=1 (set by make test) requires the browser")
        pytest.skip(why)
    d = browser.start()
    yield d
    d.quit()


@pytest.fixture(scope="module")
def page(small_reproduction):
    return small_reproduction / "replay-easy.html"


@pytest.fixture(scope="module")
def simulated(small_reproduction):
    """The EvITE run of the page rerun whole with every step recorded, apart from the page: the oracle."""
    s = sources_of(small_reproduction, methods=["evite"])[0]
    arena = arenas.load(s.arena)
    r = _core.simulate(arena, build_controller(s), epochs=EPOCH + 1, steps=s.steps, seed=s.seed, record=True, **s.world)
    return {"arena": arena, "poses": r["poses"][EPOCH], "decisions": r["decision_steps"][EPOCH],
            "p1": r["p1"][EPOCH], "p2": r["p2"][EPOCH], "collisions": r["collisions"][EPOCH]}


def _opened(driver, page) -> None:
    state = browser.open_page(driver, page)
    assert state == {"ready": True, "error": None}


def _frame(driver, t: int) -> None:
    driver.execute_script("window.eviteReplay.setFrame(arguments[0])", t)


def _view(driver, k: int) -> dict:
    return driver.execute_script("""
        const p = window.eviteReplay.panels[arguments[0]];
        return {scale: p.view.scale, x0: p.view.x0, y0: p.view.y0, ox: p.view.ox, oy: p.view.oy,
                height: p.canvas.clientHeight, width: p.canvas.clientWidth, drawn: p.drawn};""", k)


def _pixel(v: dict, x: float, y: float) -> tuple:
    """Where a point of the arena (m) falls on the canvas (CSS px), by the page's view: the arena's y goes up."""
    return v["ox"] + (x - v["x0"]) * v["scale"], v["height"] - v["oy"] - (y - v["y0"]) * v["scale"]


def _field(driver, k: int, name: str) -> str:
    return driver.execute_script(
        "return document.querySelector(`[data-panel=\"${arguments[0]}\"] [data-field=\"${arguments[1]}\"]`).textContent",
        k, name)


def test_the_page_loads_from_a_file_with_no_console_error_and_fetches_nothing(driver, page):
    driver.get_log("browser")  # what came before this page
    _opened(driver, page)
    _frame(driver, N)
    errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert errors == []
    assert driver.execute_script("return performance.getEntriesByType('resource').length") == 0
    assert driver.execute_script("return window.eviteReplay.panels.length") == 3


def test_the_robot_is_drawn_at_the_simulators_pose_at_step_0_and_step_n(driver, page, simulated):
    _opened(driver, page)
    a = simulated["arena"]
    x0, y0, x1, y1 = a.bounds
    for t, (x, y) in ((0, (a.start.x, a.start.y)), (N, simulated["poses"][N - 1, :2])):
        _frame(driver, t)
        for k in range(3) if t == 0 else (EVITE,):
            v = _view(driver, k)
            # the view holds the whole arena inside the canvas
            for px, py in (_pixel(v, x0, y0), _pixel(v, x1, y1)):
                assert 0 <= px <= v["width"] and 0 <= py <= v["height"]
            ex, ey = _pixel(v, x, y)
            assert abs(v["drawn"]["x"] - ex) < 1 and abs(v["drawn"]["y"] - ey) < 1, (t, k, v["drawn"], ex, ey)
    assert simulated["poses"][N - 1, :2].tolist() != [a.start.x, a.start.y]


def test_the_panel_shows_the_records_mode_and_action_at_step_n(driver, page, simulated):
    _opened(driver, page)
    _frame(driver, N)
    mode, state, action = simulated["decisions"][N]
    assert _field(driver, EVITE, "mode") == MODES[mode]
    assert _field(driver, EVITE, "action") == str(action)
    assert _field(driver, EVITE, "state") == str(state)
    assert _field(driver, EVITE, "step") == str(N)
    # the last frame is the epoch's end, with its counts
    _frame(driver, 10**6)
    assert _field(driver, EVITE, "counts") == (f"p1 {simulated['p1']}, p2 {simulated['p2']}, "
                                               f"collisions {simulated['collisions']}")


def test_the_arrow_keys_step_exactly_once_and_space_plays_and_pauses(driver, page):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    _opened(driver, page)
    _frame(driver, N)
    ActionChains(driver).send_keys(Keys.ARROW_RIGHT).perform()
    assert driver.execute_script("return window.eviteReplay.frame") == N + 1
    assert _field(driver, 0, "step") == str(N + 1) and _field(driver, EVITE, "step") == str(N + 1)
    ActionChains(driver).send_keys(Keys.ARROW_LEFT).send_keys(Keys.ARROW_LEFT).perform()
    assert driver.execute_script("return window.eviteReplay.frame") == N - 1
    # from the first frame at 1x the epoch plays for seconds: the second press finds it playing however slow the
    # browser is (at 10x from step N - 1 it could reach the end and stop between the presses)
    _frame(driver, 0)
    driver.execute_script("window.eviteReplay.speed = 1")
    ActionChains(driver).send_keys(Keys.SPACE).perform()
    assert driver.execute_script("return window.eviteReplay.playing") is True
    ActionChains(driver).send_keys(Keys.SPACE).perform()
    assert driver.execute_script("return window.eviteReplay.playing") is False


def test_playing_at_50x_runs_to_the_epochs_end_and_stops(driver, page):
    from selenium.webdriver.support.ui import Select

    _opened(driver, page)
    Select(driver.find_element("id", "speed")).select_by_value("50")
    _frame(driver, 150)
    driver.find_element("id", "play").click()
    deadline = time.monotonic() + 10
    while driver.execute_script("return window.eviteReplay.playing") and time.monotonic() < deadline:
        time.sleep(0.05)
    assert driver.execute_script("return [window.eviteReplay.frame, window.eviteReplay.playing]") == [200, False]
    assert driver.find_element("id", "scrub").get_attribute("value") == "200"


def test_a_screenshot_shows_the_walls_and_the_robot_where_the_page_drew_them(driver, page, simulated, tmp_path):
    from PIL import Image

    _opened(driver, page)
    _frame(driver, N)
    v = _view(driver, EVITE)
    left, top = driver.execute_script(
        "const r = window.eviteReplay.panels[arguments[0]].canvas.getBoundingClientRect(); return [r.left, r.top]", EVITE)
    png = driver.get_screenshot_as_png()
    (tmp_path / "replay.png").write_bytes(png)
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)

    def colour(px, py):
        return img[int(round(top + py)), int(round(left + px))]

    def near(c, want, tol=40):
        return bool(np.all(np.abs(c - np.array(want)) <= tol))

    d = v["drawn"]
    # inside the disk, half a radius behind its centre (the heading line runs forward): the robot's orange
    inside = (d["x"] - 0.5 * d["radius"] * np.cos(d["theta"]), d["y"] + 0.5 * d["radius"] * np.sin(d["theta"]))
    assert near(colour(*inside), (242, 142, 43)), colour(*inside)
    # the midpoint of every wall away from the robot and its rays: the walls' near-black
    x, y = simulated["poses"][N - 1, :2]
    checked = 0
    for wx1, wy1, wx2, wy2 in simulated["arena"].walls:
        mx, my = (wx1 + wx2) / 2, (wy1 + wy2) / 2
        if np.hypot(mx - x, my - y) > 0.15:
            assert near(colour(*_pixel(v, mx, my)), (34, 34, 34)), (mx, my, colour(*_pixel(v, mx, my)))
            checked += 1
    assert checked >= 5
    # the canvas's corner, outside the arena and its labels: white, so the colours above are not everywhere
    assert near(colour(2, 2), (255, 255, 255), tol=2)
