#!/usr/bin/env python3
"""Learn a sad featurized cost from the built-in simulated rater, plan a held-out instance of
the carry task with it and with SSD, execute both in MuJoCo, plot the hand's height over time
(matplotlib) and save a frame of each.

  PYTHONPATH=build/python /usr/bin/python3 tools/python/examples/plan_with_learned_cost.py [OUT_DIR]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import stylecost as sc  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "out/python_example"
os.makedirs(out, exist_ok=True)

task = sc.load_task("carry")
log = os.path.join(out, "sad.labels.jsonl")
if os.path.exists(log):
    os.remove(log)
learned = sc.train("sad", rater=sc.SimulatedRater("sad", seed=1), labels=16, tasks=["carry"],
                   label_log=log, out=os.path.join(out, "sad.json"))
cost = learned["cost"]
print("learned w_sad from %d labels in %.1f s:" % (learned["labels"], learned["seconds"]),
      ", ".join("%s %.3f" % (l, w) for l, w in zip(cost.weight_labels, cost.weights)))

inst = [i for i in task.instances if i.split == "held_out"][0]
fig, ax = plt.subplots(figsize=(6, 3.2))
for name, c in (("SSD", None), ("learned sad", cost)):
    x, result = sc.plan(task, inst, cost=c)
    print("%-12s %s: %s, %d iterations, %.1f ms, clearance %.3f m" % (
        name, inst.name, result["status"], result["iterations"], 1e3 * result["wall_time_s"],
        result["min_clearance_m"]))
    m = sc.simulate(task, x)
    ax.plot(m["times"], m["ee_position"][:, 2], label=name)
    frame = sc.render_frame(task, x, time=1.5, width=480, height=360)
    plt.imsave(os.path.join(out, "frame_%s.png" % name.replace(" ", "_")), frame)
ax.set_xlabel("time (s)")
ax.set_ylabel("hand height (m, world)")
ax.set_title("carry / %s" % inst.name)
ax.grid(alpha=0.3)
ax.legend()
fig.savefig(os.path.join(out, "hand_height.png"), dpi=110, bbox_inches="tight")
print("wrote %s/hand_height.png, frame_SSD.png, frame_learned_sad.png, sad.json" % out)
