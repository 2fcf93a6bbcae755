#!/usr/bin/env python3
"""Line plots as SVG with nothing but the Python standard library.

Why this exists: the README's figures (the transient's accelerations, deflection and hoist
histories) must be made again anywhere the project builds, and matplotlib is neither
installed nor installable here (no PyPI), nor wanted as a dependency. A time history needs
little: stacked panels sharing the time axis, several series per panel, "nice" ticks, a
grid, labels with units, a legend, marker lines. That is all this module draws.

The output is deterministic: the same figure gives a byte-identical SVG (no dates, no ids
from memory addresses, numbers written with fixed precision), so a regenerated figure
shows in `git diff` only when its data changed.

    from plot_svg import Series, Panel, Figure
    p = Panel([Series(t, a, "loose")], ylabel="a_z [m/s²]", title="S")
    Figure([p], xlabel="t [s]", title="Accelerations").write("out.svg")

Panels are laid out in a grid of `columns` columns (filled row by row); the panels of one
column share its x range, and only the bottom panel of a column labels the x axis.
"""
import math
from xml.sax.saxutils import escape

# Ten distinguishable colours (the usual "category10" set), used in order.
PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
           "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"]


def nice_step(span, target=5):
    """The step 1, 2 or 5 x 10^k nearest above span/target: about `target` intervals."""
    if not (span > 0) or not math.isfinite(span):
        return 1.0
    raw = span / target
    mag = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 5.0, 10.0):
        # a small tolerance so that span/target exactly on a nice value picks it
        if raw <= m * mag * (1 + 1e-9):
            return m * mag
    return 10.0 * mag


def nice_ticks(lo, hi, target=5, expand=True):
    """Tick values for [lo, hi]; with expand, the range grows to the enclosing ticks.

    Returns (ticks, lo, hi, step). Ticks are i*step for integers i, so they carry no
    accumulated round-off.
    """
    if hi < lo:
        lo, hi = hi, lo
    if hi == lo:
        pad = abs(lo) * 0.1 if lo != 0 else 1.0
        lo, hi = lo - pad, hi + pad
    step = nice_step(hi - lo, target)
    eps = 1e-9 * step
    i0 = math.floor((lo + eps) / step) if expand else math.ceil((lo - eps) / step)
    i1 = math.ceil((hi - eps) / step) if expand else math.floor((hi + eps) / step)
    ticks = [i * step for i in range(i0, i1 + 1)]
    if expand:
        lo, hi = i0 * step, i1 * step
    return ticks, lo, hi, step


def format_tick(value, step):
    """A tick label with as many decimals as the step needs ("0.5", "10", "0.015")."""
    if value == 0 or abs(value) < 1e-12 * step:
        value = 0.0  # no "-0"
    big = max(abs(value), step)
    if step < 1e-4 or big >= 1e6:
        return "%g" % value
    decimals = max(0, -int(math.floor(math.log10(step) + 1e-9)))
    return "%.*f" % (decimals, value)


def decimate(xs, ys, x0, x1, columns):
    """Keeps, per pixel column of [x0, x1], the first, lowest, highest and last point.

    A polyline with many more points than pixels looks the same drawn this way, and every
    peak survives (a plain every-n-th sampling would cut the tops off the accelerations).
    Points outside [x0, x1] are dropped. Order along x is kept.
    """
    n = len(xs)
    if n <= 4 * columns or x1 <= x0:
        return [(x, y) for x, y in zip(xs, ys) if x0 <= x <= x1]
    out = []
    col, bucket = None, []

    def flush():
        if not bucket:
            return
        lo = min(bucket, key=lambda p: p[1])
        hi = max(bucket, key=lambda p: p[1])
        keep = sorted({bucket[0], lo, hi, bucket[-1]}, key=lambda p: p[2])
        out.extend((p[0], p[1]) for p in keep)

    for i in range(n):
        x = xs[i]
        if x < x0 or x > x1:
            continue
        c = min(columns - 1, int((x - x0) / (x1 - x0) * columns))
        if c != col:
            flush()
            col, bucket = c, []
        bucket.append((x, ys[i], i))
    flush()
    return out


