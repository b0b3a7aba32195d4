#!/usr/bin/python3
"""Plots and the HTML report of a `stylecost run` output directory.

Usage: report.py RUN_DIR [--no-plots] [--no-report]
       report.py --bench-queries DIR   (plots of `stylecost bench-queries`: DIR/plots/*.png)
       report.py --sweep DIR           (a sweep's plots over seeds and sweep.html)

Reads metrics.json (the study summaries), stats.json (the tests, and the people's results
under "human"; computed by learn/runner/study_stats.cc), plot_data.json, manifest.json and,
when people took the studies, human/study1_free.csv and human/participants.csv. It computes no
statistic. Writes plots/*.png and report.html (each to a temporary name, then renamed). Its
last line on stdout is JSON: {"files": [paths relative to RUN_DIR]}. Needs Debian's
python3-matplotlib.
"""
import argparse
import csv
import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import report_analysis  # noqa: E402  (beside this file)

COLORS = {"featurized": "tab:orange", "neural": "tab:blue", "ssd": "black"}
LABELS = {"featurized": "featurized (F)", "neural": "neural (NN)", "ssd": "SSD"}
WRITTEN = []


def atomic_write(run, rel, text):
    path = os.path.join(run, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".partial"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    WRITTEN.append(rel)


def save_fig(run, fig, rel):
    path = os.path.join(run, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".partial.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    os.replace(tmp, path)
    WRITTEN.append(rel)


def read_csv(run, rel):
    with open(os.path.join(run, rel), newline="") as f:
        return list(csv.DictReader(f))


def first_instance(motions, task):
    for m in motions:
        if m["task"] == task:
            return m["instance"]
    return None


def study_plots(run, summ, styles, learned, prefix, who):
    """Bar charts of the study summaries (Fig. 4 and 6 analogues); summ as metrics.json's."""
    out = []
    costs = learned + ["ssd"]
    for key, title, rel, ylabel in [
            ("style_rating", "Study 1: style rating (7-point)", "study1_ratings.png", "mean style rating"),
            ("forced_choice", "Study 1: forced choice", "study1_choice.png", "fraction chosen as most [style]"),
            ("ranking_score", "Study 2: correct identification", "study2_ranking.png", "ranking score (higher is better)")]:
        rows = summ["study1" if key != "ranking_score" else "study2"][key]
        if not any(r["n"] for r in rows):
            continue
        fig, ax = plt.subplots(figsize=(1.8 + 1.6 * len(styles), 3.4))
        w = 0.8 / len(costs)
        for i, c in enumerate(costs):
            vals = [next(r for r in rows if r["style"] == s and r["cost"] == c) for s in styles]
            ys = [v["mean"] if key != "forced_choice" else v["fraction"] for v in vals]
            err = [v.get("se", 0) for v in vals] if key != "forced_choice" else None
            ax.bar(np.arange(len(styles)) + (i - (len(costs) - 1) / 2) * w, ys, w, yerr=err,
                   color=COLORS.get(c, "gray"), label=LABELS.get(c, c), capsize=3)
        ax.set_xticks(np.arange(len(styles)))
        ax.set_xticklabels(styles)
        ax.set_ylabel(ylabel)
        ax.set_title(title + ("" if prefix == "plots/" else " (people)"), fontsize=10)
        if key == "style_rating":
            ax.set_ylim(1, 7)
        ax.legend(fontsize=7)
        ax.grid(axis="y", alpha=0.3)
        save_fig(run, fig, prefix + rel)
        out.append((title + " with %s; error bars: standard error." % who, prefix + rel))
    return out


def pace_styles(manifest, styles):
    """The styles whose rater judges pace (pauses, surges, jerk; the run's resolved traits)."""
    cfg = (manifest or {}).get("config", {})
    pace = [st.get("name") for st in cfg.get("styles", [])
            if any(st.get("rater", {}).get("traits", {}).get(k, 0)
                   for k in ("pause_fraction", "speed_peaks", "jerk"))]
    return [s for s in styles if s in pace] or styles[-1:]


def plots(run, metrics, data, styles, learned, manifest=None):
    motions = data["motions"]
    tasks = list(dict.fromkeys(m["task"] for m in motions))
    out = []
    # Fig. 2 analogue: end-effector height over time per style (first held-out instance).
    fig, axes = plt.subplots(1, len(tasks), figsize=(4.2 * len(tasks), 3.4), squeeze=False)
    style_colors = dict(zip(styles, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for ax, task in zip(axes[0], tasks):
        inst = first_instance(motions, task)
        for m in motions:
            if m["task"] != task or m["instance"] != inst:
                continue
            if m["cost"] == "ssd":
                ax.plot(m["t_s"], m["z_m"], color="black", lw=2, label="SSD")
            else:
                ax.plot(m["t_s"], m["z_m"], color=style_colors[m["style"]],
                        ls="-" if m["cost"] == "featurized" else "--",
                        label="%s (%s)" % (m["style"], "F" if m["cost"] == "featurized" else "NN"))
        ax.set_title("%s: %s" % (task, inst), fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("end-effector height (m)")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    save_fig(run, fig, "plots/height_over_time.png")
    out.append(("End-effector height over time per style (the paper's Fig. 2 analogue); solid: featurized, dashed: neural, black: SSD.", "plots/height_over_time.png"))
    # Fig. 5/7 analogue: end-effector paths, featurized vs neural vs SSD, per task and style.
    for task in tasks:
        inst = first_instance(motions, task)
        fig, axes = plt.subplots(2, len(styles), figsize=(3.6 * len(styles), 6.4), squeeze=False)
        for j, s in enumerate(styles):
            for m in motions:
                if m["task"] != task or m["instance"] != inst:
                    continue
                if m["cost"] != "ssd" and m["style"] != s:
                    continue
                kw = {"color": COLORS.get(m["cost"], "gray"), "label": LABELS.get(m["cost"], m["cost"]),
                      "lw": 2 if m["cost"] == "ssd" else 1.5}
                axes[0][j].plot(m["x_m"], m["y_m"], **kw)
                axes[1][j].plot(m["x_m"], m["z_m"], **kw)
                axes[0][j].plot(m["x_m"][0], m["y_m"][0], "o", color="gray", ms=4)
                axes[1][j].plot(m["x_m"][0], m["z_m"][0], "o", color="gray", ms=4)
            axes[0][j].set_title("%s, %s" % (task, s), fontsize=9)
            axes[0][j].set_xlabel("x (m)")
            axes[0][j].set_ylabel("y (m)")
            axes[0][j].set_aspect("equal", adjustable="datalim")
            axes[1][j].set_xlabel("x (m)")
            axes[1][j].set_ylabel("z (m)")
            for a in (axes[0][j], axes[1][j]):
                a.grid(alpha=0.3)
        axes[0][0].legend(fontsize=7)
        rel = "plots/paths_%s.png" % task
        save_fig(run, fig, rel)
        out.append(("End-effector paths in %s (%s), top (x-y) and side (x-z) views, world frame; the dot is the start (the paper's Fig. 5 and 7 analogues)." % (task, inst), rel))
    # Velocity profiles: every style whose rater looks at pauses, surges or jerk (else the last).
    vel_styles = pace_styles(manifest, styles)
    for s in vel_styles:
        fig, axes = plt.subplots(1, len(tasks), figsize=(4.2 * len(tasks), 3.2), squeeze=False)
        for ax, task in zip(axes[0], tasks):
            inst = first_instance(motions, task)
            for m in motions:
                if m["task"] == task and m["instance"] == inst and (m["cost"] == "ssd" or m["style"] == s):
                    ax.plot(m["t_s"], m["speed_m_s"], color=COLORS.get(m["cost"], "gray"),
                            label=LABELS.get(m["cost"], m["cost"]))
            ax.set_title("%s, %s: %s" % (s, task, inst), fontsize=9)
            ax.set_xlabel("time (s)")
            ax.set_ylabel("end-effector speed (m/s)")
            ax.grid(alpha=0.3)
        axes[0][0].legend(fontsize=7)
        rel = "plots/velocity_%s.png" % s
        save_fig(run, fig, rel)
        out.append(("End-effector speed profiles of the %s motions (MuJoCo-tracked)." % s, rel))
    # Study results (Fig. 4 and 6 analogues).
    if not metrics.get("simulated_studies", {}).get("off"):
        out += study_plots(run, metrics, styles, learned, "plots/", "simulated participants")
    # Learning curves.
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    for s in styles:
        for e in metrics["learning"]:
            if e["style"] != s:
                continue
            xs = [p["labels"] for p in e["curve"] if p["heldout_accuracy"] is not None]
            ys = [p["heldout_accuracy"] for p in e["curve"] if p["heldout_accuracy"] is not None]
            ax.plot(xs, ys, marker="o", color=style_colors[s], ls="-" if e["cost"] == "featurized" else "--",
                    label="%s %s" % (s, "F" if e["cost"] == "featurized" else "NN"))
    ax.axhline(0.5, color="gray", lw=1, ls=":")
    ax.set_xlabel("labels")
    ax.set_ylabel("held-out preference accuracy")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save_fig(run, fig, "plots/learning_curves.png")
    out.append(("Learning curves: accuracy of each learned cost on labelled held-out pairs against its rater, after each batch (dotted: chance).", "plots/learning_curves.png"))
    return out


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, float):
        return "%.*g" % (digits, v)
    return str(v)


def table(headers, rows):
    h = "".join("<th>%s</th>" % html.escape(str(x)) for x in headers)
    b = "".join("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(fmt(x)) for x in r) for r in rows)
    return "<table><tr>%s</tr>%s</table>" % (h, b)


def tests_table(st):
    rows = []
    for t in st["tests"]:
        rows.append([t["study"], t["measure"], t["style"], t["cost"], t.get("n"),
                     t.get("mean_difference", t.get("fraction")), t["p"], t["p_holm"],
                     "yes" if t["significant_0.05"] else "no"])
    return table(["study", "measure", "style", "cost", "n", "mean diff / fraction", "p", "p (Holm)", "significant"], rows)


def means_tables(summ, styles):
    parts = []
    for key, name, study in [("style_rating", "Study 1: mean style rating (1-7)", "study1"),
                             ("forced_choice", "Study 1: forced choice (fraction chosen)", "study1"),
                             ("ranking_score", "Study 2: ranking score of the correct motion", "study2")]:
        r = summ[study][key]
        val = "fraction" if key == "forced_choice" else "mean"
        costs = list(dict.fromkeys(x["cost"] for x in r))
        trs = [[s] + ["%s%s" % (fmt(next(x for x in r if x["style"] == s and x["cost"] == c)[val]),
                                ("" if key == "forced_choice" else " ± %s" % fmt(next(x for x in r if x["style"] == s and x["cost"] == c)["se"], 2)))
                      for c in costs] for s in styles]
        parts.append("<h3>%s</h3>" % name + table(["style"] + costs, trs))
    return parts


def human_section(human, styles):
    parts = ["<h2>Human participants</h2>"]
    ps = human["participants"]
    fin = [p for p in ps if p["finished"]]
    excl = [p for p in fin if p.get("excluded") == "1"]
    parts.append("<p>%d participants started, %d finished (Study 1: %d, Study 2: %d), %d of them "
                 "excluded by the catch trials; only finished, included participants are analysed. "
                 "Answers from stylecost study, exported to human/*.csv.</p>" % (
                     len(ps), len(fin), sum(1 for p in fin if p["study"] == "1"),
                     sum(1 for p in fin if p["study"] == "2"), len(excl)))
    parts.append("<h3>Does the learned cost beat SSD? (people)</h3><p>%s.</p>" % html.escape(human["stats"]["correction"]))
    parts.append(tests_table(human["stats"]))
    parts += means_tables(human["summary"], styles)
    parts += report_analysis.anova_html(human["stats"], "people")
    parts += report_analysis.crowd_html(human["stats"].get("crowd"))
    for caption, rel in human.get("figures", []):
        parts.append('<figure><img src="%s" alt="%s"><figcaption>%s</figcaption></figure>' % (
            html.escape(rel), html.escape(rel), html.escape(caption)))
    if human["free"]:
        rows = [[r["participant"], r["task"], r["instance"], r["group_style"], r["cost"], r["response"]]
                for r in human["free"] if r["response"].strip()]
        parts.append("<h3>Free responses (Study 1)</h3>" + table(
            ["participant", "task", "instance", "group", "cost", "What style or emotion would you attribute to this robot?"], rows))
    return parts


def report(run, manifest, metrics, st, figures, data, human=None):
    cfg = manifest["config"]
    styles = metrics["standardization"]["styles"]
    parts = []
    parts.append("<h1>stylecost experiment: %s</h1>" % html.escape(cfg["name"]))
    parts.append("<p>Seed %s; commit %s%s; stylecost %s; started %s.</p>" % (
        cfg["seed"], html.escape(manifest.get("git_commit", "?")[:12]),
        " (uncommitted changes)" if manifest.get("git_dirty") else "",
        html.escape(manifest.get("stylecost_version", "?")), html.escape(manifest.get("started", "?"))))
    tasks = ", ".join("%s (train: %s; held out: %s)" % (os.path.splitext(os.path.basename(t["task"]))[0], ", ".join(t["train"]), ", ".join(t["held_out"])) for t in cfg["tasks"])
    parts.append("<h2>What was compared</h2><p>Styles %s, each learned as %s costs from pairwise "
                 "preferences (label budgets %s, batches of %d), against the SSD baseline, with "
                 "lambda = %g, T = %d waypoints over %g s. Tasks: %s. Every learned cost and SSD "
                 "planned each held-out start/goal; the motions were executed in MuJoCo and the "
                 "tracked motion was shown to simulated participants: Study 1 with %d "
                 "participants (task between subjects), Study 2 with %d (all within). The "
                 "participants' model is in learn/study.h: each sees the style score of a rater "
                 "(traits of the tracked motion, not the cost's features), with rationality "
                 "log-uniform in [%g, %g], lapse %g.</p>" % (
                     ", ".join(styles), " and ".join(c for c in cfg["costs"] if c != "ssd"),
                     ", ".join("%s %d" % (s["name"], s["labels"]) for s in cfg["styles"]),
                     cfg["batch"], cfg["lambda"], cfg["T"], cfg["duration"], html.escape(tasks),
                     cfg["evaluation"]["study1_participants"], cfg["evaluation"]["study2_participants"],
                     cfg["evaluation"]["participants"]["beta"][0], cfg["evaluation"]["participants"]["beta"][1],
                     cfg["evaluation"]["participants"]["lapse"]))
    # Headline: learned vs SSD.
    if st.get("simulated_studies") == "off":
        parts.append("<h2>Does the learned cost beat SSD?</h2><p>Not simulated: %s.</p>" % html.escape(st["why"]))
    else:
        parts.append("<h2>Does the learned cost beat SSD?</h2><p>%s; %s.</p>" % (
            "One-sided tests per style and cost type, simulated participants", html.escape(st["correction"])))
        parts.append(tests_table(st))
        parts += means_tables(metrics, styles)
        parts += report_analysis.anova_html(st, "simulated participants")
        parts += report_analysis.sim_crowd_html(st.get("crowd"))
    if human:
        parts += human_section(human, styles)
    # Weights: every learned cost kind with readable weights (metrics KIND_weights).
    for key in sorted(k for k in metrics if k.endswith("_weights")):
        kind, w = key[:-len("_weights")], metrics[key]
        if not w:
            continue
        feats = list(dict.fromkeys(f for s in w for f in w[s]))
        parts.append("<h2>Learned %s weights</h2><p>Unit norm, as the paper's w_happy, w_sad (lower cost = more of the style).</p>" % html.escape(kind))
        parts.append(table(["cost"] + feats, [["w_" + s] + [w[s].get(f) for f in feats] for s in w]))
        sd = metrics.get(kind + "_posterior_sd", {})
        if sd:
            parts.append("<p>Posterior spread: the standard deviation of each unit-norm weight over the posterior samples (how sure the learner is, per feature).</p>")
            parts.append(table(["cost"] + feats, [["sd w_" + s] + [sd[s].get(f) for f in feats] for s in sd]))
    # Learning.
    lr = [[e["style"], e["cost"], e["labels"], e["heldout_pairs"], e["heldout_accuracy"]] for e in metrics["learning"]]
    parts.append("<h2>Learning</h2>" + table(["style", "cost", "labels", "held-out pairs", "held-out accuracy"], lr))
    # Plans.
    pr = [[m["task"], m["instance"], m["style"] or "", m["cost"], m["status"], m["iterations"], m["min_clearance_m"], "yes" if m["tracking_ok"] else "no"] for m in metrics["motions"]]
    parts.append("<h2>Held-out motions</h2>" + table(["task", "instance", "style", "cost", "plan", "iterations", "min clearance (m)", "tracking ok"], pr))
    if metrics.get("warnings"):
        parts.append("<h3>Warnings</h3><ul>%s</ul>" % "".join("<li>%s</li>" % html.escape(x) for x in metrics["warnings"]))
    for caption, rel in figures:
        parts.append('<figure><img src="%s" alt="%s"><figcaption>%s</figcaption></figure>' % (html.escape(rel), html.escape(rel), html.escape(caption)))
    vids = [m for m in data["motions"] if m.get("video")]
    if vids:
        parts.append("<h2>Videos</h2>")
        for m in vids:
            parts.append('<figure class="v"><video src="%s" controls loop muted width="320"></video><figcaption>%s / %s: %s %s</figcaption></figure>' % (
                html.escape(m["video"]), html.escape(m["task"]), html.escape(m["instance"]), html.escape(m["style"] or ""), html.escape(m["cost"])))
    timing = manifest.get("timing", {})
    parts.append("<h2>Files</h2><p>metrics.json, motions.csv, study1_ratings.csv, study1_choices.csv, study2_ranks.csv, learning_curve.csv, weights.csv, stats.json; learned costs in costs/, label logs in labels/, trajectories/ and tracked/ per held-out instance; manifest.json lists every file.</p>")
    css = "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;font-size:13px}th{background:#f3f3f3}img{max-width:100%}figure{margin:1em 0}figure.v{display:inline-block}figcaption{font-size:13px;color:#555}"
    text = "<!DOCTYPE html><html><head><meta charset='utf-8'><title>%s</title><style>%s</style></head><body>%s</body></html>\n" % (
        html.escape(cfg["name"]), css, "\n".join(parts))
    atomic_write(run, "report.html", text)


STRATEGY_COLORS = {"random": "tab:gray", "information_gain": "tab:green",
                   "disagreement": "tab:purple"}


def bench_queries_plots(d):
    """Median and 10-90th percentile bands over seeds, per strategy, against labels."""
    b = json.load(open(os.path.join(d, "bench_queries.json")))
    rows = b["results"]
    feat = [r for r in rows if not r["setting"].startswith("neural/")]
    neural = [r for r in rows if r["setting"].startswith("neural/")]
    for name, group, key, ylabel in (
            ("plots/alignment.png", feat, "alignment", "alignment (cosine to the true weights)"),
            ("plots/neural_accuracy.png", neural, "heldout_accuracy", "held-out accuracy")):
        settings = list(dict.fromkeys(r["setting"] for r in group))
        if not settings:
            continue
        fig, axes = plt.subplots(1, len(settings), figsize=(4.2 * len(settings), 3.4),
                                 squeeze=False, sharey=True)
        for ax, s in zip(axes[0], settings):
            for r in (r for r in group if r["setting"] == s):
                x = [p["labels"] for p in r["budgets"]]
                med = [p[key]["median"] for p in r["budgets"]]
                lo = [p[key]["p10"] for p in r["budgets"]]
                hi = [p[key]["p90"] for p in r["budgets"]]
                c = STRATEGY_COLORS.get(r["strategy"], None)
                ax.plot(x, med, "o-", color=c, label="%s (%d seeds)" % (r["strategy"], r["runs"]))
                ax.fill_between(x, lo, hi, color=c, alpha=0.2)
            title = s
            if s in b.get("settings", {}):
                title += " (%d weights, beta %.0f)" % (b["settings"][s]["weights"],
                                                       b["settings"][s]["beta"])
            ax.set_title(title, fontsize=9)
            ax.set_xscale("log", base=2)
            ticks = sorted({p["labels"] for r in group for p in r["budgets"]})
            ax.set_xticks(ticks)
            ax.set_xticklabels([str(t) for t in ticks])
            ax.set_xlabel("labels")
            ax.grid(alpha=0.3)
        axes[0][0].set_ylabel(ylabel)
        axes[0][-1].legend(fontsize=8, loc="lower right")
        save_fig(d, fig, name)
    print(json.dumps({"files": WRITTEN}))
    return 0


def sweep_series(keys, point, skip=()):
    """The series a point belongs to: its swept values other than seeds and the keys in skip
    ("all" when none)."""
    parts = ["%s=%s" % (k, json.dumps(point["overrides"][k]).strip('"'))
             for k in keys if "seed" not in k.split(".")[-1] and k not in skip
             and k in point["overrides"]]
    return ", ".join(parts) or "all"


def band(values):
    v = np.array(values, dtype=float)
    return np.median(v), np.percentile(v, 10), np.percentile(v, 90)


def sweep_plots(d):
    """Learning curves and study outcomes over a sweep's points: median and 10-90% bands."""
    m = json.load(open(os.path.join(d, "sweep.json")))
    keys = m.get("keys", [])
    # Keys with one value in the whole sweep name no series.
    values = {}
    for p in m["points"]:
        for k, v in p["overrides"].items():
            values.setdefault(k, set()).add(json.dumps(v, sort_keys=True))
    keys = [k for k in keys if len(values.get(k, ())) > 1]
    # Label budgets are the learning curves' x axis, not series of them.
    budget = tuple(k for k in keys if k.split(".")[-1] == "labels")
    done = []
    for p in m["points"]:
        if p.get("status") == "complete":
            path = os.path.join(d, "runs", p["name"], "metrics.json")
            done.append((p, json.load(open(path))))
    series = list(dict.fromkeys(sweep_series(keys, p) for p, _ in done))
    colors = {}
    for s in series + list(dict.fromkeys(sweep_series(keys, p, budget) for p, _ in done)):
        colors.setdefault(s, plt.cm.tab10(len(colors) % 10))
    plots = []
    # Learning curves: held-out accuracy against labels, one panel per style and cost.
    panels = list(dict.fromkeys((l["style"], l["cost"]) for _, mt in done for l in mt["learning"]))
    curve_series = list(dict.fromkeys(sweep_series(keys, p, budget) for p, _ in done))
    if panels:
        # A row per style, a column per cost type.
        p_styles = list(dict.fromkeys(st for st, _ in panels))
        p_costs = list(dict.fromkeys(c for _, c in panels))
        fig, axes = plt.subplots(len(p_styles), len(p_costs),
                                 figsize=(4.2 * len(p_costs), 2.9 * len(p_styles)),
                                 squeeze=False, sharey=True)
        for r, st in enumerate(p_styles):
            for c, co in enumerate(p_costs):
                if (st, co) not in panels:
                    axes[r][c].set_visible(False)
        for style, cost in panels:
            ax = axes[p_styles.index(style)][p_costs.index(cost)]
            for s in curve_series:
                curves = {}
                for p, mt in done:
                    if sweep_series(keys, p, budget) != s:
                        continue
                    for l in mt["learning"]:
                        if (l["style"], l["cost"]) == (style, cost):
                            for c in l["curve"]:
                                curves.setdefault(c["labels"], []).append(c["heldout_accuracy"])
                if not curves:
                    continue
                x = sorted(curves)
                b = [band(curves[k]) for k in x]
                n = max(len(curves[k]) for k in x)
                ax.plot(x, [v[0] for v in b], "o-", color=colors[s], label="%s (%d)" % (s, n))
                ax.fill_between(x, [v[1] for v in b], [v[2] for v in b], color=colors[s],
                                alpha=0.2)
                ax.set_xticks(x)
            ax.axhline(0.5, color="grey", lw=0.8, ls=":")
            ax.set_title("%s, %s" % (style, LABELS.get(cost, cost)), fontsize=9)
            ax.set_xlabel("labels")
            ax.grid(alpha=0.3)
        for row in axes:
            row[0].set_ylabel("held-out accuracy")
        axes[0][-1].legend(fontsize=7, loc="lower right")
        fig.tight_layout()
        save_fig(d, fig, "plots/sweep_learning.png")
        plots.append(("plots/sweep_learning.png", "Held-out preference accuracy against labels: "
                      "median over the points of each series (seeds), band 10th to 90th "
                      "percentile."))
    # Study 1: how often each cost's motion was chosen as the most stylish, per series.
    rows = [(sweep_series(keys, p), f) for p, mt in done for f in mt["study1"]["forced_choice"]]
    groups = list(dict.fromkeys((f["style"], f["cost"]) for _, f in rows))
    if groups:
        fig, ax = plt.subplots(figsize=(max(5, 1.1 * len(groups) * max(1, len(series))), 3.6))
        width = 0.8 / max(1, len(series))
        for j, s in enumerate(series):
            for i, g in enumerate(groups):
                v = [f["fraction"] for ss, f in rows if ss == s and (f["style"], f["cost"]) == g]
                if not v:
                    continue
                x = i + (j - (len(series) - 1) / 2) * width
                med, lo, hi = band(v)
                ax.bar(x, med, width * 0.9, color=colors[s], alpha=0.6,
                       label=s if i == 0 else None)
                ax.vlines(x, lo, hi, color="black", lw=1)
                ax.plot([x] * len(v), v, ".", color="black", ms=3)
        ax.set_xticks(range(len(groups)))
        ax.set_xticklabels(["%s\n%s" % g for g in groups], fontsize=8)
        ax.set_ylabel("Study 1: chosen as most stylish")
        ax.set_ylim(0, 1)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=7)
        save_fig(d, fig, "plots/sweep_study1.png")
        plots.append(("plots/sweep_study1.png", "Study 1 (simulated participants): the fraction "
                      "choosing each cost's motion as the most stylish; bar = median over the "
                      "points, line = 10th to 90th percentile, dots = points."))
    # The table and the page.
    table = []
    csv_path = os.path.join(d, "sweep_metrics.csv")
    if os.path.exists(csv_path):
        table = list(csv.reader(open(csv_path)))
    h = ["<!doctype html><html><head><meta charset='utf-8'><title>sweep %s</title>"
         "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;"
         "font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px}</style></head><body>"
         % html.escape(os.path.basename(os.path.abspath(d)))]
    h.append("<h1>Sweep %s</h1>" % html.escape(m.get("sweep_file", "")))
    counts = {}
    for p in m["points"]:
        counts[p.get("status", "?")] = counts.get(p.get("status", "?"), 0) + 1
    h.append("<p>%d points (%s); swept: %s; base %s; stylecost %s</p>" % (
        len(m["points"]), ", ".join("%d %s" % (v, k) for k, v in sorted(counts.items())),
        html.escape(", ".join(keys)), html.escape(m.get("base", "")),
        html.escape(m.get("git_commit", "")[:12])))
    for f, caption in plots:
        h.append("<figure><img src='%s' style='max-width:100%%'><figcaption>%s</figcaption>"
                 "</figure>" % (f, html.escape(caption)))
    failed = [p for p in m["points"] if p.get("status") == "failed"]
    if failed:
        h.append("<h2>Failed points</h2><ul>")
        for p in failed:
            h.append("<li>%d (%s): %s</li>" % (p["index"], html.escape(p["name"]),
                                                html.escape(p.get("message", "?"))))
        h.append("</ul>")
    if table:
        h.append("<h2>Every point (sweep_metrics.csv)</h2><table><tr>%s</tr>"
                 % "".join("<th>%s</th>" % html.escape(c) for c in table[0]))
        for r in table[1:]:
            h.append("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(c) for c in r))
        h.append("</table>")
    h.append("</body></html>\n")
    atomic_write(d, "sweep.html", "\n".join(h))
    WRITTEN.append("sweep.html")
    print(json.dumps({"files": WRITTEN}))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", nargs="?")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--no-report", action="store_true")
    ap.add_argument("--bench-queries", metavar="DIR")
    ap.add_argument("--sweep", metavar="DIR")
    a = ap.parse_args()
    if a.sweep:
        try:
            return sweep_plots(a.sweep)
        except (OSError, ValueError, KeyError) as e:
            print("report.py: %s: %s" % (a.sweep, e), file=sys.stderr)
            return 2
    if a.bench_queries:
        try:
            return bench_queries_plots(a.bench_queries)
        except (OSError, ValueError, KeyError) as e:
            print("report.py: %s: %s" % (a.bench_queries, e), file=sys.stderr)
            return 2
    if not a.run:
        ap.error("give RUN_DIR, --bench-queries DIR or --sweep DIR")
    run = a.run
    try:
        metrics = json.load(open(os.path.join(run, "metrics.json")))
        data = json.load(open(os.path.join(run, "plot_data.json")))
        manifest = json.load(open(os.path.join(run, "manifest.json")))
        st = json.load(open(os.path.join(run, "stats.json")))
    except (OSError, ValueError) as e:
        print("report.py: %s: %s" % (run, e), file=sys.stderr)
        return 2
    styles = metrics["standardization"]["styles"]
    learned = list(dict.fromkeys(m["cost"] for m in metrics["motions"] if m["cost"] != "ssd"))
    # People's answers (stylecost study RUN_DIR --export): the same plots and tables.
    human = None
    if "human" in st:
        try:
            h = {k: read_csv(run, "human/%s.csv" % k) for k in ("study1_free", "participants")}
        except (OSError, ValueError) as e:
            print("report.py: %s/human: %s" % (run, e), file=sys.stderr)
            return 2
        human = {"stats": st["human"], "summary": st["human"]["summary"],
                 "free": h["study1_free"], "participants": h["participants"]}
    figures = [] if a.no_plots else plots(run, metrics, data, styles, learned, manifest)
    if human and not a.no_plots:
        human["figures"] = study_plots(run, human["summary"], styles, learned, "plots/human_", "people")
    if not a.no_report:
        report(run, manifest, metrics, st, figures, data, human)
    print(json.dumps({"files": WRITTEN}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
