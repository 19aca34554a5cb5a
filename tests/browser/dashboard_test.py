"""The dashboard in headless Chromium against a running cyclops-center and a leader on the
platoon network: the page loads, the leader's card appears and its values update, a speed
set on the page drives the leader, and a click on E-STOP stops it.

usage: dashboard_test.py <centre url> [chromedriver log]"""

import sys
import time

from webdriver import Browser


def wait_for(what, check, limit_s=15.0):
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


def main():
    url = sys.argv[1]
    browser = Browser(log_path=sys.argv[2] if len(sys.argv) > 2 else None)
    try:
        browser.open(url)
        assert browser.title() == "Cyclops control centre", browser.title()
        card = '.truck[data-name="LV"]'
        wait_for("the leader's card never showed NORMAL",
                 lambda: browser.text(f"{card} .mode") == "NORMAL")
        # Values update: the state's age is refreshed with every poll, never frozen.
        ages = set()
        wait_for("the leader's values did not update",
                 lambda: ages.add(browser.text(f"{card} .age")) or len(ages) >= 3)

        browser.type("#speed", "0.5")
        browser.type("#gap", "1.0")
        browser.click("#set")
        wait_for("the speed set on the page did not drive the leader",
                 lambda: (number(browser.text(f"{card} .speed")) or 0) > 0.2)
        print("dashboard: leader driving at", browser.text(f"{card} .speed"), "m/s")

        browser.click("#estop")
        wait_for("the leader's card never showed EMERGENCY_STOP",
                 lambda: browser.text(f"{card} .mode") == "EMERGENCY_STOP")
        wait_for("the leader did not stop after the e-stop click",
                 lambda: number(browser.text(f"{card} .speed")) == 0.0)
        assert browser.text("#banner") == "EMERGENCY STOP", browser.text("#banner")
        wait_for("the e-stop event is not listed",
                 lambda: "-> EMERGENCY_STOP" in (browser.text("#events") or ""))
        print("dashboard: e-stop clicked, leader stopped")
    finally:
        browser.close()


if __name__ == "__main__":
    main()
