#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Opens a report page in headless Chromium through the DevTools protocol (over
# --remote-debugging-pipe; python3 standard library only), and checks that
#  - every <svg> laid out with a non-zero size, and at least --min-plots of class "plot";
#  - every inline frame image (data: URI) decodes;
#  - the page made no network request (only the page's own file:// URL and data: URIs) and
#    no Content-Security-Policy violation or script error was logged;
# then saves a full-page screenshot. Prints one line per finding; exit 0 all good, 1 a
# check failed, 77 Chromium missing (the ctest skip code).
import argparse, base64, json, os, shutil, subprocess, sys, tempfile, threading, time


class Pipe:
    def __init__(self, proc, wfd, rfd):
        self.proc, self.wfd, self.rfd = proc, wfd, rfd
        self.next_id = 0
        self.msgs = []
        self.cv = threading.Condition()
        threading.Thread(target=self._reader, daemon=True).start()

    def _reader(self):
        buf = b""
        while True:
            try:
                chunk = os.read(self.rfd, 65536)
            except OSError:
                chunk = b""
            if not chunk:
                with self.cv:
                    self.msgs.append(None)
                    self.cv.notify_all()
                return
            buf += chunk
            while b"\0" in buf:
                raw, buf = buf.split(b"\0", 1)
                with self.cv:
                    self.msgs.append(json.loads(raw))
                    self.cv.notify_all()

    def send(self, method, params=None, session=None, timeout=30):
        self.next_id += 1
        mid = self.next_id
        m = {"id": mid, "method": method, "params": params or {}}
        if session:
            m["sessionId"] = session
        os.write(self.wfd, json.dumps(m).encode() + b"\0")
        deadline = time.time() + timeout
        with self.cv:
            while True:
                for x in self.msgs:
                    if x is None:
                        raise RuntimeError("Chromium closed the pipe during " + method)
                    if x.get("id") == mid:
                        if "error" in x:
                            raise RuntimeError(method + ": " + json.dumps(x["error"]))
                        return x.get("result", {})
                left = deadline - time.time()
                if left <= 0:
                    raise RuntimeError("timeout waiting for " + method)
                self.cv.wait(left)

    def wait_event(self, name, timeout=30):
        deadline = time.time() + timeout
        with self.cv:
            while True:
                for x in self.msgs:
                    if x is not None and x.get("method") == name:
                        return x
                left = deadline - time.time()
                if left <= 0:
                    raise RuntimeError("timeout waiting for event " + name)
                self.cv.wait(left)

    def events(self, name):
        with self.cv:
            return [x for x in self.msgs if x is not None and x.get("method") == name]


MEASURE_JS = """(() => {
  const svgs = Array.from(document.querySelectorAll('svg')).map(s => {
    const r = s.getBoundingClientRect();
    return {id: s.id, cls: s.getAttribute('class') || '', w: r.width, h: r.height, n: s.childElementCount};
  });
  return JSON.stringify({svgs, height: document.documentElement.scrollHeight,
                         width: document.documentElement.scrollWidth,
                         notes: (document.getElementById('notes') || {}).textContent || ''});
})()"""

