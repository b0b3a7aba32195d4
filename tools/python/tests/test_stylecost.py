"""pytest for the Python module `stylecost` (run by CTest: python.pytest). Needs the module on
PYTHONPATH and STYLECOST_BINARY (the CLI) in the environment; CTest sets both."""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import stylecost as sc

BIN = os.environ.get("STYLECOST_BINARY", "stylecost")
HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.fixture(scope="module")
def carry():
    return sc.load_task("carry")


def cli(*args, check=True):
    r = subprocess.run([BIN, *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("stylecost %s: exit %d\n%s%s" % (" ".join(args), r.returncode,
                                                              r.stdout, r.stderr))
    return r


def test_task_and_instances(carry):
    assert carry.name == "carry" and carry.dof == 7 and carry.T == 10
    assert len(carry.joint_names) == 7
    inst = carry.instances
    assert {i.split for i in inst} == {"train", "held_out"}
    i = carry.instance(inst[0].name)
    assert i.start.shape == (7,) and i.goal.shape == (7,) and i.start.dtype == np.float64
    gen = sc.generate(carry, 3, seed=5)
    assert len(gen) == 3 and all(g.start.shape == (7,) for g in gen)
    again = sc.generate(carry, 3, seed=5)
    assert all(np.array_equal(a.start, b.start) for a, b in zip(gen, again))
    # A generated instance is not in the task's list: plan() takes its own start and goal.
    w, r = sc.plan(carry, gen[0])
    assert r["ok"], r["message"]
    assert np.allclose(w[0], gen[0].start, atol=1e-12) and np.allclose(w[-1], gen[0].goal, atol=1e-12)


def test_plan_equals_the_cli(carry, tmp_path):
    for inst in carry.instances[:3]:
        out = tmp_path / (inst.name + ".json")
        cli("plan", "carry", "--instance", inst.name, "-o", str(out))
        want = np.array(json.load(open(out))["waypoints_rad"])
        got, result = sc.plan(carry, inst.name)
        assert got.shape == (10, 7) and got.flags["C_CONTIGUOUS"] and got.dtype == np.float64
        assert result["ok"] and result["status"] == "success"
        assert np.max(np.abs(got - want)) <= 1e-12
        assert result["iterations"] > 0 and result["min_clearance_m"] > 0
        assert np.allclose(got[0], inst.start) and np.allclose(got[-1], inst.goal)


def finite_difference(cost, x, h=1e-6):
    g = np.zeros_like(x)
    for idx in np.ndindex(*x.shape):
        e = np.zeros_like(x)
        e[idx] = h
        g[idx] = (cost.value(x + e) - cost.value(x - e)) / (2 * h)
    return g


def test_cost_value_and_gradient(carry, tmp_path):
    rng = np.random.default_rng(3)
    feats = ["radius", "height", "orientation", "velocity"]
    k = sc.feature_dimension(feats, 10)
    assert k == 12
    w = rng.normal(size=k)
    cost = sc.FeaturizedCost(carry, feats, w, T=10)
    assert np.array_equal(cost.weights, w) and cost.weight_labels[3] == "velocity[0]"
    # The C++ planner's own value of the cost at its optimum equals Python's.
    path = str(tmp_path / "cost.json")
    cost.save(path)
    x, result = sc.plan(carry, 0, cost=cost, lam=2.0)
    assert result["cost_terms"]["style"] == cost.value(x)
    assert abs(result["cost"] - (cost.value(x) + 2.0 * sc.ssd().value(x))) < 1e-9
    x_cli = tmp_path / "plan.json"
    cli("plan", "carry", "--instance", carry.instances[0].name, "--cost", path, "--lambda", "2",
        "-o", str(x_cli))
    assert np.max(np.abs(np.array(json.load(open(x_cli))["waypoints_rad"]) - x)) <= 1e-12
    # Gradients against central differences, for every cost kind.
    loaded = sc.load_cost(path, carry)
    assert loaded.kind == "featurized" and np.array_equal(loaded.weights, w)
    with pytest.raises(ValueError, match="expected a neural cost file"):
        sc.NeuralCost.load(path, carry)
    for c in (cost, sc.ssd()):
        v, g = c.value_and_gradient(x)
        assert g.shape == x.shape and v == c.value(x)
        fd = finite_difference(c, x)
        assert np.max(np.abs(g - fd)) <= 1e-5 * max(1.0, np.max(np.abs(fd)))
    phi = sc.features(carry, x)
    assert phi["velocity"].shape == (9,) and phi["height"].shape == (1,)
    assert abs(float(np.concatenate([phi[f] for f in feats]) @ w) - cost.value(x)) < 1e-9


def test_neural_cost_gradient(carry, tmp_path):
    path = str(tmp_path / "nn.json")
    cli("train", "--style", "sad", "--cost", "nn", "--labels", "4", "--tasks", "carry", "-o", path)
    nn = sc.load_cost(path, carry)
    assert nn.kind == "neural" and nn.style == "sad"
    assert sc.NeuralCost.load(path, carry).value(sc.plan(carry, 0)[0]) == nn.value(
        sc.plan(carry, 0)[0])
    assert nn.weights is None and nn.T is None
    x, _ = sc.plan(carry, 1)
    v, g = nn.value_and_gradient(x)
    fd = finite_difference(nn, x)
    assert np.max(np.abs(g - fd)) <= 1e-5 * max(1.0, np.max(np.abs(fd)))


def test_simulate_shapes(carry):
    x, _ = sc.plan(carry, 0)
    m = sc.simulate(carry, x, hold_s=0.25)
    n = m["times"].shape[0]
    assert n > 100 and m["times"][-1] >= 3.0
    for key, shape in (("joints", (n, 7)), ("joint_velocities", (n, 7)), ("torques", (n, 7)),
                       ("ee_position", (n, 3)), ("ee_quaternion", (n, 4)),
                       ("ee_velocity", (n, 3)), ("ee_direction", (n, 3)),
                       ("waypoint_times", (10,)), ("waypoint_joints", (10, 7)),
                       ("waypoint_ee_position", (10, 3))):
        assert m[key].shape == shape, key
        assert m[key].dtype == np.float64 and m[key].flags["C_CONTIGUOUS"]
    assert np.allclose(np.linalg.norm(m["ee_quaternion"], axis=1), 1.0)
    assert m["ok"] and m["report"]["max_joint_error_rad"] < 0.05
    assert np.max(np.abs(m["waypoint_joints"] - x)) < 0.05


def test_render_frame_and_clip(carry, tmp_path):
    x, _ = sc.plan(carry, 0)
    im = sc.render_frame(carry, x, width=160, height=120)
    assert im.shape == (120, 160, 3) and im.dtype == np.uint8
    assert im.std() > 5  # a scene, not a blank image
    r = sc.render(carry, x, str(tmp_path / "clip.png"), width=160, height=120)
    assert os.path.getsize(r["path"]) > 1000 and r["width"] == 160


def sad_rule(q):
    def mean_z(m):
        return sum(p[2] for p in m["ee_position"]) / len(m["ee_position"])
    za, zb = mean_z(q["a"]), mean_z(q["b"])
    return "tie" if abs(za - zb) < 1e-3 else ("A" if za < zb else "B")


def test_python_rater_equals_the_external_protocol(tmp_path):
    seen = []

    def rater(q):
        assert q["a"]["waypoints"].shape == (10, 7) and q["a"]["ee_position"].shape[1] == 3
        assert q["question"] == "Which robot looks more sad?"
        seen.append(q["id"])
        return sad_rule(q)

    log = str(tmp_path / "py.jsonl")
    r = sc.train("sad", rater=rater, labels=8, tasks=["carry"], seed=2, label_log=log)
    assert r["labels"] == 8 and len(seen) == 8
    ext = str(tmp_path / "ext.json")
    cli("train", "--style", "sad", "--labels", "8", "--tasks", "carry", "--seed", "2",
        "--rater", "external", "--rater-command", "/usr/bin/python3 " + HERE + "/sad_rater.py",
        "-o", ext)
    want = json.load(open(ext))["weights"]
    assert np.array_equal(r["cost"].weights, np.array(want))
    assert sum(1 for _ in open(log)) == 8


class Stop(Exception):
    pass


def test_a_raising_rater_stops_training_and_keeps_the_answers(tmp_path):
    calls = []

    def rater(q):
        if len(calls) == 5:
            raise Stop("enough")
        calls.append(q["id"])
        return sad_rule(q)

    log = str(tmp_path / "stop.jsonl")
    with pytest.raises(Stop, match="enough"):
        sc.train("sad", rater=rater, labels=8, tasks=["carry"], label_log=log)
    assert sum(1 for _ in open(log)) == 5
    with pytest.raises(ValueError, match="exists; give resume=True"):
        sc.train("sad", rater=rater, labels=8, tasks=["carry"], label_log=log)
    # Resuming replays the 5 answers and asks only the rest.
    calls.clear()
    r = sc.train("sad", rater=lambda q: calls.append(q["id"]) or sad_rule(q), labels=8,
                 tasks=["carry"], label_log=log, resume=True)
    assert r["labels"] == 8 and len(calls) == 3
    with pytest.raises(ValueError, match='expected "A", "B" or "tie"'):
        sc.train("sad", rater=lambda q: "maybe", labels=4, tasks=["carry"])


def test_bad_inputs(carry, tmp_path):
    x, _ = sc.plan(carry, 0)
    with pytest.raises(ValueError, match=r"waypoints: expected shape \(T, 7\), got \(10, 6\)"):
        sc.simulate(carry, x[:, :6])
    with pytest.raises(ValueError, match=r"waypoints: expected shape \(T, 7\), got \(70,\)"):
        sc.FeaturizedCost(carry, ["height"], np.ones(1)).value(x.ravel())
    bad = x.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match="waypoints: expected finite values"):
        sc.simulate(carry, bad)
    with pytest.raises(ValueError, match=r"weights: expected a float array of shape \(12,\)"):
        sc.FeaturizedCost(carry, ["radius", "height", "orientation", "velocity"], np.ones(3))
    with pytest.raises(ValueError, match="unknown feature|feature"):
        sc.FeaturizedCost(carry, ["elegance"], np.ones(1))
    with pytest.raises(ValueError, match="nosuchtask.yaml: file not found"):
        sc.load_task("nosuchtask")
    with pytest.raises(ValueError, match="has no instance 'nowhere'"):
        sc.plan(carry, "nowhere")
    bad_yaml = tmp_path / "bad.yaml"
    bad_yaml.write_text("name: x\nseed: [1, 2]\ntasks: [{task: carry}]\nstyles: [{name: sad}]\n")
    with pytest.raises(ValueError, match=r"bad.yaml:2: seed: "):
        sc.run_experiment(str(bad_yaml), str(tmp_path / "out"))
    with pytest.raises(TypeError):
        sc.train("sad", rater=42)
    # train's configuration keywords take the experiment files' keys and bounds.
    with pytest.raises(ValueError, match=r"^T: expected an integer in \[3, 1000\], got 1000000"):
        sc.train("sad", T=10**6)
    with pytest.raises(ValueError, match=r"^lambda: expected a finite number >= 0, got -1"):
        sc.train("sad", lam=-1)
    with pytest.raises(ValueError, match=r"^neural.steps: expected an integer >= 1, got 0"):
        sc.train("sad", kind="neural", neural={"steps": 0})
    with pytest.raises(ValueError, match=r"^strategy: expected one of random, information_gain"):
        sc.train("sad", strategy="magic")
    with pytest.raises(ValueError, match=r"^kind: expected one of featurized, neural"):
        sc.train("sad", kind="quadratic")
    with pytest.raises(TypeError, match=r"unexpected argument 'labelz'"):
        sc.train("sad", labelz=4)
    with pytest.raises(TypeError, match=r"^labels: expected an integer"):
        sc.train("sad", labels="8")
    # A message quoting invalid UTF-8 from the input keeps its text (the bad bytes replaced).
    bad_key = tmp_path / "utf8.yaml"
    bad_key.write_bytes(b"scene: carry\nT: 10\n\xff\xfe: 1\n")
    with pytest.raises(ValueError, match=r"utf8.yaml:3: \ufffd\ufffd: unknown key"):
        sc.load_task(str(bad_key))


def test_arguments_get_the_clis_bounds(carry, tmp_path):
    """Issue 29's python_api_misuse.py: each argument is checked, the error names it."""
    x, _ = sc.plan(carry, "left_to_right")
    nan, inf = float("nan"), float("inf")
    with pytest.raises(ValueError, match=r"^time: expected a finite number >= 0, got nan"):
        sc.render_frame(carry, x, time=nan)
    with pytest.raises(ValueError, match=r"^fps: expected a positive number <= 240, got inf"):
        sc.render(carry, x, str(tmp_path / "a.png"), fps=inf)
    for d in (inf, nan, 1e-300, -1.0, 601.0):
        with pytest.raises(ValueError, match=r"^duration: expected 0 \(the task's\) or 0.001 to 600 s"):
            sc.plan(carry, 0, duration=d)
        with pytest.raises(ValueError, match=r"^duration: "):
            sc.simulate(carry, x, duration=d)
    for T in (-5, 1, 1001):
        with pytest.raises(ValueError, match=r"^T: expected 0 \(the task's\) or 3 to 1000 waypoints, got %d" % T):
            sc.plan(carry, 0, T=T)
    with pytest.raises(ValueError, match=r"^T: expected 3 to 1000 waypoints, got -5"):
        sc.feature_dimension(["velocity"], T=-5)
    cost = sc.FeaturizedCost(carry, ["height"], np.ones(1))
    with pytest.raises(ValueError, match=r"^lam: expected a finite number >= 0, got -1"):
        sc.plan(carry, 0, cost=cost, lam=-1)
    with pytest.raises(ValueError, match=r"^lam: expected a finite number >= 0, got inf"):
        sc.plan(carry, 0, cost=cost, lam=inf)
    with pytest.raises(ValueError, match=r"^instance: expected 0 to 4, got 100000000000000000000"):
        sc.plan(carry, 10**20)
    with pytest.raises(TypeError, match=r"^cost: expected a stylecost Cost .* got str"):
        sc.plan(carry, 0, cost="sad")
    with pytest.raises(ValueError, match=r"^beta: expected a finite number >= 0, got inf"):
        sc.SimulatedRater("sad", beta=inf)
    with pytest.raises(ValueError, match=r"^lapse: expected a number in \[0, 1\], got 2"):
        sc.SimulatedRater("sad", lapse=2)
    # Inside the bounds all still works: the end of the motion, the task's T and duration.
    assert sc.render_frame(carry, x, time=1e9).shape == (480, 640, 3)
    assert sc.plan(carry, 0, T=0, duration=0)[0].shape == (10, 7)


def test_run_experiment_and_metrics(tmp_path):
    exp = os.path.join(HERE, "..", "..", "..", "tests", "data", "sweep", "tiny.yaml")
    s = sc.run_experiment(exp, str(tmp_path / "run"))
    assert s["plans"] == 2 and s["plans_failed"] == 0 and s["labels_asked"] == 8
    m = sc.read_metrics(s["out_dir"])
    assert m["experiment"] == "tiny" and m["learning"][0]["labels"] == 8


def test_planning_releases_the_gil(carry):
    # While one thread plans, a pure-Python thread must keep running. It can only run
    # while it holds the GIL, so with the GIL held through `plan` it would run only in
    # the short gaps between calls (a 5 ms switch interval per ~100 ms call). This
    # checks the property, not a speed-up: wall-time ratios depend on the machine's
    # load (tools/python/bench_plan.py measures the two-thread speed-up).
    name = carry.instances[0].name
    sc.plan(carry, name, T=60)  # warm up (loads the scene)
    window = {}

    def work():
        window["start"] = time.perf_counter()
        for _ in range(6):
            sc.plan(carry, name, T=60)
        window["end"] = time.perf_counter()

    samples = []
    planner = threading.Thread(target=work)
    planner.start()
    while planner.is_alive():
        samples.append(time.perf_counter())
    planner.join()
    t0, t1 = window["start"], window["end"]
    bin_s = 0.005
    bins = int((t1 - t0) / bin_s)
    covered = {int((t - t0) / bin_s) for t in samples if t0 <= t < t1}
    coverage = len(covered) / bins
    # Released: ~0.98 on two cores. Held: ~0.1 (one 5 ms slice per call).
    assert bins >= 40, (t1 - t0)
    assert coverage > 0.5, (coverage, bins)


def test_blended_costs_plan_as_the_cli(tmp_path):
    """plan(task, instance, [(cost, weight), ...]) blends learned costs as `plan --cost F:W`."""
    task = sc.load_task("handover")
    data = os.path.join(HERE, "..", "..", "..", "tests", "data", "learned_costs")
    files = [os.path.join(data, f) for f in ("trajectory_hesitant_bench11.cost.json",
                                             "neural_motion_sad_bench11.cost.json")]
    a, b = (sc.load_cost(f, task) for f in files)
    got, r = sc.plan(task, "table_near_to_person", [(a, 0.7), (b, 0.3)])
    assert r["ok"], r["message"]
    assert set(r["cost_terms"]) == {"hesitant", "sad", "ssd"}
    t = r["cost_terms"]
    assert abs(r["cost"] - (0.7 * t["hesitant"] + 0.3 * t["sad"] + t["ssd"])) < 1e-9
    out = tmp_path / "blend.json"
    cli("plan", "handover", "--instance", "table_near_to_person", "--cost", files[0] + ":0.7",
        "--cost", files[1] + ":0.3", "-o", str(out))
    assert np.max(np.abs(got - np.array(json.load(open(out))["waypoints_rad"]))) <= 1e-12
    with pytest.raises(ValueError, match=r"cost\[1\] weight: expected a finite number >= 0"):
        sc.plan(task, 0, [(a, 1.0), (b, -0.5)])
    with pytest.raises(ValueError, match=r"cost\[0\]: expected a \(cost, weight\) tuple"):
        sc.plan(task, 0, [a])


def test_pretrain_from_label_logs(tmp_path):
    """pretrain() learns a body from other styles' label logs; train() starts from it."""
    logs = []
    for style in ("happy", "sad"):
        log = str(tmp_path / (style + ".jsonl"))
        sc.train(style, kind="neural", labels=4, batch=4, tasks=["handover"], label_log=log,
                 neural={"steps": 20})
        logs.append(log)
    body = str(tmp_path / "body.json")
    r = sc.pretrain(logs, body, steps=60)
    assert r["styles"] == ["happy", "sad"] and r["pairs"] == [4, 4] and r["skipped"] == 0
    cost_file = str(tmp_path / "hesitant.json")
    sc.train("hesitant", kind="neural", labels=4, batch=4, tasks=["handover"], out=cost_file,
             neural={"steps": 20, "pretrained": body})
    b, c = json.load(open(body)), json.load(open(cost_file))
    hidden = 21 * 42 + 42 + 42 * 21 + 21  # the hidden layers' parameters come first
    assert c["params"][:hidden] == b["params"][:hidden]
    assert c["training"]["pretrained"]["styles"] == ["happy", "sad"]
    with pytest.raises(ValueError, match="no such label log"):
        sc.pretrain([str(tmp_path / "none.jsonl")], str(tmp_path / "x.json"))
    with pytest.raises(TypeError, match="unexpected argument 'stepz'"):
        sc.pretrain(logs, str(tmp_path / "x.json"), stepz=3)


def test_robots_plan_as_the_cli(tmp_path):
    for robot, dof in (("panda", 7), ("ur5e", 6)):
        t = sc.load_task("handover", robot=robot)
        assert t.robot == robot and t.dof == dof and len(t.joint_names) == dof
        out = tmp_path / (robot + ".json")
        cli("plan", "handover", "--robot", robot, "--instance", "table_near_to_person", "-o",
            str(out))
        want = np.array(json.load(open(out))["waypoints_rad"])
        got, result = sc.plan(t, "table_near_to_person")
        assert result["ok"] and got.shape == (10, dof)
        assert np.max(np.abs(got - want)) <= 1e-12
        tracked = sc.simulate(t, got)
        assert tracked["ok"], tracked["report"]
        assert tracked["joints"].shape[1] == dof
    with pytest.raises(ValueError, match="robot 'ur3' is not a shipped robot"):
        sc.load_task("carry", robot="ur3")
