"""Headless Chromium driven over the DevTools protocol (for the 3-D page tests).

Chromium is started with a remote-debugging port on the loopback interface only and a
throw-away profile; the page is opened with the network switched off, so any fetch it tried
would fail (and is recorded). Mouse events are real input events: a slider is moved by
dragging its thumb, as a person would.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from tests.cli.test_reproduce_quick import chromium_binary

#: Seconds to wait for Chromium to start and for the page to get ready.
START_TIMEOUT_S = 60
READY_TIMEOUT_S = 90
#: Flags: software WebGL (SwiftShader), no first-run work, no background networking.
FLAGS = ("--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--hide-scrollbars", "--mute-audio", "--disable-quic",
         "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0")


class Browser:
    """One Chromium process with one page target."""

    def __init__(self, width: int = 1200, height: int = 800):
        from websockets.sync.client import connect

        self.profile = tempfile.mkdtemp(prefix="ftdesign-cdp-")
        self.proc = subprocess.Popen(
            [chromium_binary(), *FLAGS, f"--user-data-dir={self.profile}",
             f"--window-size={width},{height}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = Path(self.profile) / "DevToolsActivePort"
        deadline = time.monotonic() + START_TIMEOUT_S
        while not (port_file.is_file() and port_file.read_text().strip()):
            if time.monotonic() > deadline or self.proc.poll() is not None:
                self.close()
                pytest.fail("headless Chromium did not open its DevTools port")
            time.sleep(0.1)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
            pages = [t for t in json.load(r) if t["type"] == "page"]
        self.ws = connect(pages[0]["webSocketDebuggerUrl"], max_size=None,
                          open_timeout=START_TIMEOUT_S).__enter__()
        self.next_id = 0
        self.events: list[dict] = []

    def call(self, method: str, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv(timeout=READY_TIMEOUT_S))
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def evaluate(self, expression: str):
        res = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                        awaitPromise=True)
        if "exceptionDetails" in res:
            raise RuntimeError(f"{expression}: {res['exceptionDetails']}")
        return res["result"].get("value")

    def open_offline(self, path: Path) -> None:
        """Open a local file with the network emulated offline; wait until the page says
        it is ready (or failed)."""
        self.call("Network.enable")
        self.call("Network.emulateNetworkConditions", offline=True, latency=0,
                  downloadThroughput=-1, uploadThroughput=-1)
        self.call("Page.enable")
        self.call("Page.navigate", url=path.resolve().as_uri())
        deadline = time.monotonic() + READY_TIMEOUT_S
        while time.monotonic() < deadline:
            state = self.evaluate("[document.body && document.body.dataset.ready || '',"
                                  " document.body && document.body.dataset.error || '']")
            if state and (state[0] or state[1]):
                assert not state[1], f"the page reported an error: {state[1]}"
                return
            time.sleep(0.2)
        pytest.fail("the 3-D page did not become ready")

    def requested_urls(self) -> list[str]:
        return [e["params"]["request"]["url"] for e in self.events
                if e.get("method") == "Network.requestWillBeSent"]

    def screenshot(self, png: Path) -> np.ndarray:
        from matplotlib.image import imread

        data = self.call("Page.captureScreenshot", format="png")["data"]
        png.write_bytes(base64.b64decode(data))
        return imread(png)

    def drag(self, x0: float, y0: float, x1: float, y1: float, steps: int = 12) -> None:
        """Press the left button at (x0, y0), move to (x1, y1), release."""
        self.call("Input.dispatchMouseEvent", type="mouseMoved", x=x0, y=y0)
        self.call("Input.dispatchMouseEvent", type="mousePressed", x=x0, y=y0,
                  button="left", clickCount=1, buttons=1)
        for t in np.linspace(0, 1, steps)[1:]:
            self.call("Input.dispatchMouseEvent", type="mouseMoved", x=x0 + t * (x1 - x0),
                      y=y0 + t * (y1 - y0), button="left", buttons=1)
        self.call("Input.dispatchMouseEvent", type="mouseReleased", x=x1, y=y1,
                  button="left", clickCount=1, buttons=0)

    def close(self) -> None:
        try:
            if getattr(self, "ws", None) is not None:
                self.ws.close()
        finally:
            if self.proc.poll() is None:
                self.proc.terminate()
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
            shutil.rmtree(self.profile, ignore_errors=True)


@pytest.fixture
def browser():
    if os.environ.get("FTDESIGN_SKIP_BROWSER") == "1":
        pytest.skip("FTDESIGN_SKIP_BROWSER=1: browser rendering explicitly skipped")
    pytest.importorskip("websockets", reason="needs pip install ftdesign[test]")
    b = Browser()
    try:
        yield b
    finally:
        b.close()
