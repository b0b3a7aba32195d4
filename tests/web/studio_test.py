#!/usr/bin/python3
"""The style studio (stylecost studio) in headless Chromium, driven by Selenium.

Usage: studio_test.py --stylecost BIN --work DIR [--moves N] [--report FILE]
                      [--run RUN_DIR --task T --instance I --robot R]

--run: only the latency figures, with the sliders of a run's learned costs (a benchmark, as
tools/bench/README.md runs it); the checks below need the default costs.

- The page loads, draws the scene with three.js (WebGL) and shows the first motion.
- A slider dragged and released replans with its weight: the view's motion and the drawn
  pixels change, and the page's figures follow the reply.
- N slider releases at other weights: each gives a new motion; the latencies from release to
  the new motion drawn (the page's own clock) go to the report (median, p90; not asserted: a
  figure, not a test of this machine's load).
- Bad requests: a negative or unknown weight (400 naming the field), no token (401), a
  foreign Host (403), an export name with a path (400).
- An export writes a trajectory with the blend's provenance, the same waypoints as
  `stylecost plan` with those --cost weights, a video, and a blend file that `stylecost plan
  --cost` takes to the same waypoints again.
"""
import argparse
import base64
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from web_test import Label, browser, check, fail  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(os.path.dirname(HERE), "data", "learned_costs")
HES = os.path.join(DATA, "trajectory_hesitant_bench11.cost.json")
SAD = os.path.join(DATA, "neural_motion_sad_bench11.cost.json")


def post(url, body, headers=None):
    h = {"Content-Type": "application/json"}
    h.update(headers or {})
    req = urllib.request.Request(url, data=json.dumps(body).encode(), headers=h, method="POST")
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"{}")


def wait_for(d, script, timeout=60, what=""):
    deadline = time.time() + timeout
    while time.time() < deadline:
        v = d.execute_script(script)
        if v:
            return v
        time.sleep(0.05)
    fail("timed out waiting for " + (what or script) + "; page error: " +
         str(d.execute_script("return document.getElementById('error').textContent")))


