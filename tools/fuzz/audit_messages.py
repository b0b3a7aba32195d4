#!/usr/bin/python3
"""Does every input error name its place? Reads the messages a fuzz run recorded
(STYLECOST_FUZZ_MESSAGES_DIR=DIR tools/fuzz/fuzz.sh ...: DIR/TARGET.txt, one message per line)
and counts, per target, the distinct messages (numbers and quoted input folded) and those that
name the file but neither a line nor a field.

Usage: tools/fuzz/audit_messages.py DIR [--json OUT] [--examples N]

A message names its place when, after the file name, it gives
  - a line ("FILE:12: ...", "... at line 3, column 7", "FILE:LOG_LINE: ..."), or
  - a field ("FILE: weights[2]: ...", "FILE: T: ...", "FILE: geom 'x' ...": a key path, a JSON
    field or an MJCF element), or
  - a whole-file reason that has no smaller place (empty file, not a regular file, too large,
    file not found, cannot open, is a directory).
"""
import argparse
import collections
import json
import os
import re
import sys

WHOLE_FILE = re.compile(
    r"(file not found|cannot open|is a directory|expected a regular file|bytes; input files may "
    r"have at most|more than \d+ MiB|is empty|empty file|not a stylecost|expected a JSON object|"
    r"expected a mapping \(the document|holds no|cannot read file|the model has no joints|"
    r"root element not found|Unrecognized XML model type)", re.I)
LINE = re.compile(r"(:\d+:|\b[Ll]ine \d+|\bLine number=\d+|\bline ?= ?\d+|\bat byte \d+|\bcolumn \d+)")
NAMED = re.compile(r"(missing field '[^']+'|missing key '[^']+')")
# "PATH: field: ..." where field is a key path (a.b[3].c), possibly quoted.
FIELD = re.compile(r"^[^ ]*?\.(?:json|jsonl|yaml|yml|xml|txt|http)\S*: (?:\"[^\"]+\"|'[^']+'|"
                   r"[A-Za-z_][\w.\-]*(?:\[\d+\])*(?:\.[\w\-]+(?:\[\d+\])*)*|\(document\)|"
                   r"(?:body|geom|joint|site|mesh|material|texture|element|attribute|query|request)"
                   r"\b[^:]*):")


def place(msg):
    if LINE.search(msg):
        return "line"
    if FIELD.search(msg) or NAMED.search(msg):
        return "field"
    if WHOLE_FILE.search(msg):
        return "file"
    return None


def fold(msg):
    """The message's shape: numbers and quoted input replaced, paths cut to their name."""
    m = re.sub(r"/[^ :]*/", "", msg)
    m = re.sub(r"'[^']*'", "'…'", m)
    m = re.sub(r"\"[^\"]*\"", "\"…\"", m)
    return re.sub(r"-?\d+(\.\d+)?(e[-+]?\d+)?", "N", m)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--json", default="")
    ap.add_argument("--examples", type=int, default=5)
    a = ap.parse_args()
    report = {"targets": {}, "messages": 0, "distinct": 0, "without_place": 0,
              "distinct_without_place": 0}
    for name in sorted(os.listdir(a.dir)):
        if not name.endswith(".txt"):
            continue
        target = name[:-4]
        total, shapes, missing, missing_shapes = 0, set(), 0, collections.Counter()
        with open(os.path.join(a.dir, name), errors="replace") as f:
            for line in f:
                msg = line.rstrip("\n")
                if not msg:
                    continue
                total += 1
                shape = fold(msg)
                shapes.add(shape)
                if place(msg) is None:
                    missing += 1
                    missing_shapes[shape] += 1
        report["targets"][target] = {
            "messages": total, "distinct": len(shapes), "without_place": missing,
            "distinct_without_place": len(missing_shapes),
            "examples": [s for s, _ in missing_shapes.most_common(a.examples)]}
        for k in ("messages", "distinct", "without_place", "distinct_without_place"):
            report[k] += report["targets"][target][k]
        print("%-11s %9d messages, %6d distinct; without a line or field: %d (%d distinct)" %
              (target, total, len(shapes), missing, len(missing_shapes)))
        for s in report["targets"][target]["examples"]:
            print("    " + s[:200])
    print("all: %d messages, %d distinct, %d without a place (%d distinct)" %
          (report["messages"], report["distinct"], report["without_place"],
           report["distinct_without_place"]))
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(report, f, indent=1)
        os.replace(a.json + ".tmp", a.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