DECODE_JS = """(async () => {
  const hrefs = Array.from(document.querySelectorAll('svg image')).map(i => i.getAttribute('href'));
  const out = [];
  for (const h of hrefs) {
    const img = new Image();
    img.src = h;
    try { await img.decode(); out.push({ok: true, w: img.naturalWidth, h: img.naturalHeight}); }
    catch (e) { out.push({ok: false, err: String(e)}); }
  }
  return JSON.stringify(out);
})()"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--chromium", default="")
    ap.add_argument("--html", required=True)
    ap.add_argument("--screenshot", required=True)
    ap.add_argument("--width", type=int, default=1040)
    ap.add_argument("--min-plots", type=int, default=1)
    ap.add_argument("--min-frames", type=int, default=0)
    ap.add_argument("--scale", type=float, default=1.0, help="screenshot scale (0.5 = half size)")
    ap.add_argument("--max-height", type=int, default=16000, help="screenshot at most this many CSS pixels")
    ap.add_argument("--parts", type=int, default=0, help="also save the page in slices this tall (for a person)")
    ap.add_argument("--expect-notes", action="store_true", help="the page must show a notes box")
    a = ap.parse_args()
    exe = a.chromium or shutil.which("chromium") or shutil.which("chromium-browser")
    if not exe or not os.path.exists(exe):
        print("SKIP: chromium not found (apt-get install chromium)")
        return 77
    page = os.path.abspath(a.html)
    url = "file://" + page
    profile = tempfile.mkdtemp(prefix="lrnav-report-chromium-")
    to_r, to_w = os.pipe()      # we write commands, Chromium reads them on fd 3
    from_r, from_w = os.pipe()  # Chromium writes replies on fd 4

    # Chromium's pipe is fds 3 (commands in) and 4 (replies out). Move our ends above 4
    # first so dup2 never hits itself; dup2 makes the copies inheritable, every other fd
    # Python opened is not (PEP 446), so close_fds=False leaks nothing else.
    low = []
    hi_r, hi_w = os.dup(to_r), os.dup(from_w)
    while min(hi_r, hi_w) <= 4:
        low += [hi_r, hi_w]
        hi_r, hi_w = os.dup(hi_r), os.dup(hi_w)
    for fd in low:
        os.close(fd)

    def child_fds():
        os.dup2(hi_r, 3)
        os.dup2(hi_w, 4)

    args = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--user-data-dir=" + profile, "--remote-debugging-pipe",
            "--hide-scrollbars", "about:blank"]
    failures = []
    errlog = tempfile.TemporaryFile()
    proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=errlog,
                            preexec_fn=child_fds, close_fds=False)
    for fd in (to_r, from_w, hi_r, hi_w):
        os.close(fd)
    try:
        cdp = Pipe(proc, to_w, from_r)
        target = cdp.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        sid = cdp.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for m in ("Network.enable", "Page.enable", "Log.enable", "Runtime.enable"):
            cdp.send(m, session=sid)
        cdp.send("Emulation.setDeviceMetricsOverride",
                 {"width": a.width, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session=sid)
        cdp.send("Page.navigate", {"url": url}, session=sid)
        cdp.wait_event("Page.loadEventFired", timeout=60)
        m = json.loads(cdp.send("Runtime.evaluate", {"expression": MEASURE_JS, "returnByValue": True},
                                session=sid)["result"]["value"])
        svgs = m["svgs"]
        plots = [s for s in svgs if "plot" in s["cls"].split()]
        frames = [s for s in svgs if "frame" in s["cls"].split()]
        print(f"page {m['width']}x{m['height']} px, {len(svgs)} svg ({len(plots)} plots, {len(frames)} frames)")
        for s in svgs:
            if not (s["w"] > 0 and s["h"] > 0):
                failures.append(f"svg #{s['id'] or '?'} ({s['cls']}) has size {s['w']}x{s['h']}")
            if s["n"] == 0:
                failures.append(f"svg #{s['id'] or '?'} is empty")
        if len(plots) < a.min_plots:
            failures.append(f"{len(plots)} plots rendered, expected at least {a.min_plots}")
        if len(frames) < a.min_frames:
            failures.append(f"{len(frames)} frame tiles rendered, expected at least {a.min_frames}")
        dec = json.loads(cdp.send("Runtime.evaluate", {"expression": DECODE_JS, "returnByValue": True,
                                                       "awaitPromise": True}, session=sid)["result"]["value"])
        bad = [d for d in dec if not d["ok"]]
        print(f"{len(dec)} inline images, {len(bad)} failed to decode")
        for d in bad:
            failures.append("inline image does not decode: " + d.get("err", ""))
        if a.expect_notes and not m["notes"]:
            failures.append("the page shows no notes box, but the input was damaged")
        h = max(100, min(int(m["height"]), a.max_height))
        shot = cdp.send("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True,
                                                   "clip": {"x": 0, "y": 0, "width": a.width, "height": h,
                                                            "scale": a.scale}},
                        session=sid, timeout=60)
        with open(a.screenshot, "wb") as fh:
            fh.write(base64.b64decode(shot["data"]))
        print(f"screenshot {a.screenshot} ({a.width}x{h})")
        for k, y in enumerate(range(0, h, a.parts) if a.parts > 0 else []):
            part = cdp.send("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True, "clip": {
                "x": 0, "y": y, "width": a.width, "height": min(a.parts, h - y), "scale": 1}}, session=sid, timeout=60)
            with open(a.screenshot[:-4] + f"-{k}.png", "wb") as fh:
                fh.write(base64.b64decode(part["data"]))
        time.sleep(0.2)  # let late network events arrive
        reqs = [e["params"]["request"]["url"] for e in cdp.events("Network.requestWillBeSent")]
        others = [u for u in reqs if u != url and not u.startswith("data:")]
        print(f"{len(reqs)} requests seen by the network domain ({len(others)} other than the page and data: URIs)")
        for u in others:
            failures.append("network request: " + u[:200])
        if url not in reqs:
            failures.append("the page's own load was not seen by the network domain: the check would be blind")
        for e in cdp.events("Log.entryAdded"):
            entry = e["params"]["entry"]
            text = entry.get("text", "")
            if entry.get("level") in ("error", "warning") or "Content Security Policy" in text:
                failures.append(f"console {entry.get('level')}: {text[:200]}")
        for e in cdp.events("Runtime.exceptionThrown"):
            failures.append("script exception: " + json.dumps(e["params"])[:200])
        try:
            cdp.send("Browser.close", timeout=10)
        except RuntimeError:
            pass
    except RuntimeError as e:
        failures.append(str(e))
    finally:
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        os.close(to_w)
        os.close(from_r)
        shutil.rmtree(profile, ignore_errors=True)
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