class Series:
    """One line: x and y values (equal length), a legend label, optional style."""

    def __init__(self, x, y, label=None, color=None, width=1.2, dash=None):
        if len(x) != len(y):
            raise ValueError("series %r: %d x values, %d y values" % (label, len(x), len(y)))
        self.x, self.y = list(x), list(y)
        self.label, self.color, self.width, self.dash = label, color, width, dash


class Panel:
    """One plot area: series, a y label, a title, marker lines, optional y range.

    hlines and vlines are lists of (value, label) or (value, label, color); a label may be
    None. ylim = (lo, hi) fixes the range (ticks inside it), else it fits the data.
    """

    def __init__(self, series, ylabel="", title="", hlines=(), vlines=(), ylim=None,
                 legend="upper right"):
        self.series = list(series)
        self.ylabel, self.title = ylabel, title
        self.hlines, self.vlines = list(hlines), list(vlines)
        self.ylim, self.legend = ylim, legend


def _marker(m):
    """(value, label, colour) of a marker line given as (value,), (value, label) or all three."""
    m = tuple(m)
    return m[0], (m[1] if len(m) > 1 else None), (m[2] if len(m) > 2 and m[2] else "#555555")


def _num(v):
    """A coordinate with 0.1 px precision and no trailing zeros: short and deterministic."""
    s = "%.1f" % v
    if s.endswith(".0"):
        s = s[:-2]
    return "0" if s == "-0" else s


