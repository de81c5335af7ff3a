"""The run report in a real browser: a short quasi-static run, its ``report.html`` opened in headless
Chromium through selenium.

Checks what a reader would notice: every image loads (``naturalWidth > 0``), the browser console has no
error, every link to a local file points to an existing file and every in-page link to an existing
anchor. A screenshot of the whole page is saved into the test's tmp dir, and copied into
``$TURNOUT_WEAR_ARTIFACTS`` when that is set (CI keeps it).

Needs Chromium and its WebDriver (Debian: ``apt-get install chromium chromium-driver``; ``.ci/run``
installs them). Without them the test skips locally; in CI (``CI=true``) the skip is a failure
(``tests/conftest.py``).
"""

import json
import os
import shutil
import time
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.scenario import default_scenario

pytestmark = pytest.mark.slow

BROWSERS = ("/usr/bin/chromium", "chromium", "chromium-browser", "google-chrome")
DRIVERS = ("/usr/bin/chromedriver", "chromedriver")


def _which(names) -> str | None:
    for n in names:
        p = shutil.which(n)
        if p:
            return p
    return None


@pytest.fixture(scope="module")
def driver():
    browser, chromedriver = _which(BROWSERS), _which(DRIVERS)
    if browser is None or chromedriver is None:
        pytest.skip("no Chromium browser and/or chromedriver installed (Debian: apt-get install chromium "
                    f"chromium-driver); browser: {browser}, driver: {chromedriver}")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as exc:  # part of the test extra: a missing selenium is an install error, not a skip
        pytest.fail(f"selenium is not installed (pip install -e '.[test]'): {exc}")
    opts = webdriver.ChromeOptions()
    opts.binary_location = browser
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1280,1000", "--allow-file-access-from-files"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service(executable_path=chromedriver), options=opts)
    d.set_page_load_timeout(60)
    yield d
    d.quit()


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A short quasi-static run (as in test_run_quasi_static): 1 Mt, snapshots every 0.5 Mt, sections
    every 3 m; a few seconds once the kernels are compiled."""
    out = tmp_path_factory.mktemp("run") / "r"
    sc = default_scenario().with_overrides({"dynamics.model": "quasi_static", "run.tonnage_Mt": 1.0,
                                            "run.snapshot_every_Mt": 0.5, "turnout.section_spacing_mm": 3000.0})
    run_scenario(sc, out)
    return out


def _severe(driver) -> list[dict]:
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def _check_page(driver, page: Path) -> dict:
    """Open ``page``; assert images, console, links and anchors; return what was found."""
    from selenium.webdriver.common.by import By

    driver.get_log("browser")  # drop what earlier pages logged
    driver.get(page.resolve().as_uri())
    t0 = time.monotonic()
    while driver.execute_script("return document.readyState") != "complete" and time.monotonic() - t0 < 30:
        time.sleep(0.1)
    imgs = driver.find_elements(By.TAG_NAME, "img")
    assert imgs, "the report shows no image"
    for img in imgs:
        src = img.get_attribute("src")
        ok = driver.execute_script("return arguments[0].complete && arguments[0].naturalWidth", img)
        assert ok and ok > 0, f"image did not load: {src}"
        assert (img.get_attribute("alt") or "").strip(), f"image without alt text: {src}"
        assert not src.startswith("data:"), "images are files in figures/, not embedded"
    severe = _severe(driver)
    assert not severe, "browser console errors:\n" + "\n".join(e["message"] for e in severe)
    local, anchors = [], []
    ids = set(driver.execute_script("return Array.from(document.querySelectorAll('[id]')).map(e => e.id)"))
    for a in driver.find_elements(By.CSS_SELECTOR, "a[href]"):
        raw = a.get_attribute("href")  # resolved against the page by the browser
        url = urlparse(raw)
        if url.scheme == "file":
            target = Path(unquote(url.path))
            if target == page.resolve():
                if url.fragment:
                    anchors.append(url.fragment)
                    assert url.fragment in ids, f"in-page link to a missing anchor: #{url.fragment}"
                continue
            assert target.exists(), f"link to a missing file: {raw}"
            local.append(target)
    return {"images": len(imgs), "links": local, "anchors": anchors}


def _screenshot(driver, path: Path) -> Path:
    """A full-page PNG (Chromium DevTools, beyond the viewport)."""
    import base64

    shot = driver.execute_cdp_cmd("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True})
    path.write_bytes(base64.b64decode(shot["data"]))
    dest = os.environ.get("TURNOUT_WEAR_ARTIFACTS")
    if dest:
        Path(dest).mkdir(parents=True, exist_ok=True)
        shutil.copy(path, Path(dest) / path.name)
    return path


def test_report_opens_in_a_browser_with_every_image_link_and_no_console_error(driver, run_dir, tmp_path):
    found = _check_page(driver, run_dir / "report.html")
    names = {p.relative_to(run_dir.resolve()).as_posix() for p in found["links"]}
    # every data file of the run directory is linked, and every figure
    for f in ("scenario.toml", "results.nc", "summary.json", "section_straight_4821.csv"):
        assert f in names, f
    figures = {p.relative_to(run_dir).as_posix() for p in (run_dir / "figures").glob("*.png")}
    assert figures <= names
    assert any(n.startswith("figures/wear_map_") for n in names)
    assert {"wear-map", "scenario", "models", "files", "paper"} <= set(found["anchors"])
    # the headline as the reader sees it: the depth to 3 decimals with its unit, the rail
    from selenium.webdriver.common.by import By

    s = json.loads((run_dir / "summary.json").read_text())["sections"]["straight_4821"]
    head = driver.find_element(By.ID, "headline").text
    assert f"{s['max_depth_mm']:.3f} mm" in head and s["max_depth_rail"] in head
    body = driver.find_element(By.TAG_NAME, "body").text
    assert '"max_depth_mm"' not in body and '"sections"' not in body  # no raw JSON dump
    shot = _screenshot(driver, tmp_path / "report_screenshot.png")
    assert shot.stat().st_size > 10_000


def test_the_console_and_image_checks_catch_a_broken_page(driver, tmp_path):
    """The checks above are not vacuous: a page with a missing image fails them."""
    page = tmp_path / "broken.html"
    page.write_text('<!doctype html><html><head><link rel="icon" href="data:,"></head><body>'
                    '<img src="figures/missing.png" alt="missing"></body></html>')
    with pytest.raises(AssertionError, match="image did not load"):
        _check_page(driver, page)
    driver.get(page.resolve().as_uri())
    assert _severe(driver), "a missing image logs a console error"
