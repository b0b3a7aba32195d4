#!/usr/bin/python3
"""The paper's analysis against a maintained library (issue 28): experiments/paper.yaml, seed 1,
videos off; its stats.json's split-plot ANOVA of Study 1 (learn/runner/anova.h) recomputed from
the run's study1_ratings.csv with statsmodels' OLS (sequential fits, the same model: task,
participant, cost, style and their interactions) and scipy's F and studentized-range tails.
Agreement to 1e-8 (relative) on every sum of squares, F and p, and on Tukey's q; Tukey's p to
1e-7 (absolute: a numerical integral). Also: cost type is significant, as in the paper.

Usage: anova_statsmodels_test.py --stylecost BIN --work DIR
"""
import argparse
import json
import os
import subprocess

import numpy as np
import pandas as pd
import statsmodels.formula.api as smf
from scipy import stats


def close(a, b, rel=1e-8, what=""):
    assert abs(a - b) <= rel * max(1.0, abs(a), abs(b)), "%s: %r vs %r" % (what, a, b)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stylecost", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--experiment", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                          "..", "..", "experiments", "paper.yaml"))
    a = ap.parse_args()
    run = os.path.join(a.work, "paper_anova")
    r = subprocess.run([a.stylecost, "run", a.experiment, "-o", run, "--fresh", "--quiet", "--video", "off"],
                       capture_output=True, text=True)
    assert r.returncode in (0, 1), r.stdout + r.stderr  # 1: some plan failed, the run is complete
    st = json.load(open(os.path.join(run, "stats.json")))["anova_study1"]
    costs = json.load(open(os.path.join(run, "manifest.json")))["config"]["costs"]

    df = pd.read_csv(os.path.join(run, "study1_ratings.csv"))
    df = df[df.rated_style == df.group_style]
    cells = df.groupby(["participant", "task", "group_style", "cost"], as_index=False).rating.mean()
    cells = cells.rename(columns={"group_style": "style"})
    assert len(cells) == st["observations"], (len(cells), st["observations"])

    terms = ["C(task)", "C(participant)", "C(cost)", "C(style)", "C(task):C(cost)", "C(task):C(style)",
             "C(cost):C(style)", "C(task):C(cost):C(style)"]
    names = ["task", "participant", "cost", "style", "task x cost", "task x style", "cost x style",
             "task x cost x style"]
    fits = [smf.ols("rating ~ 1", cells).fit()]
    for k in range(len(terms)):
        fits.append(smf.ols("rating ~ " + " + ".join(terms[:k + 1]), cells).fit())
    ss = {n: fits[k].ssr - fits[k + 1].ssr for k, n in enumerate(names)}
    dfs = {n: int(round(fits[k + 1].df_model - fits[k].df_model)) for k, n in enumerate(names)}
    res_ss, res_df = fits[-1].ssr, int(round(fits[-1].df_resid))
    close(st["residual"]["ss"], res_ss, what="residual ss")
    assert st["residual"]["df"] == res_df, (st["residual"]["df"], res_df)
    close(st["participant_ss"]["ss"], ss["participant"], what="participant ss")
    for e in st["effects"]:
        n = e["effect"]
        assert e["df"] == dfs[n], (n, e["df"], dfs[n])
        close(e["ss"], ss[n], what=n + " ss")
        if n == "task":
            f = (ss[n] / dfs[n]) / (ss["participant"] / dfs["participant"])
            dfe = dfs["participant"]
        else:
            f = (ss[n] / dfs[n]) / (res_ss / res_df)
            dfe = res_df
        assert e["df_error"] == dfe
        close(e["F"], f, what=n + " F")
        close(e["p"], stats.f.sf(f, dfs[n], dfe), what=n + " p")
    # Tukey HSD of the cost types with the residual mean square.
    means = cells.groupby("cost").rating.mean()
    counts = cells.groupby("cost").rating.count()
    for t in st["tukey_cost"]:
        se = np.sqrt(0.5 * (res_ss / res_df) * (1 / counts[t["a"]] + 1 / counts[t["b"]]))
        q = abs(means[t["a"]] - means[t["b"]]) / se
        close(t["q"], q, what="tukey q")
        assert abs(t["p"] - stats.studentized_range.sf(q, len(costs), res_df)) < 1e-7, t
    cost = next(e for e in st["effects"] if e["effect"] == "cost")
    assert cost["p"] < 0.05, cost
    print("anova vs statsmodels: ok (%d observations, cost F(%d, %d) = %.2f, p = %.3g)" % (
        len(cells), cost["df"], cost["df_error"], cost["F"], cost["p"]))


if __name__ == "__main__":
    main()
