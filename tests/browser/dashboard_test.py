"""The dashboard in headless Chromium against a running cyclops-center and a platoon on the
platoon network: the page loads, every truck's card appears and its values update, a speed
set on the page drives the platoon, and a click on E-STOP stops every truck.

usage: dashboard_test.py <centre url> <chromedriver log> <truck name>..."""

import sys
import time

from webdriver import Browser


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


def main():
    url, log, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    browser = Browser(log_path=log)
    card = lambda name: f'.truck[data-name="{name}"]'
    try:
        browser.open(url)
        assert browser.title() == "Cyclops control centre", browser.title()
        for name in names:
            wait_for(f"{name}'s card never showed NORMAL",
                     lambda: browser.text(f"{card(name)} .mode") == "NORMAL")
        # Values update: a state's age is refreshed with every poll, never frozen.
        ages = set()
        wait_for("the values did not update",
                 lambda: ages.add(browser.text(f"{card(names[-1])} .age")) or len(ages) >= 3)

        browser.type("#speed", "1.0")
        browser.type("#gap", "1.0")
        browser.click("#set")
        for name in names:
            wait_for(f"the speed set on the page did not drive {name}",
                     lambda: (number(browser.text(f"{card(name)} .speed")) or 0) > 0.9)
        print("dashboard: driving at", [browser.text(f"{card(n)} .speed") for n in names])

        browser.click("#estop")
        for name in names:
            wait_for(f"{name}'s card never showed EMERGENCY_STOP",
                     lambda: browser.text(f"{card(name)} .mode") == "EMERGENCY_STOP")
            wait_for(f"{name} did not stop after the e-stop click",
                     lambda: number(browser.text(f"{card(name)} .speed")) == 0.0)
        assert browser.text("#banner") == "EMERGENCY STOP", browser.text("#banner")
        wait_for("the e-stop events are not listed",
                 lambda: (browser.text("#events") or "").count("-> EMERGENCY_STOP") >= len(names))
        print("dashboard: e-stop clicked, every truck stopped")
    finally:
        browser.close()


if __name__ == "__main__":
    main()
