#!/usr/bin/env python3
"""Fidelity over seeds: runs an experiment (default experiments/paper.yaml) once per seed and
tabulates, per seed, what the paper reports:
  - Study 1: each learned cost against SSD on the style rating (one-sided Wilcoxon, Holm), and
    the forced choice (fraction choosing it, against SSD's);
  - the hesitant featurized weights: velocity weights lower early than late (mean of the first
    half of the steps < mean of the second half);
  - w_happy, w_sad: the paper's signs on height and orientation (happy -, +; sad +, -);
  - held-out preference accuracy of every learned cost.
Writes OUT/paper_seeds.json and OUT/paper_seeds.md; each seed's run is OUT/seedK/.

Usage: tools/analyses/paper_seeds.py [--seeds 5] [--first 1] [--experiment FILE] [-o DIR] [--bin PATH]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER_SIGNS = {"happy": {"height": -1, "orientation": 1}, "sad": {"height": 1, "orientation": -1}}


def with_seed(text, seed):
    if re.search(r"^seed:.*$", text, flags=re.M):
        return re.sub(r"^seed:.*$", "seed: %d" % seed, text, count=1, flags=re.M)
    return text + "\nseed: %d\n" % seed


def analyse(run):
    stats = json.load(open(os.path.join(run, "stats.json")))
    metrics = json.load(open(os.path.join(run, "metrics.json")))
    out = {"study1": [], "accuracy": [], "weights": {}, "plans": metrics.get("plans")}
    choice = {(r["style"], r["cost"]): r["fraction"] for r in metrics["study1"]["forced_choice"]}
    for t in stats["tests"]:
        if t["study"] != 1 or t["measure"] != "style rating":
            continue
        out["study1"].append({
            "style": t["style"], "cost": t["cost"], "mean_difference": t["mean_difference"],
            "p_holm": t["p_holm"], "significant": bool(t["significant_0.05"]),
            "beats_ssd": bool(t["significant_0.05"]) and t["mean_difference"] > 0,
            "chosen": choice.get((t["style"], t["cost"])),
            "ssd_chosen": choice.get((t["style"], "ssd"))})
    for l in metrics["learning"]:
        out["accuracy"].append({"style": l["style"], "cost": l["cost"],
                                "heldout_accuracy": l["heldout_accuracy"]})
    costs = os.path.join(run, "costs")
    for f in sorted(os.listdir(costs)):
        if not f.endswith("_featurized.cost.json"):
            continue
        c = json.load(open(os.path.join(costs, f)))
        out["weights"][c["style"]] = dict(zip(c["weight_labels"], c["weights"]))
    checks = {}
    for style, signs in PAPER_SIGNS.items():
        if style in out["weights"]:
            w = out["weights"][style]
            checks[style + "_signs"] = all((w[k] > 0) == (s > 0) for k, s in signs.items())
    if "hesitant" in out["weights"]:
        v = [x for k, x in out["weights"]["hesitant"].items() if k.startswith("velocity[")]
        if v:
            h = len(v) // 2
            early, late = sum(v[:h]) / h, sum(v[len(v) - h:]) / h
            checks["hesitant_velocity_early_below_late"] = early < late
            checks["hesitant_velocity_early_mean"] = early
            checks["hesitant_velocity_late_mean"] = late
    out["checks"] = checks
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--first", type=int, default=1)
    ap.add_argument("--experiment", default=os.path.join(ROOT, "experiments", "paper.yaml"))
    ap.add_argument("-o", "--out", default=os.path.join(ROOT, "out", "paper-seeds"))
    ap.add_argument("--bin", default=os.path.join(
        os.environ.get("STYLECOST_BUILD_DIR", os.path.join(ROOT, "build")), "tools", "stylecost"))
    a = ap.parse_args()
    if a.seeds < 1:
        sys.exit("--seeds: expected at least 1")
    text = open(a.experiment).read()
    os.makedirs(a.out, exist_ok=True)
    seeds, t0 = [], time.time()
    for k in range(a.first, a.first + a.seeds):
        run = os.path.join(a.out, "seed%d" % k)
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", dir=a.out, delete=False) as f:
            f.write(with_seed(text, k))
            path = f.name
        s = time.time()
        try:
            # Exit 1: some held-out plan failed (its SSD motion stands in); the run is complete.
            code = subprocess.run([a.bin, "run", path, "-q", "-o", run]).returncode
        finally:
            os.unlink(path)
        if code not in (0, 1):
            sys.exit("seed %d: stylecost run exited %d" % (k, code))
        r = analyse(run)
        r["seed"], r["seconds"] = k, time.time() - s
        seeds.append(r)
        print("seed %d: %.1f s" % (k, r["seconds"]), file=sys.stderr, flush=True)
    summary = {"experiment": a.experiment, "seeds": [r["seed"] for r in seeds],
               "wall_s": time.time() - t0, "runs": seeds}
    # How often each claim holds.
    beats = {}
    for r in seeds:
        for t in r["study1"]:
            beats.setdefault((t["style"], t["cost"]), []).append(t["beats_ssd"])
    summary["beats_ssd"] = [{"style": s, "cost": c, "seeds": sum(v), "of": len(v)}
                            for (s, c), v in sorted(beats.items())]
    checks = {}
    for r in seeds:
        for k, v in r["checks"].items():
            if isinstance(v, bool):
                checks.setdefault(k, []).append(v)
    summary["checks"] = {k: {"seeds": sum(v), "of": len(v)} for k, v in checks.items()}
    tmp = os.path.join(a.out, "paper_seeds.json.tmp")
    json.dump(summary, open(tmp, "w"), indent=1)
    os.replace(tmp, os.path.join(a.out, "paper_seeds.json"))
    md = ["# %s over %d seeds" % (os.path.basename(a.experiment), len(seeds)), "",
          "## Study 1: learned cost beats SSD on the style rating (Wilcoxon, Holm, 0.05)", "",
          "| style | cost | " + " | ".join("seed %d" % r["seed"] for r in seeds) + " | beats SSD |",
          "| --- | --- | " + " | ".join("---" for _ in seeds) + " | --- |"]
    for b in summary["beats_ssd"]:
        cells = []
        for r in seeds:
            t = [x for x in r["study1"] if x["style"] == b["style"] and x["cost"] == b["cost"]][0]
            cells.append("%+.2f%s" % (t["mean_difference"], "*" if t["beats_ssd"] else ""))
        md.append("| %s | %s | %s | %d of %d |" % (b["style"], b["cost"], " | ".join(cells),
                                                    b["seeds"], b["of"]))
    md += ["", "Cells: mean rating difference to SSD (7-point scale); * significant.", "",
           "## Held-out preference accuracy", "",
           "| style | cost | " + " | ".join("seed %d" % r["seed"] for r in seeds) + " |",
           "| --- | --- | " + " | ".join("---" for _ in seeds) + " |"]
    keys = sorted({(x["style"], x["cost"]) for r in seeds for x in r["accuracy"]})
    for s, c in keys:
        cells = ["%.2f" % [x for x in r["accuracy"] if x["style"] == s and x["cost"] == c][0][
            "heldout_accuracy"] for r in seeds]
        md.append("| %s | %s | %s |" % (s, c, " | ".join(cells)))
    md += ["", "Held-out plans that failed (the SSD motion stood in): " + ", ".join(
        "seed %d: %s" % (r["seed"], (r["plans"] or {}).get("failed", "?")) for r in seeds), "",
           "## The paper's weight patterns", "", "| check | " +
           " | ".join("seed %d" % r["seed"] for r in seeds) + " | holds |",
           "| --- | " + " | ".join("---" for _ in seeds) + " | --- |"]
    for k, v in summary["checks"].items():
        md.append("| %s | %s | %d of %d |" % (k, " | ".join(
            "yes" if r["checks"].get(k) else "no" for r in seeds), v["seeds"], v["of"]))
    md.append("")
    open(os.path.join(a.out, "paper_seeds.md"), "w").write("\n".join(md))
    print("\n".join(md))
    print("wrote %s/paper_seeds.json and paper_seeds.md (%.0f s)" % (a.out, summary["wall_s"]),
          file=sys.stderr)


if __name__ == "__main__":
    main()