class Figure:
    """Panels on a grid sharing x per column; `write` saves the SVG."""

    def __init__(self, panels, xlabel="", title="", columns=1, width=900,
                 panel_height=220, xlim=None, column_titles=None):
        self.panels = list(panels)
        self.xlabel, self.title = xlabel, title
        self.columns = max(1, columns)
        self.width, self.panel_height = width, panel_height
        self.xlim, self.column_titles = xlim, column_titles
        # margins around each plot area, in px
        self.left, self.right, self.top, self.bottom = 74, 18, 26, 22
        self.xaxis_room = 40  # below the bottom row: tick labels and x label

    # -- layout ---------------------------------------------------------------------------
    def _rows(self):
        return (len(self.panels) + self.columns - 1) // self.columns

    def _xrange(self, col):
        if self.xlim:
            return self.xlim
        xs = [x for k, p in enumerate(self.panels) if k % self.columns == col
              for s in p.series for x in s.x]
        xs = [x for x in xs if math.isfinite(x)]
        return (min(xs), max(xs)) if xs else (0.0, 1.0)

    def _yrange(self, panel):
        if panel.ylim:
            ticks, lo, hi, step = nice_ticks(panel.ylim[0], panel.ylim[1], expand=False)
            return ticks, panel.ylim[0], panel.ylim[1], step
        ys = [y for s in panel.series for y in s.y if math.isfinite(y)]
        ys += [h[0] for h in panel.hlines]
        if not ys:
            ys = [0.0, 1.0]
        return nice_ticks(min(ys), max(ys))

    # -- drawing --------------------------------------------------------------------------
    def to_svg(self):
        rows = self._rows()
        head = 34 if self.title else 8
        if self.column_titles:
            head += 20
        cell_w = self.width / self.columns
        cell_h = self.panel_height
        height = head + rows * cell_h + self.xaxis_room
        out = ['<?xml version="1.0" encoding="UTF-8"?>',
               '<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
               'viewBox="0 0 %d %d" font-family="DejaVu Sans, Helvetica, Arial, sans-serif">'
               % (self.width, height, self.width, height),
               '<rect width="100%" height="100%" fill="white"/>']
        if self.title:
            out.append('<text x="%s" y="22" font-size="16" text-anchor="middle" '
                       'font-weight="bold">%s</text>' % (_num(self.width / 2), escape(self.title)))
        if self.column_titles:
            for c, t in enumerate(self.column_titles[:self.columns]):
                cx = c * cell_w + self.left + (cell_w - self.left - self.right) / 2
                out.append('<text x="%s" y="%s" font-size="14" text-anchor="middle">%s</text>'
                           % (_num(cx), _num(head - 8), escape(t)))
        for k, panel in enumerate(self.panels):
            r, c = divmod(k, self.columns)
            x0 = c * cell_w + self.left
            y0 = head + r * cell_h + self.top
            w = cell_w - self.left - self.right
            h = cell_h - self.top - self.bottom
            bottom_of_column = (k + self.columns >= len(self.panels))
            out.extend(self._panel(panel, k, x0, y0, w, h, self._xrange(c), bottom_of_column))
        out.append('</svg>')
        return "\n".join(out) + "\n"

    def _panel(self, panel, index, x0, y0, w, h, xr, show_xlabels):
        xlo, xhi = xr
        xticks, _, _, xstep = nice_ticks(xlo, xhi, target=max(2, int(w / 90)), expand=False)
        yticks, ylo, yhi, ystep = self._yrange(panel)
        if xhi == xlo:
            xhi = xlo + 1.0
        if yhi == ylo:
            yhi = ylo + 1.0

        def px(x):
            return x0 + (x - xlo) / (xhi - xlo) * w

        def py(y):
            return y0 + h - (y - ylo) / (yhi - ylo) * h

        clip = "clip%d" % index
        o = ['<g>',
             '<clipPath id="%s"><rect x="%s" y="%s" width="%s" height="%s"/></clipPath>'
             % (clip, _num(x0), _num(y0), _num(w), _num(h))]
        # grid and ticks
        for t in xticks:
            X = _num(px(t))
            o.append('<line x1="%s" y1="%s" x2="%s" y2="%s" stroke="#e3e3e3" stroke-width="1"/>'
                     % (X, _num(y0), X, _num(y0 + h)))
            if show_xlabels:
                o.append('<text x="%s" y="%s" font-size="11" text-anchor="middle">%s</text>'
                         % (X, _num(y0 + h + 14), format_tick(t, xstep)))
        for t in yticks:
            Y = _num(py(t))
            o.append('<line x1="%s" y1="%s" x2="%s" y2="%s" stroke="#e3e3e3" stroke-width="1"/>'
                     % (_num(x0), Y, _num(x0 + w), Y))
            o.append('<text x="%s" y="%s" font-size="11" text-anchor="end">%s</text>'
                     % (_num(x0 - 5), _num(py(t) + 4), format_tick(t, ystep)))
        if ylo < 0 < yhi:
            Y = _num(py(0))
            o.append('<line x1="%s" y1="%s" x2="%s" y2="%s" stroke="#b0b0b0" stroke-width="1"/>'
                     % (_num(x0), Y, _num(x0 + w), Y))
        # marker lines
        for m in panel.hlines:
            v, label, color = _marker(m)
            Y = py(v)
            o.append('<line x1="%s" y1="%s" x2="%s" y2="%s" stroke="%s" stroke-width="1" '
                     'stroke-dasharray="6,3"/>' % (_num(x0), _num(Y), _num(x0 + w), _num(Y), color))
            if label:
                o.append('<text x="%s" y="%s" font-size="10" fill="%s">%s</text>'
                         % (_num(x0 + 4), _num(Y - 3), color, escape(label)))
        for m in panel.vlines:
            v, label, color = _marker(m)
            if not (xlo <= v <= xhi):
                continue
            X = px(v)
            o.append('<line x1="%s" y1="%s" x2="%s" y2="%s" stroke="%s" stroke-width="1" '
                     'stroke-dasharray="3,3"/>' % (_num(X), _num(y0), _num(X), _num(y0 + h), color))
            if label:
                o.append('<text x="%s" y="%s" font-size="10" fill="%s">%s</text>'
                         % (_num(X + 3), _num(y0 + 11), color, escape(label)))
        # the series, clipped to the plot area
        columns = max(1, int(round(w)))
        for j, s in enumerate(panel.series):
            color = s.color or PALETTE[j % len(PALETTE)]
            pts = decimate(s.x, s.y, xlo, xhi, columns)
            pts = [(x, y) for x, y in pts if math.isfinite(y)]
            if not pts:
                continue
            coords = " ".join("%s,%s" % (_num(px(x)), _num(py(y))) for x, y in pts)
            dash = ' stroke-dasharray="%s"' % s.dash if s.dash else ""
            o.append('<polyline clip-path="url(#%s)" fill="none" stroke="%s" stroke-width="%s" '
                     'stroke-linejoin="round"%s points="%s"/>'
                     % (clip, color, _num(s.width) if s.width >= 1 else "%.2f" % s.width, dash, coords))
        # frame, labels, title, legend
        o.append('<rect x="%s" y="%s" width="%s" height="%s" fill="none" stroke="#333333" '
                 'stroke-width="1"/>' % (_num(x0), _num(y0), _num(w), _num(h)))
        if panel.title:
            o.append('<text x="%s" y="%s" font-size="13" font-weight="bold">%s</text>'
                     % (_num(x0), _num(y0 - 7), escape(panel.title)))
        if panel.ylabel:
            cy = y0 + h / 2
            o.append('<text x="%s" y="%s" font-size="12" text-anchor="middle" '
                     'transform="rotate(-90 %s %s)">%s</text>'
                     % (_num(x0 - 56), _num(cy), _num(x0 - 56), _num(cy), escape(panel.ylabel)))
        if show_xlabels and self.xlabel:
            o.append('<text x="%s" y="%s" font-size="12" text-anchor="middle">%s</text>'
                     % (_num(x0 + w / 2), _num(y0 + h + 32), escape(self.xlabel)))
        o.extend(self._legend(panel, x0, y0, w, h))
        o.append('</g>')
        return o

    def _legend(self, panel, x0, y0, w, h):
        items = [(s.label, s.color or PALETTE[j % len(PALETTE)], s.dash)
                 for j, s in enumerate(panel.series) if s.label]
        if not items or panel.legend in (None, "none"):
            return []
        line_h = 15
        box_w = 34 + 6.2 * max(len(t) for t, _, _ in items)
        box_h = 6 + line_h * len(items)
        right = "right" in panel.legend
        upper = "upper" in panel.legend
        bx = x0 + w - box_w - 6 if right else x0 + 6
        by = y0 + 6 if upper else y0 + h - box_h - 6
        o = ['<rect x="%s" y="%s" width="%s" height="%s" fill="white" fill-opacity="0.85" '
             'stroke="#aaaaaa" stroke-width="0.8"/>' % (_num(bx), _num(by), _num(box_w), _num(box_h))]
        for i, (text, color, dash) in enumerate(items):
            ly = by + 3 + line_h * i + line_h / 2
            d = ' stroke-dasharray="%s"' % dash if dash else ""
            o.append('<line x1="%s" y1="%s" x2="%s" y2="%s" stroke="%s" stroke-width="2"%s/>'
                     % (_num(bx + 6), _num(ly), _num(bx + 26), _num(ly), color, d))
            o.append('<text x="%s" y="%s" font-size="11">%s</text>'
                     % (_num(bx + 30), _num(ly + 4), escape(text)))
        return o

    def write(self, path):
        # newline="\n": the same bytes on every platform
        with open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(self.to_svg())


if __name__ == "__main__":
    # A self-demonstration: python3 scripts/plot_svg.py OUT.svg
    import sys
    t = [i * 0.001 for i in range(2001)]
    a = [math.exp(-0.5 * x) * math.sin(2 * math.pi * 3.8 * x) for x in t]
    b = [0.5 * math.exp(-0.3 * x) * math.sin(2 * math.pi * 7.5 * x) for x in t]
    fig = Figure([Panel([Series(t, a, "3.8 Hz"), Series(t, b, "7.5 Hz")],
                        ylabel="a [m/s²]", title="demo", vlines=[(0.5, "event")])],
                 xlabel="t [s]", title="plot_svg demo")
    fig.write(sys.argv[1] if len(sys.argv) > 1 else "demo.svg")
