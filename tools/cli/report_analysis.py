"""The paper's analysis in report.html (imported by report.py): Study 1's split-plot ANOVA in
the paper's form, Tukey HSD of the cost types and the raters' agreement, all computed by
learn/runner/anova.cc into stats.json (cross-checked against statsmodels by
tests/stats/anova_statsmodels_test.py); for people also the crowd checks (exclusions, screen-outs,
comprehension tries, test-retest). Only formatting here."""
import html


def p_text(p):
    """The paper's way: p < .0001, else p = .04."""
    if p is None:
        return "–"
    if p < 0.0001:
        return "p < .0001"
    return ("p = %.3f" % p).replace("0.", ".", 1) if p < 0.995 else "p = 1"


def _table(headers, rows):
    h = "".join("<th>%s</th>" % html.escape(str(x)) for x in headers)
    b = "".join("<tr>%s</tr>" % "".join("<td>%s</td>" % html.escape(str(x)) for x in r) for r in rows)
    return "<table><tr>%s</tr>%s</table>" % (h, b)


def anova_html(st, who):
    """st: stats.json (or its human part); who: 'simulated participants' or 'people'."""
    a = st.get("anova_study1") or {}
    parts = ["<h3>Study 1: the paper's ANOVA (%s)</h3>" % html.escape(who)]
    if not a.get("effects"):
        parts.append("<p>Too few complete participants for the ANOVA.</p>")
        return parts
    parts.append("<p>Style ratings (%s), %d participants%s; %s. The paper (60 participants): cost "
                 "type F(2, 448) = 160.96, p < .0001; cost type x style F(4, 448) = 3.97; x task "
                 "F(4, 448) = 2.45; three-way F(8, 448) = 2.03.</p>" % (
                     html.escape(a["response"]), a["participants"],
                     " (%d left out: a cell missing)" % a["left_out"] if a.get("left_out") else "",
                     html.escape(a["method"])))
    rows = [[e["effect"], "F(%d, %d) = %.2f" % (e["df"], e["df_error"], e["F"]), p_text(e["p"]),
             "%.4g" % e["ss"], e["error"]] for e in a["effects"]]
    parts.append(_table(["effect", "F", "p", "sum of squares", "error term"], rows))
    rows = [["%s - %s" % (t["a"], t["b"]), "%.3f" % t["mean_a"], "%.3f" % t["mean_b"],
             "%+.3f" % t["difference"], "%.2f" % t["q"], p_text(t["p"])] for t in a["tukey_cost"]]
    parts.append("<h4>Tukey HSD, cost types</h4>" +
                 _table(["pair", "mean a", "mean b", "difference", "q", "p"], rows))
    ag = st.get("agreement_study1") or {}
    if ag:
        rows = [[s, "–" if v["alpha"] is None else "%.3f" % v["alpha"], v["units"], v["values"]]
                for s, v in ag.items()]
        parts.append("<h4>Agreement between participants (Krippendorff's alpha, interval)</h4>"
                     "<p>Each motion's ratings on each style by the participants who saw it.</p>" +
                     _table(["rated style", "alpha", "motions", "ratings"], rows))
    return parts


def crowd_html(crowd):
    """The export's crowd figures (learn/people/human_study.h ExportSummary::crowd)."""
    if not crowd:
        return []
    rt = crowd.get("retest", {})
    tries = crowd.get("comprehension_tries") or []
    rows = [["participants (entered)", crowd["participants"]],
            ["finished (included and excluded)", crowd["finished"]],
            ["excluded (%s)" % crowd["exclusion_rule"], crowd["excluded"]],
            ["screened out during the study", crowd["screened_out"]],
            ["catch trials answered / failed", "%d / %d" % (crowd["checks"]["answered"], crowd["checks"]["failed"])],
            ["comprehension check: participants / mean tries",
             "%d / %s" % (len(tries), "%.2f" % (sum(tries) / len(tries)) if tries else "–")],
            ["test-retest pairs", rt.get("pairs", 0)],
            ["same forced choice on the repeat", "–" if rt.get("same_choice") is None else "%.2f" % rt["same_choice"]],
            ["mean |rating difference| on the repeat", "–" if rt.get("rating_mean_abs_diff") is None
             else "%.2f" % rt["rating_mean_abs_diff"]]]
    return ["<h3>Crowd checks</h3><p>Excluded participants are left out of every analysis above "
            "(human/participants.csv says who and why; human/checks.csv, viewing.csv and "
            "retest.csv hold every check, page view and repeat).</p>" + _table(["", ""], rows)]


def sim_crowd_html(crowd):
    """stats.json's crowd part of a simulated run (learn/runner/report.cc CrowdEffect)."""
    if not crowd:
        return []
    parts = ["<h3>Simulated crowd: what the exclusions did</h3><p>%.0f%% of the simulated "
             "participants answered at random (ratings, choices, rankings and the %d catch trials), "
             "%.0f%% answered attentively but missed the checks' instructions; participants who %s "
             "were excluded, as people are at export. (Skipping the clips is not simulated: the "
             "pages refuse an answer before every clip has played.)</p>" % (
                 100 * crowd["random_fraction"], crowd["catch_trials"],
                 100 * crowd.get("check_fail_fraction", 0), html.escape(crowd["exclusion_rule"]))]
    rows = []
    for st in ("study1", "study2"):
        c = crowd[st]
        rows.append([st.replace("study", "Study "), c["participants"], c["careless"], c["excluded"],
                     c["excluded_careless"], c["excluded_attentive"]])
    parts.append(_table(["", "participants", "careless", "excluded", "of them careless", "of them attentive"], rows))
    a = crowd.get("anova_cost", {})
    if a.get("included") and a.get("everyone"):
        parts.append("<p>Cost type in the ANOVA: F(%d, %d) = %.2f with everyone, F(%d, %d) = %.2f with the "
                     "included participants.</p>" % (
                         a["everyone"]["df"], a["everyone"]["df_error"], a["everyone"]["F"],
                         a["included"]["df"], a["included"]["df_error"], a["included"]["F"]))
    rows = [[t["study"], t["measure"], t["style"], t["cost"], "%.3g" % t["p_holm_everyone"],
             "%.3g" % t["p_holm_included"]] for t in crowd["tests"]]
    parts.append(_table(["study", "measure", "style", "cost", "p (Holm), everyone", "p (Holm), included"], rows))
    return parts
