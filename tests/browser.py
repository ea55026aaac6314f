"""A headless Chromium driven over the DevTools protocol, with the standard library only.

Chromium's ``--remote-debugging-pipe`` reads protocol commands (JSON, each ended by a NUL
byte) on file descriptor 3 and writes replies and events on descriptor 4: no WebSocket, no
driver, no download. ``Browser`` starts one, ``Browser.page()`` opens a tab with the
network switched off (every request that is not ``file:`` or ``data:`` fails), and
``Page`` navigates, evaluates JavaScript and takes screenshots, and records every failed
request, every request to the network and every JavaScript error.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import threading
import time
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "chrome")


def find_chromium() -> str | None:
    """The path of a Chromium-like browser (``DRAGON_CHROMIUM`` first), or None."""
    explicit = os.environ.get("DRAGON_CHROMIUM")
    if explicit:
        return explicit if Path(explicit).exists() else shutil.which(explicit)
    for name in CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


def _above(fd: int, low: int) -> int:
    """``fd`` moved to the lowest free descriptor >= ``low`` (the original closed)."""
    import fcntl

    moved = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, low)
    os.close(fd)
    return moved


class ProtocolError(RuntimeError):
    pass


class Browser:
    """One headless Chromium process; use as a context manager."""

    def __init__(
        self, executable: str, *, width: int = 1280, height: int = 1600, loopback: bool = False
    ):
        """``loopback``: pages may reach servers on 127.0.0.1 (a local Jupyter), nothing
        else; by default they reach no network at all."""
        self.loopback = loopback
        self._profile = tempfile.mkdtemp(prefix="dragon-chromium-")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()
        # the child's ends at 10 or above, so that they are not 3 or 4 themselves
        to_browser_r, from_browser_w = (_above(fd, 10) for fd in (to_browser_r, from_browser_w))

        args = [
            executable,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            "--disable-dev-shm-usage",
            "--mute-audio",
            "--hide-scrollbars",
            # the network off, twice over: no name resolves and no proxy answers
            "--host-resolver-rules=MAP * ~NOTFOUND" + (", EXCLUDE 127.0.0.1" if loopback else ""),
            "--proxy-server=127.0.0.1:9",
            f"--window-size={width},{height}",
            f"--user-data-dir={self._profile}",
            "--remote-debugging-pipe",
            "about:blank",
        ]
        # Chromium reads its pipe on fd 3 and writes on fd 4. Bash puts the pipe ends
        # there and then runs it: the process may already have files open at 3 and 4
        # (matplotlib keeps its fonts open once a figure is saved), and every other
        # descriptor is closed in the child (close_fds), so nothing else can sit there.
        plumbing = (
            f'exec "$@" 3<&{to_browser_r} 4>&{from_browser_w} {to_browser_r}<&- {from_browser_w}>&-'
        )
        self._process = subprocess.Popen(
            [shutil.which("bash") or "/bin/bash", "-c", plumbing, "bash", *args],
            pass_fds=(to_browser_r, from_browser_w),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._next_id = 0
        self._pages: list[Page] = []  # the tabs opened and not yet closed
        self._lock = threading.Lock()
        self._replies: dict[int, dict] = {}
        self._events: dict[str, list[dict]] = {}  # sessionId -> events
        self._gone: set[str] = set()  # the sessions of closed tabs: their events dropped
        self._arrived = threading.Condition()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.call("Browser.getVersion", timeout=30)

    # -- protocol ------------------------------------------------------------------
    def _read(self) -> None:
        buffer = b""
        while True:
            try:
                chunk = os.read(self._from_browser, 1 << 16)
            except OSError:
                chunk = b""
            if not chunk:
                with self._arrived:
                    self._closed = True
                    self._arrived.notify_all()
                return
            buffer += chunk
            *messages, buffer = buffer.split(b"\0")
            with self._arrived:
                for raw in messages:
                    message = json.loads(raw)
                    if "id" in message:
                        self._replies[message["id"]] = message
                    elif message.get("sessionId") in self._gone:
                        continue  # a late event of a closed tab ("detached")
                    else:
                        self._events.setdefault(message.get("sessionId", ""), []).append(message)
                self._arrived.notify_all()

    _closed = False

    def call(
        self,
        method: str,
        params: dict | None = None,
        *,
        session: str | None = None,
        timeout: float = 60.0,
    ) -> dict:
        """Send one command and wait for its reply; return its ``result``."""
        with self._lock:
            self._next_id += 1
            ident = self._next_id
        message = {"id": ident, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        with self._arrived:
            while ident not in self._replies:
                left = deadline - time.monotonic()
                if left <= 0 or self._closed:
                    raise ProtocolError(f"{method}: no reply within {timeout} s")
                self._arrived.wait(left)
            reply = self._replies.pop(ident)
        if "error" in reply:
            raise ProtocolError(f"{method}: {reply['error']}")
        return reply.get("result", {})

    def events(self, session: str) -> list[dict]:
        with self._arrived:
            return list(self._events.get(session, []))

    def wait_event(self, session: str, method: str, timeout: float, after: int = 0) -> dict:
        """The first ``method`` event of ``session`` from its ``after``-th event on."""
        deadline = time.monotonic() + timeout
        with self._arrived:
            while True:
                for event in self._events.get(session, [])[after:]:
                    if event["method"] == method:
                        return event
                left = deadline - time.monotonic()
                if left <= 0 or self._closed:
                    raise ProtocolError(f"no {method} within {timeout} s")
                self._arrived.wait(left)

    # -- pages ---------------------------------------------------------------------
    def page(self) -> Page:
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})[
            "sessionId"
        ]
        page = Page(self, target, session)
        self._pages.append(page)
        return page

    def close_pages(self) -> None:
        """Close every tab still open. A tab left open keeps its page's timers and
        compositor running: about 1 % of a core an idle book page, here."""
        while self._pages:
            self._pages[-1].close()

    def close(self) -> None:
        try:
            self.call("Browser.close", timeout=10)
        except (ProtocolError, OSError):
            pass
        try:
            self._process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._process.kill()
            self._process.wait()
        for fd in (self._to_browser, self._from_browser):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class Page:
    """One tab, its network off; what it loaded and what went wrong is recorded."""

    def __init__(self, browser: Browser, target: str, session: str):
        self.browser, self.target, self.session = browser, target, session
        for domain in ("Page", "Runtime", "Network", "Log"):
            self.call(f"{domain}.enable")
        self.call(
            "Network.emulateNetworkConditions",
            {
                "offline": not browser.loopback,
                "latency": 0,
                "downloadThroughput": -1,
                "uploadThroughput": -1,
            },
        )

    def call(self, method: str, params: dict | None = None, timeout: float = 60.0) -> dict:
        return self.browser.call(method, params, session=self.session, timeout=timeout)

    def close(self) -> None:
        """Close the tab and forget its events (closing it twice is harmless)."""
        browser = self.browser
        if self in browser._pages:
            browser._pages.remove(self)
            try:
                browser.call("Target.closeTarget", {"targetId": self.target}, timeout=10)
            except (ProtocolError, OSError):
                pass  # the browser has gone: nothing is left open
        with browser._arrived:
            browser._gone.add(self.session)
            browser._events.pop(self.session, None)

    def goto(self, url: str, timeout: float = 60.0) -> None:
        """Navigate and wait for the load event."""
        start = len(self.browser.events(self.session))
        self.call("Page.navigate", {"url": url})
        try:
            self.browser.wait_event(self.session, "Page.loadEventFired", timeout, after=start)
        except ProtocolError as error:
            raise ProtocolError(f"{url}: {error}") from None

    def evaluate(self, expression: str, timeout: float = 60.0):
        """The value of a JavaScript expression (promises are awaited)."""
        result = self.call(
            "Runtime.evaluate",
            {
                "expression": expression,
                "awaitPromise": True,
                "returnByValue": True,
                "timeout": int(timeout * 1000),
            },
            timeout=timeout + 5,
        )
        if "exceptionDetails" in result:
            raise ProtocolError(f"JavaScript error: {result['exceptionDetails']}")
        return result["result"].get("value")

    def failed_requests(self) -> list[str]:
        """Every request that failed, as 'url: reason'."""
        urls = {}
        failed = []
        for event in self.browser.events(self.session):
            params = event.get("params", {})
            if event["method"] == "Network.requestWillBeSent":
                urls[params["requestId"]] = params["request"]["url"]
            elif event["method"] == "Network.loadingFailed":
                failed.append(f"{urls.get(params['requestId'], '?')}: {params.get('errorText')}")
            elif event["method"] == "Network.responseReceived":
                status = params["response"].get("status", 0)
                if status >= 400:
                    failed.append(f"{params['response']['url']}: HTTP {status}")
        return failed

    def network_requests(self) -> list[str]:
        """Every request to something other than a file or data URL."""
        return [
            e["params"]["request"]["url"]
            for e in self.browser.events(self.session)
            if e["method"] == "Network.requestWillBeSent"
            and not e["params"]["request"]["url"].startswith(("file:", "data:", "blob:", "about:"))
        ]

    def exceptions(self) -> list[str]:
        """Uncaught JavaScript exceptions (and rejected promises)."""
        found = []
        for event in self.browser.events(self.session):
            if event["method"] == "Runtime.exceptionThrown":
                details = event["params"]["exceptionDetails"]
                found.append(details.get("exception", {}).get("description") or details.get("text"))
        return found

    def console_errors(self) -> list[str]:
        """Messages logged as errors (by the page's scripts or the browser)."""
        found = []
        for event in self.browser.events(self.session):
            params = event.get("params", {})
            if event["method"] == "Runtime.consoleAPICalled" and params.get("type") == "error":
                found.append(
                    " ".join(str(a.get("value", a.get("description", ""))) for a in params["args"])
                )
            elif event["method"] == "Log.entryAdded" and params["entry"]["level"] == "error":
                found.append(params["entry"].get("text", ""))
        return found

    def screenshot(self, path: Path, *, clip: dict | None = None, full_page: bool = False) -> Path:
        """Save a PNG of the window, of ``clip`` (page coordinates, inside the window: scroll
        there first) or of the whole page."""
        params: dict = {"format": "png", "captureBeyondViewport": full_page}
        if full_page:
            size = self.evaluate(
                "[document.documentElement.scrollWidth, document.documentElement.scrollHeight]"
            )
            params["clip"] = {"x": 0, "y": 0, "width": size[0], "height": size[1], "scale": 1}
        elif clip:
            params["clip"] = {"scale": 1, **clip}
        data = self.call("Page.captureScreenshot", params, timeout=120)["data"]
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(base64.b64decode(data))
        return path
