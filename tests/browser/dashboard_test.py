"""The dashboard in headless Chromium (Debian's chromium and chromedriver, through Debian's
python3-selenium) against a centre serving it: cyclops-center with a platoon on the platoon
network (tests/apps/dashboard_browser.sh) or tests/browser/fake_centre.mjs
(tests/apps/dashboard_browser_fake.sh). The page connects to the centre's Foxglove server, every
truck's card shows NORMAL and its values update, the map's trucks move, the plots are drawn, a
speed set on the page drives the platoon, and a click on E-STOP stops every truck (cards, banner,
events). The whole page is saved as a screenshot while driving (and after the stop, beside it).

usage: dashboard_test.py <centre url> <truck name>... [--log FILE] [--screenshot FILE.png]
                         [--cameras NAMES] [--drop-viewer]
--cameras LV,FV1: those trucks' camera tiles must show a frame, the others "no camera".
--drop-viewer: the centre is tests/browser/fake_centre.mjs; it is made to cut the page's viewer
connection for a few seconds, and the page must show it disconnected, then reconnect."""

import argparse
import json
import math
import sys
import time
import urllib.request

from selenium import webdriver
from selenium.common.exceptions import NoSuchElementException, StaleElementReferenceException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

WINDOW = (1600, 1100)


def wait_for(what, check, limit_s=20.0):
    deadline = time.time() + limit_s
    while time.time() < deadline:
        value = check()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(what)


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def start_browser(log_path):
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                f"--window-size={WINDOW[0]},{WINDOW[1]}", "--force-device-scale-factor=1",
                "--hide-scrollbars"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service("/usr/bin/chromedriver", log_path=log_path)
    return webdriver.Chrome(service=service, options=options)


class Page:
    def __init__(self, driver):
        self.driver = driver

    def text(self, selector):
        try:
            return self.driver.find_element(By.CSS_SELECTOR, selector).text
        except (NoSuchElementException, StaleElementReferenceException):
            return None

    def attribute(self, selector, name):
        try:
            return self.driver.find_element(By.CSS_SELECTOR, selector).get_attribute(name)
        except (NoSuchElementException, StaleElementReferenceException):
            return None

    def count(self, selector):
        return len(self.driver.find_elements(By.CSS_SELECTOR, selector))

    def type(self, selector, text):
        field = self.driver.find_element(By.CSS_SELECTOR, selector)
        field.clear()
        field.send_keys(text)

    def click(self, selector):
        self.driver.find_element(By.CSS_SELECTOR, selector).click()

    def map_positions(self):
        return json.loads(self.attribute("#map", "data-trucks") or "{}")

    def screenshot(self, path):
        # Chromium shoots only the viewport: make it as tall as the page first (the window is
        # taller than its viewport by the browser's own frame).
        script = "return [document.documentElement.scrollHeight, window.innerHeight]"
        for _ in range(3):
            page_height, viewport = self.driver.execute_script(script)
            if viewport >= page_height:
                break
            outer = self.driver.get_window_size()["height"]
            self.driver.set_window_size(WINDOW[0], outer + page_height - viewport)
            time.sleep(0.8)  # the plots and the map redraw at the new size
        if not self.driver.save_screenshot(path):
            raise AssertionError(f"could not save the screenshot to {path}")
        self.driver.set_window_size(*WINDOW)
        print("dashboard: screenshot", path)


def card(name):
    return f'.truck[data-name="{name}"]'


def values_update(page, name):
    ages = set()
    wait_for(f"{name}'s values did not update",
             lambda: ages.add(page.text(f"{card(name)} .age")) or len(ages) >= 3)


def check_reconnect(page, names):
    url = page.driver.current_url.rstrip("/") + "/fake/drop_viewer"
    request = urllib.request.Request(url, data=json.dumps({"for_s": 3}).encode(), method="POST",
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=5) as r:
        assert json.load(r)["dropped"] >= 1, "the fake centre had no viewer to drop"
    wait_for("the page did not show the viewer connection lost",
             lambda: page.attribute("#connection", "data-state") == "disconnected", limit_s=3)
    assert "disconnected" in page.text("#connection"), page.text("#connection")
    assert "offline" in page.attribute("body", "class"), page.attribute("body", "class")
    wait_for("the page did not reconnect", lambda: page.attribute("#connection", "data-state")
             == "live", limit_s=15)
    for name in names:
        values_update(page, name)
    print("dashboard: viewer connection dropped, shown disconnected, reconnected")


