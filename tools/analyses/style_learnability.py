#!/usr/bin/env python3
"""How learnable is a built-in simulated rater by a per-step cost, from few labels?

A diagnostic for the neural cost's failure on `hesitant` (issue 14). It plans the task files'
instances (train and held-out splits of carry, place, handover), draws the paper's smooth
variations of each optimum (0.6 rad on one interior waypoint, A^-1-smoothed), executes every
motion in MuJoCo and asks the built-in rater (beta 5, lapse 0.05) for its answers. Then it fits
per-step quadratic costs C(x) = sum_t [z_t 1]^T M [z_t 1] (M symmetric, a linear Bradley-Terry
model in M's entries, L2-regularized) on the inputs z_t named below, from N sampled labels of
the train pairs, and reports the held-out accuracy against the rater's noise-free preference:
median over repetitions for each budget, and a ceiling (every train pair with noise-free
labels, the best of four L2 weights chosen on the held-out pairs themselves: optimistic).
It also scores a fixed statistic (the sum of squared second differences of the hand's waypoint
positions), the featurized cost's 12 features (linear), and a whole-motion model that is not
a per-step sum: linear in the tracked hand speed profile over its peak (30 times, and sorted).
A quadratic on every input (31 of them) is a rich per-step cost; when even its ceiling is low,
a per-step sum does not express the rater well, whatever learns it.

Usage: PYTHONPATH=build/python /usr/bin/python3 tools/analyses/style_learnability.py
           [--styles hesitant happy sad] [--variations 12] [--reps 20] [--seed 0]
           [--neural-labels 64 256] [-o FILE.json]
--neural-labels trains the real neural cost (stylecost's loop, the paper's random queries) from
that many noise-free answers of the rater and scores it on the same held-out pairs.
"""
import argparse
import functools
import json
import os
import sys

import numpy as np
from scipy.optimize import minimize

import stylecost as s

TASKS = ["carry", "place", "handover"]
INPUTS = {
    "d2p (hand 2nd differences)": ["d2p"],
    "dp, d2p": ["dp", "d2p"],
    "dx, d2x (joints)": ["dx", "d2x"],
    "paper's (x, dx, p, t)": ["x", "dx", "p", "t"],
    "all (x, dx, d2x, p, dp, d2p, t)": ["x", "dx", "d2x", "p", "dp", "d2p", "t"],
}


def smooth_perturbation(rng, D, T, norm):
    n = T - 2
    d = np.zeros((n, D))
    v = rng.normal(size=D)
    d[rng.integers(n)] = norm * v / np.linalg.norm(v)
    A = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    sm = np.linalg.solve(A, d)
    out = np.zeros((T, D))
    out[1:-1] = sm * norm / np.linalg.norm(sm)
    return out


def build(split, variations, rng):
    motions, pairs = [], []
    for name in TASKS:
        task = s.load_task(name)
        for inst in [i for i in task.instances if i.split == split]:
            x0, result = s.plan(task, inst)
            if result["status"] != "success":
                raise RuntimeError("%s/%s: SSD plan failed: %s" % (name, inst.name, result))
            xs = [x0] + [x0 + smooth_perturbation(rng, x0.shape[1], x0.shape[0], 0.6)
                         for _ in range(variations)]
            base = len(motions)
            for x in xs:
                motions.append((x, s.simulate(task, x, keep=True)))
            for k in range(1, len(xs)):  # the paper's pairing: (x0, x'1), (x'1, x'2), (x0, x'3), ...
                pairs.append((base + (0 if k % 2 == 1 else k - 1), base + k))
    return motions, pairs


def step_inputs(x, sim, names):
    p = sim["waypoint_ee_position"]
    T = len(x)
    xp, xpp = np.vstack([x[:1], x[:-1]]), np.vstack([x[:1], x[:1], x[:-2]])
    pp, ppp = np.vstack([p[:1], p[:-1]]), np.vstack([p[:1], p[:1], p[:-2]])
    cols = {"x": x, "dx": x - xp, "d2x": x - 2 * xp + xpp, "p": p, "dp": p - pp,
            "d2p": p - 2 * pp + ppp, "t": np.arange(T)[:, None] / (T - 1)}
    return np.hstack([cols[c] for c in names])


@functools.lru_cache(maxsize=None)
def feature_task():
    return s.load_task("carry")  # every task has the same arm


def featurized(x, sim):
    """The featurized cost's features (radius, height, orientation, 9 velocities) of x."""
    f = s.features(feature_task(), x, ["radius", "height", "orientation", "velocity"])
    return np.concatenate([np.atleast_1d(f[k]) for k in ["radius", "height", "orientation",
                                                          "velocity"]])


def speed_profile(x, sim, n=30):
    """Whole-motion model: the tracked hand speed over the motion's duration at n times, over
    its peak, and sorted (the share of time below each fraction of the peak)."""
    times, v = sim["times"], np.linalg.norm(sim["ee_velocity"], axis=1)
    keep = times <= sim["duration"] + 1e-9
    times, v = times[keep], v[keep]
    v = v / max(v.max(), 1e-9)
    u = np.linspace(0, times[-1], n)
    return np.concatenate([np.interp(u, times, v), np.sort(np.interp(u, times, v))])


def quadratic_features(z):
    z1 = np.hstack([z, np.ones((len(z), 1))])
    M = z1.T @ z1
    return M[np.triu_indices(M.shape[0])]


