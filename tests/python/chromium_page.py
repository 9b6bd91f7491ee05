"""Loads one page in headless Chromium over the DevTools protocol on a pipe (no port is
opened) and prints, as JSON, what the page loaded: every request, every failed or blocked
load (net errors, CSP blocks), the log and console entries, exceptions, DevTools issues,
the images that did not decode, and the page's size.

Usage: chromium_page.py CHROMIUM URL PROFILE_DIR
Only the standard library; used by tests/report.rs (run inside a network namespace).
"""

import json
import os
import select
import subprocess
import sys
import time

TIMEOUT_S = 60

PROBE = """JSON.stringify({
    title: document.title,
    images: document.images.length,
    broken_images: [...document.images]
        .filter(i => !i.complete || i.naturalWidth === 0)
        .map(i => i.src.slice(0, 120)),
    svgs: document.querySelectorAll('svg').length,
    sections: [...document.querySelectorAll('section')].map(s => s.id),
    width: document.documentElement.scrollWidth,
    height: document.documentElement.scrollHeight})"""


class Browser:
    """Chromium with --remote-debugging-pipe: commands on fd 3, answers on fd 4."""

    def __init__(self, chromium, profile):
        cmd_r, self.cmd_w = os.pipe()
        self.ans_r, ans_w = os.pipe()

        def child_fds():
            a, b = os.dup(cmd_r), os.dup(ans_w)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
             "--no-first-run", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--user-data-dir=" + profile,
             "--remote-debugging-pipe", "about:blank"],
            close_fds=False, preexec_fn=child_fds, stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(cmd_r)
        os.close(ans_w)
        self.buf = b""
        self.next_id = 0
        self.events = []
        self.deadline = time.monotonic() + TIMEOUT_S

    def read_one(self):
        while b"\0" not in self.buf:
            left = self.deadline - time.monotonic()
            if left <= 0:
                raise SystemExit(f"no answer from chromium within {TIMEOUT_S} s")
            ready, _, _ = select.select([self.ans_r], [], [], left)
            if ready:
                chunk = os.read(self.ans_r, 1 << 20)
                if not chunk:
                    raise SystemExit("chromium closed the DevTools pipe")
                self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.cmd_w, json.dumps(msg).encode() + b"\0")
        while True:
            m = self.read_one()
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise SystemExit(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method):
        if any(m.get("method") == method for m in self.events):
            return
        while True:
            m = self.read_one()
            self.events.append(m)
            if m.get("method") == method:
                return

    def close(self):
        try:
            self.send("Browser.close")
        except SystemExit:
            pass
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def main():
    chromium, url, profile = sys.argv[1:4]
    b = Browser(chromium, profile)
    try:
        targets = b.send("Target.getTargets")["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        session = b.send("Target.attachToTarget",
                         {"targetId": page["targetId"], "flatten": True})["sessionId"]
        for domain in ["Network", "Log", "Runtime", "Page", "Audits"]:
            b.send(domain + ".enable", session=session)
        b.events.clear()
        b.send("Page.navigate", {"url": url}, session=session)
        b.wait_for("Page.loadEventFired")
        probe = b.send("Runtime.evaluate", {"expression": PROBE, "returnByValue": True},
                       session=session)["result"]["value"]
    finally:
        b.close()
    out = json.loads(probe)
    ev = [e for e in b.events if e.get("sessionId") == session]

    def of(method):
        return [e["params"] for e in ev if e.get("method") == method]

    out["requests"] = [p["request"]["url"][:200] for p in of("Network.requestWillBeSent")]
    out["failed"] = [{"error": p.get("errorText"), "blocked": p.get("blockedReason")}
                     for p in of("Network.loadingFailed")]
    out["log"] = [p["entry"]["level"] + ": " + p["entry"]["text"][:300]
                  for p in of("Log.entryAdded")]
    out["console"] = [p["type"] for p in of("Runtime.consoleAPICalled")]
    out["exceptions"] = [p["exceptionDetails"].get("text", "")[:300]
                         for p in of("Runtime.exceptionThrown")]
    out["issues"] = [p["issue"]["code"] for p in of("Audits.issueAdded")]
    print(json.dumps(out))


main()
