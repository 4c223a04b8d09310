#!/usr/bin/env python3
"""Opens a `missionc sim --report` page in headless Chromium and fails unless it shows cleanly.

    check_report.py [--tours N] [--monte-carlo] [--screenshot OUT.png] [--height PX] [--scale S]
                    REPORT.html

Chromium is driven over the DevTools protocol on a pipe (`--remote-debugging-pipe`: JSON
messages ended by NUL on file descriptors 3 and 4), so nothing but the standard library is
needed. It passes when:
- the page loads with no console error, no exception and no browser log error (a resource
  refused by the page's Content-Security-Policy, a script, a failed load all log one);
- the browser loaded no resource at all (the Resource Timing list is empty), and the page has
  no script;
- the page has its sections (summary, figures; with --monte-carlo the runs), a table per tour
  and of its points (--tours N), six figures each drawn larger than 200 x 150 px;
- the screenshot of the top of the page is not blank: over 3 % of its pixels unlike the
  background and a grey-level variance over 100 (pixels.py reads it).
"""

import argparse
import base64
import fcntl
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import threading
import queue

import pixels

WIDTH_PX = 1280
TIMEOUT_S = 30


class Browser:
    """Headless Chromium and its DevTools pipe."""

    def __init__(self, binary, profile):
        # Chromium's own log (D-Bus noise in a container), shown when the pipe breaks.
        self.log = open(os.path.join(profile, "chromium.log"), "wb")
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()

        def descriptors():
            # In the child: the pipe's ends on 3 and 4, inheritable (moved out of the way
            # first, in case one of them is 3 or 4 already).
            high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_browser_r, from_browser_w)]
            for fd, target in zip(high, (3, 4)):
                os.dup2(fd, target)
                os.set_inheritable(target, True)

        self.process = subprocess.Popen(
            [binary, "--headless", "--disable-gpu", "--no-sandbox", "--disable-dev-shm-usage",
             "--no-first-run", "--no-default-browser-check", "--disable-extensions",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--hide-scrollbars", "--remote-debugging-pipe", f"--user-data-dir={profile}",
             "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self.log,
            close_fds=False, preexec_fn=descriptors)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.messages = queue.Queue()
        self.events = []
        self.next_id = 0
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        buffer = b""
        while True:
            chunk = os.read(self.from_browser, 65536)
            if not chunk:
                self.messages.put(None)
                return
            buffer += chunk
            while b"\0" in buffer:
                message, buffer = buffer.split(b"\0", 1)
                self.messages.put(json.loads(message))

    def call(self, method, session=None, **params):
        """The result of one command; events that arrive meanwhile are kept."""
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        while True:
            answer = self.messages.get(timeout=TIMEOUT_S)
            if answer is None:
                raise RuntimeError(f"Chromium closed the pipe during {method}:\n{self.tail()}")
            if answer.get("id") == self.next_id:
                if "error" in answer:
                    raise RuntimeError(f"{method}: {answer['error']}")
                return answer.get("result", {})
            self.events.append(answer)

    def wait_for(self, method):
        """Waits for an event (looking first at those already kept)."""
        if any(e.get("method") == method for e in self.events):
            return
        while True:
            event = self.messages.get(timeout=TIMEOUT_S)
            if event is None:
                raise RuntimeError(f"Chromium closed the pipe waiting for {method}:\n{self.tail()}")
            self.events.append(event)
            if event.get("method") == method:
                return

    def tail(self):
        self.log.flush()
        with open(self.log.name, "rb") as f:
            return b"".join(f.readlines()[-20:]).decode(errors="replace")

    def close(self):
        try:
            self.call("Browser.close")
        except (RuntimeError, queue.Empty, OSError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        self.log.close()


def problems_in(events):
    """The console errors, exceptions and browser log errors among the events."""
    found = []
    for e in events:
        method, params = e.get("method"), e.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", []))
            found.append(f"console.{params['type']}: {text}")
        elif method == "Runtime.exceptionThrown":
            found.append(f"exception: {params['exceptionDetails'].get('text')}")
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            entry = params["entry"]
            found.append(f"log ({entry.get('source')}): {entry.get('text')} {entry.get('url', '')}")
    return found


# What the page is asked from inside the browser (the DevTools protocol evaluates it; the
# page's own policy forbids scripts, not the debugger).
PAGE_FACTS = """JSON.stringify({
  title: document.title,
  scripts: document.scripts.length,
  resources: performance.getEntriesByType('resource').map(r => r.name),
  sections: [...document.querySelectorAll('section[id]')].map(s => s.id),
  tourTables: document.querySelectorAll('#tours table.tour').length,
  pointTables: document.querySelectorAll('#tours table.points').length,
  figures: [...document.querySelectorAll('#figures figure svg')].map(s => {
    const r = s.getBoundingClientRect(); return [Math.round(r.width), Math.round(r.height)];
  }),
  height: document.documentElement.scrollHeight,
})"""


def check(report, args, binary):
    failures = []
    profile = tempfile.mkdtemp(prefix="missionc-chromium-")
    browser = Browser(binary, profile)
    try:
        target = browser.call("Target.createTarget", url="about:blank")["targetId"]
        session = browser.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Runtime", "Log", "Page"):
            browser.call(f"{domain}.enable", session)
        browser.call("Emulation.setDeviceMetricsOverride", session, width=WIDTH_PX,
                     height=args.height, deviceScaleFactor=args.scale, mobile=False)
        browser.call("Page.navigate", session, url=report.resolve().as_uri())
        browser.wait_for("Page.loadEventFired")
        facts = json.loads(browser.call("Runtime.evaluate", session, expression=PAGE_FACTS,
                                        returnByValue=True)["result"]["value"])
        shot = base64.b64decode(browser.call("Page.captureScreenshot", session, format="png")["data"])
        failures += problems_in(browser.events)
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)

    if not facts["title"]:
        failures.append("the page has no title")
    if facts["scripts"]:
        failures.append(f"the page has {facts['scripts']} script(s)")
    if facts["resources"]:
        failures.append(f"the page loaded resources: {facts['resources']}")
    wanted = ["summary"] + (["monte-carlo"] if args.monte_carlo else []) + (["tours"] if args.tours else []) + ["figures"]
    if facts["sections"] != wanted:
        failures.append(f"sections {facts['sections']}, expected {wanted}")
    if args.tours is not None and (facts["tourTables"], facts["pointTables"]) != (args.tours, args.tours):
        failures.append(f"{facts['tourTables']} tour and {facts['pointTables']} point tables for {args.tours} tours")
    small = [f for f in facts["figures"] if f[0] < 200 or f[1] < 150]
    if len(facts["figures"]) != 6 or small:
        failures.append(f"figures drawn at {facts['figures']}: expected six, each over 200 x 150 px")
    width, height, channels, rows = pixels.decode(shot)
    share, variance = pixels.ink(width, height, channels, rows)
    print(f"{report.name}: {width}x{height} screenshot, {100 * share:.1f} % ink, grey variance {variance:.0f}, "
          f"page {facts['height']} px tall, {len(facts['figures'])} figures")
    if share < 0.03 or variance < 100:
        failures.append(f"the screenshot is blank ({100 * share:.2f} % of pixels unlike the background, variance {variance:.1f})")
    if args.screenshot:
        args.screenshot.write_bytes(shot)
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("report", type=pathlib.Path)
    parser.add_argument("--tours", type=int, help="the number of tours the page must show")
    parser.add_argument("--monte-carlo", action="store_true", help="the page must show Monte Carlo runs")
    parser.add_argument("--screenshot", type=pathlib.Path, help="keep the screenshot here")
    parser.add_argument("--height", type=int, default=1400, help="the viewport's height, CSS px")
    parser.add_argument("--scale", type=float, default=1.0, help="device pixels per CSS px of the screenshot")
    args = parser.parse_args()
    binary = os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not binary:
        sys.exit("check_report.py: no chromium on PATH (set CHROMIUM)")
    failures = check(args.report, args, binary)
    for f in failures:
        print(f"{args.report}: {f}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
