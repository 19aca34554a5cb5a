"""A small W3C WebDriver client over the standard library, for headless Chromium through
Debian's chromedriver: enough to load a page, read elements, type and click."""

import json
import socket
import subprocess
import time
import urllib.error
import urllib.request

ELEMENT = "element-6066-11e4-a52e-4f735466cecf"  # the W3C web element reference


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriverError(RuntimeError):
    pass


class Browser:
    def __init__(self, chromium="/usr/bin/chromium", chromedriver="/usr/bin/chromedriver",
                 log_path=None):
        self.port = free_port()
        log = open(log_path, "w") if log_path else subprocess.DEVNULL
        self.driver = subprocess.Popen([chromedriver, f"--port={self.port}"], stdout=log,
                                       stderr=subprocess.STDOUT)
        self.base = f"http://127.0.0.1:{self.port}"
        deadline = time.time() + 20
        while True:
            try:
                self._call("GET", "/status")
                break
            except (urllib.error.URLError, ConnectionError):
                if time.time() > deadline:
                    raise WebDriverError("chromedriver did not start")
                time.sleep(0.1)
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": chromium, "args": [
                "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1200,900"]}}}}
        self.session = self._call("POST", "/session", caps)["sessionId"]

    def _call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        request = urllib.request.Request(self.base + path, data=data, method=method,
                                         headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=30) as reply:
                return json.loads(reply.read() or b"{}").get("value")
        except urllib.error.HTTPError as e:
            raise WebDriverError(f"{method} {path}: {e.code} {e.read()[:300]!r}") from None

    def _session(self, method, path, body=None):
        return self._call(method, f"/session/{self.session}{path}", body)

    def open(self, url):
        self._session("POST", "/url", {"url": url})

    def title(self):
        return self._session("GET", "/title")

    def find(self, css):
        """The first element matching `css`, or None."""
        found = self._session("POST", "/elements", {"using": "css selector", "value": css})
        return found[0][ELEMENT] if found else None

    def text(self, css):
        element = self.find(css)
        return None if element is None else self._session("GET", f"/element/{element}/text")

    def click(self, css):
        element = self.find(css)
        if element is None:
            raise WebDriverError(f"no element {css}")
        self._session("POST", f"/element/{element}/click", {})

    def type(self, css, text):
        element = self.find(css)
        if element is None:
            raise WebDriverError(f"no element {css}")
        self._session("POST", f"/element/{element}/clear", {})
        self._session("POST", f"/element/{element}/value", {"text": text})

    def close(self):
        try:
            self._session("DELETE", "")
        except (WebDriverError, urllib.error.URLError):
            pass
        self.driver.terminate()
        self.driver.wait(timeout=10)
