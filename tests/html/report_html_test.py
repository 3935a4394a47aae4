#!/usr/bin/env python3
"""report.html of a short run, opened in headless Chromium.

Usage: report_html_test.py GLEANMER_VP WORK_DIR

Runs `gleanmer-vp run --scenario room --frames 2 --out WORK_DIR/run`, then loads report.html in
headless Chromium twice (--dump-dom and --screenshot) and checks that the page logs no console
message or uncaught error, refers to nothing outside itself, has its charts in the DOM, renders
(the screenshot has the charts' colours, not one blank colour), and shows the numbers of
report.json (fps, construction mW, map KB) formatted as report.md formats them.

Exits 77 (ctest SKIP_RETURN_CODE) when Chromium is not installed. Python standard library only.
"""
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SKIP = 77


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def run(cmd, timeout):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        fail("timed out after %d s: %s" % (timeout, " ".join(cmd)))


def png_colours(path):
    """Distinct RGB colours of an 8-bit RGB/RGBA PNG (non-interlaced), decoded with zlib."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + " is no PNG")
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                fail("unexpected PNG format: depth %d colour type %d" % (depth, ctype))
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    bpp = 4 if ctype == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * bpp
    prev = bytearray(stride)
    colours = {}
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(0, stride, bpp):
            rgb = bytes(line[x:x + 3])
            colours[rgb] = colours.get(rgb, 0) + 1
        prev = line
    return colours, width * height


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    vp, work = sys.argv[1], sys.argv[2]
    browser = chromium()
    if not browser:
        print("SKIP: chromium is not installed (Debian package 'chromium'; scripts/setup installs "
              "it): report.html was not opened in a browser")
        return SKIP
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "run")
    r = run([vp, "run", "--scenario", "room", "--frames", "2", "--out", out], 300)
    if r.returncode != 0:
        fail("gleanmer-vp run exited %d:\n%s" % (r.returncode, r.stderr[-2000:]))
    page = os.path.join(out, "report.html")
    if not os.path.isfile(page):
        fail("no report.html beside report.md")
    report = json.load(open(os.path.join(out, "report.json")))

    profile = tempfile.mkdtemp(prefix="chromium-", dir=work)
    base = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
            "--no-first-run", "--user-data-dir=" + profile]
    url = "file://" + os.path.abspath(page)
    dom = run(base + ["--dump-dom", url], 120)
    if dom.returncode != 0:
        fail("chromium --dump-dom exited %d:\n%s" % (dom.returncode, dom.stderr[-2000:]))
    shot = os.path.join(work, "report.png")
    scr = run(base + ["--window-size=1280,2600", "--hide-scrollbars", "--screenshot=" + shot,
                      url], 120)
    if scr.returncode != 0 or not os.path.isfile(shot):
        fail("chromium --screenshot failed (%d):\n%s" % (scr.returncode, scr.stderr[-2000:]))

    # No console output at all: the page has no scripts, so any message is an error.
    for log in (dom.stderr, scr.stderr):
        for line in log.splitlines():
            if "Uncaught" in line or "CONSOLE" in line:
                fail("console message while loading report.html: " + line)
    html = dom.stdout
    if re.search(r"<script|<link|<iframe|(src|href)=\"(https?:|//)", html):
        fail("report.html refers to something outside itself")

    svgs = html.count("<svg")
    if svgs < 3:
        fail("%d <svg> elements in the DOM; expected the power, frame time and cache plots" % svgs)
    for caption in ("power per engine", "per-frame construction time", "cache hit rate"):
        if "<figcaption>%s</figcaption>" % caption not in html:
            fail("no figure '%s' in the DOM" % caption)

    colours, pixels = png_colours(shot)
    common = max(colours.values())
    if len(colours) < 16 or common > 0.995 * pixels:
        fail("the screenshot looks blank: %d colours, the commonest on %d of %d pixels"
             % (len(colours), common, pixels))
    for name, rgb in (("blue", b"\x1f\x77\xb4"), ("orange", b"\xff\x7f\x0e")):
        if colours.get(rgb, 0) < 50:
            fail("the charts' %s bars are not on the screenshot" % name)

    expected = {
        "fps": "%.1f fps" % report["throughput"]["fps"],
        "construction mW": "%.3f (" % report["power"]["construction"]["average_mw"],
        "query mW": "%.3f (" % report["power"]["query"]["average_mw"],
        "map KB": "%.1f KB" % (report["map"]["buffer_bytes"] / 1024),
        "frames": "%d frames" % report["throughput"]["frames"],
    }
    cells = [re.sub(r"<[^>]+>", "", c) for c in re.findall(r"<td[^>]*>(.*?)</td>", html)]
    for what, text in expected.items():
        if not any(c.startswith(text) for c in cells):
            fail("%s: no table cell starts with '%s' (report.json)" % (what, text))
    print("report.html: %d svg, %d colours on the screenshot, numbers as report.json (%s)"
          % (svgs, len(colours), ", ".join(expected.values())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
