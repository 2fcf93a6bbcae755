#!/usr/bin/env python3
"""Checks that every file in an output folder is whole: prints one line per defect and
exits 1 if there is any. Used by tests/test_kill_outputs.sh after killing a run.

Whole means: no temporary or work file (NAME.tmp-XXXXXX, .NAME.partial-PID) inside the
folder; .json parses; .csv has a header and every data row has the header's number of
fields, and ends with a line end; .vtu/.pvd parse as XML; .html ends with </html>."""
import json, os, re, sys
import xml.etree.ElementTree as ET

def check_csv(path):
    with open(path, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n"):
        return "does not end with a line end"
    lines = [l for l in data.decode("utf-8").split("\n")[:-1] if not l.startswith("#")]
    if not lines:
        return "no header"
    n = lines[0].count(",") + 1
    for i, l in enumerate(lines[1:], 2):
        if l.count(",") + 1 != n:
            return "row %d has %d fields, the header %d" % (i, l.count(",") + 1, n)
    return None

def check(path):
    name = os.path.basename(path)
    if re.search(r"\.tmp-[A-Za-z0-9]{6}$", name) or ".partial-" in name:
        return "a temporary left in the output folder"
    try:
        if name.endswith(".json"):
            json.load(open(path))
        elif name.endswith(".csv"):
            return check_csv(path)
        elif name.endswith(".vtu") or name.endswith(".pvd"):
            ET.parse(path)
        elif name.endswith(".html"):
            if not open(path, "rb").read().rstrip().endswith(b"</html>"):
                return "does not end with </html>"
    except Exception as e:   # a parse error is the defect reported
        return "does not parse: %s" % e
    return None

bad = 0
for root, dirs, files in os.walk(sys.argv[1]):
    for d in dirs:
        if ".partial-" in d:
            print("%s: a work folder inside the output folder" % os.path.join(root, d)); bad += 1
    for f in files:
        why = check(os.path.join(root, f))
        if why:
            print("%s: %s" % (os.path.join(root, f), why)); bad += 1
sys.exit(1 if bad else 0)