def canvas_png(d):
    data = d.execute_script("return document.querySelector('#view canvas').toDataURL('image/png')")
    return base64.b64decode(data.split(",", 1)[1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stylecost", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--moves", type=int, default=8)
    ap.add_argument("--report")
    ap.add_argument("--run")
    ap.add_argument("--task", default="carry")
    ap.add_argument("--instance", default="left_to_right")
    ap.add_argument("--robot", default="jaco7")
    a = ap.parse_args()
    work = os.path.join(a.work, "studio")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "exports")
    costs = ["--run", a.run] if a.run else ["--cost", HES + ":0", "--cost", SAD + ":0"]
    s = Label([a.stylecost, "studio", "--port", "0", "--task", a.task, "--robot", a.robot] +
              ([] if a.run else ["--task", "handover"]) + costs + ["-o", out], "studio: open ")
    d = browser()
    try:
        d.set_window_size(1200, 800)
        d.get(s.url)
        wait_for(d, "return window.studio && window.studio.ready && window.studio.motions >= 1",
                 what="the first motion")
        names = [c["name"] for c in d.execute_script(
            "return fetch(api('/api/studio/setup')).then(r => r.json())")["costs"]]
        if a.run:  # the run's first cost starts at 1: begin from SSD alone, then the instance
            d.execute_script("""for (const el of document.querySelectorAll('#sliders input'))
                                  if (el.id !== 'w-lambda') el.value = 0;
                                const i = document.getElementById('instance');
                                i.value = arguments[0]; i.dispatchEvent(new Event('change'));""",
                             a.instance)
            wait_for(d, "return window.studio.latencies.length >= 1", what="the SSD motion")
            d.execute_script("window.studio.latencies = []; window.studio.parts = []")
        first = d.execute_script("return window.studio.last")
        check(first["status"] == "success", "first plan: " + str(first))
        check(first["cost"] == "1 * ssd", "all weights 0 plan SSD alone: " + first["cost"])
        png0 = canvas_png(d)
        check(len(set(png0)) > 50 and len(png0) > 5000, "the canvas is drawn (WebGL)")
        # Drag the first slider to the right and release it: a real pointer gesture.
        slider = d.find_element(By.ID, "w-" + names[0])
        w = slider.size["width"]
        ActionChains(d).move_to_element_with_offset(slider, -w // 2 + 2, 0).click_and_hold() \
            .move_by_offset(w // 2, 0).move_by_offset(w // 4, 0).release().perform()
        wait_for(d, "return window.studio.latencies.length >= 1", what="the replanned motion")
        last = d.execute_script("return window.studio.last")
        hes = float(d.execute_script("return document.getElementById('w-%s').value" % names[0]))
        check(hes > 0.5, "the slider moved: %s" % hes)
        check(abs(last["weights"][names[0]] - hes) < 1e-9, "the plan has the slider's weight")
        check("style" in last["cost"], "blend: " + last["cost"])
        check(last["status"] == "success", "replanned: " + str(last))
        diff = max(abs(x - y) for x, y in zip(last["mid_pose"], first["mid_pose"]))
        check(diff > 1e-3, "the motion changed with the weight (mid pose moved %.4f)" % diff)
        # The view shows it: its pixels differ from the SSD motion's at the same moment.
        d.execute_script("document.getElementById('play').click()")  # pause
        png1 = canvas_png(d)
        check(png1 != png0, "the view updated")
        figures = d.find_element(By.ID, "figures").text
        check("plan (ms)" in figures and "%d" % last["iterations"] in figures, figures)
        d.execute_script("document.getElementById('play').click()")
        # More releases at other weights: clicks along both sliders.
        rng_positions = [0.1, 0.7, 0.3, 0.9, 0.5, 0.2, 0.8, 0.4, 0.6, 0.15]
        for k in range(a.moves):
            el = d.find_element(By.ID, "w-" + names[k % len(names)])
            before = d.execute_script("return window.studio.latencies.length")
            value = el.get_attribute("value")
            pos = rng_positions[k % len(rng_positions)]
            if abs(pos * float(el.get_attribute("max")) - float(value)) < 0.3 * float(el.get_attribute("max")):
                pos = (pos + 0.45) % 0.9 + 0.05  # a click on the thumb would not move it
            x = int(el.size["width"] * (pos - 0.5))
            ActionChains(d).move_to_element_with_offset(el, x, 0).click().perform()
            check(el.get_attribute("value") != value,
                  "release %d: the click moved %s from %s" % (k, el.get_attribute("id"), value))
            wait_for(d, "return window.studio.latencies.length > %d" % before,
                     what="motion after release %d" % k)
        st = d.execute_script("return window.studio")
        check(st["errors"] == 0, "no failed requests: %s" % st["errors"])
        lat = st["latencies"]
        check(len(lat) == a.moves + 1, "a latency per release: %s" % lat)
        for p in st["parts"]:
            srv = sum(p["server"].values())
            print("reply %.0f ms: server %.0f (plan %.0f in %d iterations%s, track %.0f), else "
                  "%.0f; drawn %.0f" % (p["reply"], srv, p["server"]["plan"], p["iterations"],
                                        ", warm" if p["warm"] else "", p["server"]["track"],
                                        p["reply"] - srv, p["drawn"]))
        fm = sorted(st["frameMs"])
        print("frame interval median %.1f ms" % fm[len(fm) // 2])
        lat_sorted = sorted(lat)
        report = {"releases": len(lat), "latency_ms": lat, "parts": st["parts"],
                  "median_ms": statistics.median(lat),
                  "p90_ms": lat_sorted[min(len(lat) - 1, int(0.9 * len(lat)))],
                  "costs": names, "task": a.task, "instance": a.instance, "robot": a.robot}
        print(json.dumps({k: v for k, v in report.items() if k != "parts"}, indent=1))
        if a.report:
            with open(a.report + ".tmp", "w") as f:
                json.dump(report, f, indent=1)
            os.replace(a.report + ".tmp", a.report)
        if a.run:
            return
        # Bad requests.
        base = s.base()
        tok = {"X-Stylecost-Token": s.token()}
        body = {"task": "carry", "instance": "left_to_right"}
        for extra, want in [({"weights": {"hesitant": -1}}, "weights.hesitant: expected a number"),
                            ({"weights": {"happy": 1}}, "weights.happy: no such cost"),
                            ({"lambda": "x"}, "lambda: expected a number"),
                            ({"instance": "nowhere"}, "has no instance 'nowhere'")]:
            code, j = post(base + "/api/studio/plan", dict(body, **extra), tok)
            check(code in (400, 404) and want in j.get("error", ""), "%s -> %s %s" % (extra, code, j))
        code, j = post(base + "/api/studio/plan", body)
        check(code == 401, "no token: %s" % code)
        code, j = post(base + "/api/studio/plan", body, dict(tok, Host="evil.example"))
        check(code == 403, "foreign Host: %s" % code)
        code, j = post(base + "/api/studio/export", dict(body, name="../x"), tok)
        check(code == 400 and "name:" in j["error"], "export name: %s %s" % (code, j))
        # Export: the blend's trajectory and video; the same waypoints as stylecost plan.
        blend = dict(body, weights={"hesitant": 0.7, "sad": 0.3}, lambda_=None)
        blend.pop("lambda_")
        blend["lambda"] = 2
        code, j = post(base + "/api/studio/export", dict(blend, name="blend", video=True), tok)
        check(code == 200, "export: %s %s" % (code, j))
        traj = json.load(open(os.path.join(out, "blend.json")))
        check(traj["cost"] == "0.7 * hesitant + 0.3 * sad + 2 * ssd", traj["cost"])
        check([f["weight"] for f in traj["cost_files"]] == [0.7, 0.3], str(traj["cost_files"]))
        check(os.path.getsize(os.path.join(out, "blend.mp4")) > 10000, "the video")
        ref = os.path.join(work, "plan.json")
        r = subprocess.run([a.stylecost, "plan", "carry", "--instance", "left_to_right", "-o", ref,
                            "--cost", HES + ":0.7", "--cost", SAD + ":0.3", "--lambda", "2"],
                           capture_output=True, text=True)
        check(r.returncode == 0, r.stdout + r.stderr)
        want = json.load(open(ref))["waypoints_rad"]
        got = traj["waypoints_rad"]
        dev = max(abs(x - y) for ra, rb in zip(want, got) for x, y in zip(ra, rb))
        check(dev < 1e-9, "studio export = stylecost plan (max difference %.3g rad)" % dev)
        # The exported blend file plans the same motion again.
        blend_file = os.path.join(out, "blend.blend.yaml")
        check(blend_file in j["files"], "export lists its blend file: %s" % j["files"])
        again = os.path.join(work, "again.json")
        r = subprocess.run([a.stylecost, "plan", "carry", "--instance", "left_to_right", "-o",
                            again, "--cost", blend_file], capture_output=True, text=True)
        check(r.returncode == 0, r.stdout + r.stderr)
        check(json.load(open(again))["waypoints_rad"] == got, "the blend file replans the export")
        with open(os.path.join(work, "view.png"), "wb") as f:
            f.write(png1)
    finally:
        d.quit()
        s.kill()
    print("studio: OK")


if __name__ == "__main__":
    main()
