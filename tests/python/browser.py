"""A real browser for the replay page's tests: Debian's headless Chromium driven by Selenium through Debian's
chromium-driver, both from the same build, so that nothing is downloaded at run time.

Run as a script, it makes the README's screenshot with the same browser and window the tests use:

    .venv/bin/python tests/python/browser.py out/quick/replay-easy.html docs/img/replay.png --step 700
"""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

#: the Debian packages the browser tests need (the Makefile's test-deps rule installs them)
PACKAGES = "chromium chromium-driver"
#: the window the tests and the README's screenshot use, CSS px (one CSS px is one screenshot pixel)
WINDOW = (1540, 1250)


def missing() -> str | None:
    """What is missing for the browser tests, as one line naming the package, or None."""
    absent = [pkg for pkg, exe in (("chromium", "chromium"), ("chromium-driver", "chromedriver")) if not shutil.which(exe)]
    if absent:
        return f"no headless browser: install Debian's {' and '.join(absent)} (apt-get install {PACKAGES}; make test does)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "no Selenium: pip install 'evite[test]' (make test does)"
    return None


def start():
    """A headless Chromium at WINDOW with a device pixel ratio of 1, its console kept."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                f"--window-size={WINDOW[0]},{WINDOW[1]}", "--force-device-scale-factor=1", "--hide-scrollbars"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # an explicit driver: Selenium Manager would otherwise look for one on the network
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


def open_page(driver, path: str | os.PathLike, *, timeout: float = 20.0) -> dict:
    """Opens a page from disk and waits until it has decoded its data; returns ``{ready, error}``."""
    driver.get(Path(path).absolute().as_uri())
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = driver.execute_script("const s = window.eviteReplay; return s ? {ready: s.ready, error: s.error} : null")
        if s and (s["ready"] or s["error"]):
            return s
        time.sleep(0.05)
    raise TimeoutError(f"{path}: the page was not ready after {timeout} s")


def screenshot(page: str | os.PathLike, png: str | os.PathLike, *, step: int = 0) -> Path:
    """A screenshot of a replay page at a step, as the tests make it."""
    driver = start()
    try:
        open_page(driver, page)
        driver.execute_script("window.eviteReplay.setFrame(arguments[0])", step)
        Path(png).parent.mkdir(parents=True, exist_ok=True)
        driver.save_screenshot(str(png))
    finally:
        driver.quit()
    return Path(png)


if __name__ == "__main__":
    import argparse

    p = argparse.ArgumentParser(description="a screenshot of a replay page in the tests' browser")
    p.add_argument("page")
    p.add_argument("png")
    p.add_argument("--step", type=int, default=0)
    a = p.parse_args()
    print(screenshot(a.page, a.png, step=a.step))
