#!/usr/bin/env bash
# scripts/plot_svg.py, the dependency-free SVG plotter behind docs/figures: on synthetic
# data whose answers are known by hand, its SVG is well-formed XML with one polyline per
# series, the tick labels are the 1-2-5 "nice" numbers of the range, a peak survives the
# min/max decimation, text is escaped, and the same input gives byte-identical output
# (in two processes with different hash seeds).
source tests/lib.sh
plan 13
D="$TESTS_OUT/plot_svg"
rm -rf "$D"; mkdir -p "$D"

if ! command -v python3 >/dev/null 2>&1; then
  for i in $(seq 13); do skip "plot_svg_$i python3 missing"; done
  exit 0
fi

# The figure: panel 1 has two series on x in [0, 2] with y in [-3.7, 12.2] and a marker
# line at x = 0.5; panel 2 has one series of 40,001 points, all 0 but one spike of 10 at
# x = 1.2345, and a label with XML's special characters.
cat >"$D/make.py" <<'EOF'
import sys
sys.path.insert(0, "scripts")
from plot_svg import Figure, Panel, Series
n = 2001
x = [2.0 * i / (n - 1) for i in range(n)]
lo = [-3.7 + 15.9 * (i / (n - 1)) ** 2 for i in range(n)]
hi = [12.2 - 15.9 * (i / (n - 1)) for i in range(n)]
m = 40001
xs = [2.0 * i / (m - 1) for i in range(m)]
ys = [0.0] * m
ys[24690] = 10.0                                     # x = 1.2345
p1 = Panel([Series(x, lo, "rising"), Series(x, hi, "falling")], ylabel="a [m/s²]",
           title="first", vlines=[(0.5, "lift-off")])
p2 = Panel([Series(xs, ys, "spike a<b & c")], ylabel="u [mm]", title="second")
Figure([p1, p2], xlabel="t [s]", title="synthetic", width=800).write(sys.argv[1])
EOF

# Facts about an SVG, one "key value" a line: parse, polylines, tick labels by panel.
cat >"$D/facts.py" <<'EOF'
import sys, xml.etree.ElementTree as ET
ns = "{http://www.w3.org/2000/svg}"
try:
    root = ET.parse(sys.argv[1]).getroot()
except ET.ParseError as e:
    print("parse error", e); sys.exit(0)
print("parse ok")
print("root", root.tag == ns + "svg")
groups = root.findall(ns + "g")
print("panels", len(groups))
print("polylines", len(list(root.iter(ns + "polyline"))))
for k, g in enumerate(groups):
    texts = g.findall(ns + "text")
    y = [t.text for t in texts if t.get("text-anchor") == "end"]
    x = [t.text for t in texts if t.get("text-anchor") == "middle" and t.get("font-size") == "11"]
    print("yticks%d %s" % (k, " ".join(y)))
    print("xticks%d %s" % (k, " ".join(x)))
    print("labels%d %s" % (k, "|".join(t.text for t in texts if t.get("font-size") == "11"
                                        and t.get("text-anchor") is None)))
    print("dashed%d %d" % (k, sum(1 for l in g.findall(ns + "line")
                                  if l.get("stroke-dasharray") == "3,3")))
# panel 2: the plot frame's top edge and the topmost point of its polyline (px)
g = groups[1]
frame = [r for r in g.findall(ns + "rect") if r.get("fill") == "none"][0]
pts = [tuple(map(float, p.split(","))) for p in g.find(ns + "polyline").get("points").split()]
top = min(pts, key=lambda p: p[1])
x0, w = float(frame.get("x")), float(frame.get("width"))
print("spike_at_top", abs(top[1] - float(frame.get("y"))) < 0.051)
print("spike_x", round((top[0] - x0) / w * 2.0, 3))
print("points2", len(pts), "width", int(w))
EOF

python3 "$D/make.py" "$D/a.svg" 2>"$D/make.err"; rc=$?
check plot_svg_runs test "$rc" -eq 0 -a -s "$D/a.svg"
python3 "$D/facts.py" "$D/a.svg" >"$D/facts.txt" 2>&1
fact() { sed -n "s/^$1 //p" "$D/facts.txt"; }
check plot_svg_well_formed_xml test "$(fact parse)" = ok
check plot_svg_root_is_svg test "$(fact root)" = True
check plot_svg_one_polyline_per_series test "$(fact polylines)" = 3
# 1-2-5 ticks, worked by hand: [-3.7, 12.2] / 5 = 3.18 -> step 5, range grown to [-5, 15];
# x in [0, 2] over an 800 px figure (about 7 intervals wanted) -> 0.286 -> step 0.5
check plot_svg_nice_y_ticks test "$(fact yticks0)" = "-5 0 5 10 15"
# the spike panel: [0, 10] / 5 = 2 exactly -> step 2 (not 2.5, nor 5)
check plot_svg_nice_y_ticks_on_a_step test "$(fact yticks1)" = "0 2 4 6 8 10"
check plot_svg_nice_x_ticks test "$(fact xticks1)" = "0.0 0.5 1.0 1.5 2.0"
check plot_svg_x_labels_only_on_bottom_panel test -z "$(fact xticks0)"
check plot_svg_marker_line test "$(fact dashed0)" = 1
check plot_svg_legend_escaped test "$(fact labels1)" = "spike a<b & c"
# 40,001 points decimated to min/max per pixel column: few points, the spike still on top
pts=$(fact points2 | awk '{ print $1 }'); w=$(fact points2 | awk '{ print $3 }')
check plot_svg_decimated_keeps_peak bash -c "[ '$(fact spike_at_top)' = True ] && [ '$(fact spike_x)' = 1.234 -o '$(fact spike_x)' = 1.235 -o '$(fact spike_x)' = 1.233 ] && [ $pts -le $((4 * w + 4)) ]"
PYTHONHASHSEED=1 python3 "$D/make.py" "$D/b.svg" 2>/dev/null
PYTHONHASHSEED=2 python3 "$D/make.py" "$D/c.svg" 2>/dev/null
check plot_svg_deterministic bash -c "cmp -s '$D/a.svg' '$D/b.svg' && cmp -s '$D/b.svg' '$D/c.svg'"
# a series whose x and y differ in length is refused, not drawn
python3 -c 'import sys; sys.path.insert(0, "scripts"); from plot_svg import Series
try:
    Series([0, 1, 2], [0, 1]); sys.exit(1)
except ValueError as e:
    sys.exit(0 if "3 x values, 2 y values" in str(e) else 1)' 2>/dev/null
check plot_svg_refuses_unequal_series test $? -eq 0
