#!/usr/bin/env python3
"""Checks one report page as headless Chromium left it (tests/test_report_browser.sh).

    report_page_check.py DOM.html SHOT.png CONSOLE.log MIN_PLOTS

DOM.html is Chromium's --dump-dom after load, SHOT.png its --screenshot, CONSOLE.log its
stderr with --enable-logging=stderr. Prints one line per fault and exits 1 if there is any:
  - fewer than MIN_PLOTS <svg class="plot"> elements;
  - a plot without a drawn series: a <path class="series"> whose d has two points or more
    and only finite coordinates;
  - the page's own script did not report every plot drawn ("N of N plots drawn");
  - the console shows a script error ("Uncaught ..." or a CONSOLE line at error level);
  - the screenshot is blank: under 1 % of its pixels differ from white, or none has the
    colour of the first series (#1f77b4), so the SVG lines did not paint.
The PNG is decoded here with zlib (8-bit RGB or RGBA, every filter type), since neither
PIL nor numpy is installed.
"""
import re
import struct
import sys
import zlib
from html.parser import HTMLParser


class Plots(HTMLParser):
    def __init__(self):
        super().__init__()
        self.plots, self.depth, self.count_text, self.in_count = [], 0, "", False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "svg" and "plot" in (a.get("class") or "").split():
            self.plots.append(0)
        elif tag == "path" and self.plots and "series" in (a.get("class") or "").split():
            d = a.get("d") or ""
            nums = re.findall(r"[-+0-9.eE]+|nan|inf", d, re.I)
            finite = all(re.fullmatch(r"[-+]?[0-9.]+([eE][-+]?[0-9]+)?", n) for n in nums)
            if finite and len(nums) >= 4 and "L" in d:
                self.plots[-1] += 1
        if a.get("id") == "plotcount":
            self.in_count = True

    def handle_endtag(self, tag):
        if tag == "p":
            self.in_count = False

    def handle_data(self, data):
        if self.in_count:
            self.count_text += data


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    return a if pa <= pb and pa <= pc else (b if pb <= pc else c)


def png_pixels(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            if depth != 8 or ctype not in (2, 6):
                raise ValueError("PNG colour type %d depth %d not handled" % (ctype, depth))
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif f == 4: line[i] = (line[i] + paeth(a, b, c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def main():
    dom, shot, log, min_plots = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    faults = []
    p = Plots()
    p.feed(open(dom, encoding="utf-8", errors="replace").read())
    if len(p.plots) < min_plots:
        faults.append("%d plots, at least %d expected" % (len(p.plots), min_plots))
    for i, n in enumerate(p.plots):
        if n == 0:
            faults.append("plot %d has no drawn series" % (i + 1))
    want = "%d of %d plots drawn" % (len(p.plots), len(p.plots))
    if p.count_text.strip() != want:
        faults.append("the page's script says '%s', not '%s'" % (p.count_text.strip(), want))
    for line in open(log, encoding="utf-8", errors="replace"):
        if "Uncaught" in line or re.search(r":(ERROR|FATAL):CONSOLE", line):
            faults.append("console: " + line.strip()[:200])
    w, h, bpp, rows = png_pixels(shot)
    inked = blue = 0
    for r in rows:
        for x in range(0, w * bpp, bpp * 2):          # every other pixel: enough, and quick
            px = r[x:x + 3]
            if px != b"\xff\xff\xff":
                inked += 1
            if px[2] - px[0] > 40 and px[2] - px[1] > 15:   # #1f77b4, alone or blended with white
                blue += 1
    total = h * ((w + 1) // 2)
    if inked < 0.01 * total:
        faults.append("screenshot %dx%d nearly blank: %.3f %% inked" % (w, h, 100.0 * inked / total))
    if blue == 0:
        faults.append("screenshot has no pixel of the first series' blue (#1f77b4)")
    for f in faults:
        print(f)
    print("%d plots, %d inked pixels, %d series-coloured" % (len(p.plots), inked, blue))
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main())