def fit(D, y, l2=1e-2):
    def f(m):
        a = D @ m
        pa = 1 / (1 + np.exp(-a))
        loss = -np.mean(y * np.log(pa + 1e-12) + (1 - y) * np.log(1 - pa + 1e-12)) + l2 * m @ m
        return loss, D.T @ (pa - y) / len(y) + 2 * l2 * m
    return minimize(f, np.zeros(D.shape[1]), jac=True, method="L-BFGS-B").x


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--styles", nargs="+", default=["hesitant", "happy", "sad"])
    ap.add_argument("--variations", type=int, default=12)
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--budgets", type=int, nargs="+", default=[16, 64])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--neural-labels", type=int, nargs="*", default=[],
                    help="also train the neural cost (stylecost's loop, the paper's queries) "
                    "from this many noise-free answers and score it on the held-out pairs")
    ap.add_argument("-o", "--out", default="")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    train, train_pairs = build("train", a.variations, rng)
    held, held_pairs = build("held_out", a.variations, rng)
    print("%d train pairs, %d held-out pairs" % (len(train_pairs), len(held_pairs)), flush=True)
    report = {"train_pairs": len(train_pairs), "heldout_pairs": len(held_pairs),
              "variations": a.variations, "reps": a.reps, "seed": a.seed, "styles": {}}
    for style in a.styles:
        rater = s.SimulatedRater(style, beta=5.0, lapse=0.05, seed=a.seed + 3)
        p_train = np.array([rater.probability_a(train[i][1]["motion"], train[j][1]["motion"])
                            for i, j in train_pairs])
        p_held = np.array([rater.probability_a(held[i][1]["motion"], held[j][1]["motion"])
                           for i, j in held_pairs])
        truth = p_held > 0.5
        row = {"clear_heldout_pairs": float(np.mean(np.abs(p_held - 0.5) > 0.05)), "inputs": {}}
        v = np.array([-np.sum(step_inputs(x, sim, ["d2p"]) ** 2) for x, sim in held])
        row["fixed_d2p_statistic"] = float(
            np.mean([(v[i] < v[j]) == t for (i, j), t in zip(held_pairs, truth)]))
        labels = [(rng.random(len(p_train)) < p_train).astype(float) for _ in range(a.reps)]
        orders = [rng.permutation(len(train_pairs)) for _ in range(a.reps)]
        models = [(name, lambda x, sim, names=names: quadratic_features(step_inputs(x, sim, names)))
                  for name, names in INPUTS.items()]
        models.append(("featurized (linear, 12 weights)", featurized))
        models.append(("whole motion: speed profile (linear)", speed_profile))
        for name, phi in models:
            F = np.array([phi(x, sim) for x, sim in train])
            Fh = np.array([phi(x, sim) for x, sim in held])
            scale = F.std(0) + 1e-12
            F, Fh = F / scale, Fh / scale
            Dt = np.array([F[j] - F[i] for i, j in train_pairs])
            Dh = np.array([Fh[j] - Fh[i] for i, j in held_pairs])
            acc = lambda m: float(np.mean(((Dh @ m) > 0) == truth))
            # Optimistic: the best L2 for the held-out pairs themselves.
            clean = (p_train > 0.5).astype(float)
            out = {"ceiling": max(acc(fit(Dt, clean, l2)) for l2 in (1e-4, 1e-3, 1e-2, 1e-1))}
            for n in a.budgets:
                out[str(n)] = float(np.median(
                    [acc(fit(Dt[o[:n]], y[o[:n]])) for y, o in zip(labels, orders)]))
            row["inputs"][name] = out
        row["neural_noise_free"] = {}
        tasks = {name: s.load_task(name) for name in TASKS}
        for n in a.neural_labels:
            def noise_free(q):
                task = tasks[q["task"]]
                ma = s.simulate(task, q["a"]["waypoints"], keep=True)["motion"]
                mb = s.simulate(task, q["b"]["waypoints"], keep=True)["motion"]
                return "A" if rater.probability_a(ma, mb) > 0.5 else "B"
            cost = s.train(style, "neural", rater=noise_free, labels=n, seed=a.seed + 1)["cost"]
            c = np.array([cost.value(x) for x, sim in held])
            row["neural_noise_free"][str(n)] = float(
                np.mean([(c[i] < c[j]) == t for (i, j), t in zip(held_pairs, truth)]))
        report["styles"][style] = row
        print("\n%s: held-out accuracy (noise-free truth); %.0f%% of the pairs clear; fixed "
              "sum ||d2p||^2: %.3f" % (style, 100 * row["clear_heldout_pairs"],
                                       row["fixed_d2p_statistic"]))
        print("  %-38s %s  ceiling" % ("model (per-step quadratic on)", "  ".join(
            "%5s" % ("@%d" % n) for n in a.budgets)))
        for name, out in row["inputs"].items():
            print("  %-38s %s  %.3f" % (name, "  ".join("%.3f" % out[str(n)] for n in a.budgets),
                                         out["ceiling"]), flush=True)
        for n, v in row["neural_noise_free"].items():
            print("  neural cost (the paper's network) from %s noise-free answers: %.3f" % (n, v))
    if a.out:
        with open(a.out + ".tmp", "w") as f:
            json.dump(report, f, indent=1)
        os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    sys.exit(main())