def check(page, names, cameras, shot, drop_viewer):
    assert page.driver.title == "Cyclops control centre", page.driver.title
    wait_for("the page never connected to the centre's Foxglove server",
             lambda: page.attribute("#connection", "data-state") == "live")
    for name in names:
        wait_for(f"{name}'s card never showed NORMAL",
                 lambda: page.text(f"{card(name)} .mode") == "NORMAL")

    # Values update: the centre's age of each truck's state moves with every status.
    values_update(page, names[-1])
    for name in names:
        offset = page.text(f"{card(name)} .lane-offset")
        assert offset == "—" or number(offset) is not None, f"{name} lane offset: {offset!r}"

    # The map's trucks move.
    first = wait_for("the map shows no trucks",
                     lambda: (lambda p: p if all(n in p for n in names) else None)(page.map_positions()))

    def moved():
        now = page.map_positions()
        return all(n in now and math.dist((now[n]["x"], now[n]["y"]),
                                          (first[n]["x"], first[n]["y"])) > 0.02 for n in names)
    wait_for(f"the map's trucks did not move from {first}", moved)

    # The plots: four uPlot charts, each with its canvas, the lane plots naming every truck.
    for plot in ("#plot-speed", "#plot-gap", "#plot-lane", "#plot-lke"):
        assert page.count(f"{plot} .uplot canvas") >= 1, f"{plot}: no uPlot canvas"
        width = page.driver.find_element(By.CSS_SELECTOR, f"{plot} .uplot canvas").size["width"]
        assert width > 200, f"{plot}: canvas {width} px wide"
    legend = page.text("#plot-lane .u-legend") or ""
    assert all(n in legend for n in names), f"the lane offset plot's legend: {legend!r}"

    if drop_viewer:
        check_reconnect(page, names)

    if cameras is not None:
        for name in names:
            tile = f'.camera[data-name="{name}"]'
            if name in cameras:
                wait_for(f"{name}'s camera frame never showed",
                         lambda: (page.attribute(f"{tile} img", "src") or "")
                         .startswith("data:image/jpeg;base64,") and
                         page.driver.execute_script(
                             "return document.querySelector(arguments[0]).naturalWidth",
                             f"{tile} img") > 0)
            else:
                assert page.text(f"{tile} .placeholder") == "no camera (perception off)", name

    page.type("#speed", "1.0")
    page.type("#gap", "1.0")
    page.click("#set")
    for name in names:
        wait_for(f"the speed set on the page did not drive {name}",
                 lambda: (number(page.text(f"{card(name)} .speed")) or 0) > 0.9)
    print("dashboard: driving at", [page.text(f"{card(n)} .speed") for n in names])
    if shot:
        time.sleep(2)  # a little more history in the plots
        page.screenshot(shot)

    page.click("#estop")
    for name in names:
        wait_for(f"{name}'s card never showed EMERGENCY_STOP",
                 lambda: page.text(f"{card(name)} .mode") == "EMERGENCY_STOP")
        wait_for(f"{name} did not stop after the e-stop click",
                 lambda: number(page.text(f"{card(name)} .speed")) == 0.0)
    wait_for(f"the banner says {page.text('#banner')!r}",
             lambda: page.text("#banner") == "EMERGENCY STOP")
    wait_for("the e-stop events are not listed",
             lambda: (page.text("#events") or "").count("-> EMERGENCY_STOP") >= len(names))
    print("dashboard: e-stop clicked, every truck stopped")
    if shot:
        page.screenshot(shot.removesuffix(".png") + "-estop.png")

    errors = [e for e in page.driver.get_log("browser") if e.get("level") == "SEVERE"]
    assert not errors, f"the page logged errors: {errors}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("url")
    parser.add_argument("names", nargs="+")
    parser.add_argument("--log", default="/dev/null", help="chromedriver's log")
    parser.add_argument("--screenshot", help="where to save the whole page (PNG)")
    parser.add_argument("--cameras", help="the trucks whose camera frames must show, e.g. LV,FV1")
    parser.add_argument("--drop-viewer", action="store_true",
                        help="the centre is the fake: drop the viewer connection, check reconnect")
    args = parser.parse_args()
    cameras = None if args.cameras is None else set(filter(None, args.cameras.split(",")))
    driver = start_browser(args.log)
    try:
        driver.get(args.url)
        check(Page(driver), args.names, cameras, args.screenshot, args.drop_viewer)
    finally:
        driver.quit()


if __name__ == "__main__":
    sys.exit(main())
