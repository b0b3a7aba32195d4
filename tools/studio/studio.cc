#include "tools/studio/studio.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "core/file_util.h"
#include "core/trajectory_io.h"
#include "learn/query_pool.h"
#include "sim/mujoco_model.h"
#include "sim/video.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tools/cli/command_util.h"

namespace fs = std::filesystem;

namespace stylecost {
using nlohmann::json;

namespace {

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Rounded for the wire: 0.01 mm and 1e-5 of a unit quaternion are below what a view shows.
double R5(double v) { return std::round(v * 1e5) / 1e5; }

StudioReply Bad(int status, const std::string& what) { return {status, {{"error", what}}}; }

const char* GeomType(int t) {
  switch (t) {
    case mjGEOM_PLANE:
      return "plane";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return nullptr;  // height fields and others: not drawn
  }
}

// A geom's world pose: position (m) and quaternion (w, x, y, z).
void PushPose(const mjModel* m, const mjData* d, int g, std::vector<double>* out) {
  double quat[4];
  mju_mat2Quat(quat, d->geom_xmat + 9 * g);
  for (int k = 0; k < 3; ++k) out->push_back(R5(d->geom_xpos[3 * g + k]));
  for (int k = 0; k < 4; ++k) out->push_back(R5(quat[k]));
}

bool GoodExportName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.')) return false;
  return s[0] != '.';
}

}  // namespace

struct Studio::TaskState {
  Task task;
  std::shared_ptr<const MujocoModel> model;
  std::vector<Instance> instances;
  std::unique_ptr<Planner> planner;
  mjData* d = nullptr;       // kinematics of the view's frames (under mu_)
  std::vector<int> dynamic;  // visible geoms that move with the arm
  json scene;                // Scene()'s reply
  int ee_site = -1;
  // The last successful optimum of each instance: the next plan's initial guess (a slider
  // step moves the optimum a little).
  std::map<std::string, Eigen::MatrixXd> warm;
  ~TaskState() {
    if (d) mj_deleteData(d);
  }
};

struct Studio::Costs {
  std::vector<StyleCost> styles;  // one per slider
};

struct Studio::Request {
  TaskState* t = nullptr;
  const Instance* inst = nullptr;
  std::vector<double> weights;  // per slider, >= 0
  double lambda = 1;
  long long seq = -1;
};

Studio::~Studio() = default;

Studio::Studio(StudioOptions o) : o_(std::move(o)), costs_(std::make_unique<Costs>()) {
  if (!(o_.fps > 0 && o_.fps <= 120)) throw InputError("--fps: expected 0 < fps <= 120");
  if (!(o_.lambda >= 0 && std::isfinite(o_.lambda)))
    throw InputError("--lambda: expected a number >= 0");
  if (o_.tasks.empty()) throw InputError("--task: expected at least one task");
  for (const std::string& name : o_.tasks) {
    auto t = std::make_unique<TaskState>();
    t->task = LoadTask(ResolveTaskPath(name));
    t->model = LoadScene(t->task.scene_path, o_.robot);
    t->instances = ResolveInstances(t->task, t->model->world(), o_.seed);
    t->planner = std::make_unique<Planner>(t->model->world(), o_.planner);
    // The cost files, checked against this task's T (InputError naming the file).
    CostBlend blend = MakeCostBlend(o_.costs.empty() ? std::vector<std::string>{"ssd"} : o_.costs,
                                    t->model->world().robot, o_.lambda, t->task.T, "--cost");
    if (costs_->styles.empty() && !blend.styles.empty()) {
      o_.lambda = blend.lambda;  // a blend file's own, else --lambda
      costs_->styles = std::move(blend.styles);
      // A slider is named by its style; by its file's stem when two costs have one style
      // ("happy_neural.cost.json" -> "happy_neural"), and numbered when that is taken too.
      std::map<std::string, int> per_style, seen;
      for (const StyleCost& c : costs_->styles) ++per_style[c.style];
      for (size_t i = 0; i < costs_->styles.size(); ++i) {
        const json& f = blend.files[i];
        std::string n = costs_->styles[i].style.empty() ? "style" : costs_->styles[i].style;
        if (per_style[costs_->styles[i].style] > 1) {
          n = fs::path(f["file"].get<std::string>()).filename().string();
          n = n.substr(0, n.find('.'));
        }
        if (const int k = ++seen[n]; k > 1) n += "_" + std::to_string(k);
        names_.push_back(n);
        files_.push_back({{"name", n},
                          {"file", f["file"]},
                          {"style", costs_->styles[i].style},
                          {"kind", costs_->styles[i].kind_name()},
                          {"weight", f["weight"]}});
      }
    }
    const mjModel* m = t->model->model();
    t->d = mj_makeData(m);
    t->ee_site = mj_name2id(m, mjOBJ_SITE, "ee");
    // The scene at the first instance's start: static geoms keep this pose.
    const Eigen::VectorXd& q0 = t->instances.at(0).start;
    for (int i = 0; i < m->nq; ++i) t->d->qpos[i] = q0[i];
    mj_forward(m, t->d);
    json geoms = json::array(), meshes = json::object();
    for (int g = 0; g < m->ngeom; ++g) {
      const char* type = GeomType(m->geom_type[g]);
      const float* rgba =
          m->geom_matid[g] >= 0 ? m->mat_rgba + 4 * m->geom_matid[g] : m->geom_rgba + 4 * g;
      if (!type || m->geom_group[g] > 2 || rgba[3] <= 0) continue;  // MuJoCo's hidden groups
      const bool dynamic = m->body_weldid[m->geom_bodyid[g]] != 0;
      std::vector<double> pose;
      PushPose(m, t->d, g, &pose);
      json j = {{"id", g},
                {"name", MjName(m, mjOBJ_GEOM, g)},
                {"type", type},
                {"size", {m->geom_size[3 * g], m->geom_size[3 * g + 1], m->geom_size[3 * g + 2]}},
                {"rgba", {rgba[0], rgba[1], rgba[2], rgba[3]}},
                {"dynamic", dynamic},
                {"pose", pose}};
      if (m->geom_type[g] == mjGEOM_MESH) {
        const int k = m->geom_dataid[g];
        j["mesh"] = k;
        const std::string key = std::to_string(k);
        if (!meshes.contains(key)) {
          std::vector<double> v;
          std::vector<int> f;
          for (int i = 0; i < 3 * m->mesh_vertnum[k]; ++i)
            v.push_back(R5(m->mesh_vert[3 * m->mesh_vertadr[k] + i]));
          for (int i = 0; i < 3 * m->mesh_facenum[k]; ++i)
            f.push_back(m->mesh_face[3 * m->mesh_faceadr[k] + i]);
          meshes[key] = {{"vertices", v}, {"faces", f}};
        }
      }
      if (dynamic) t->dynamic.push_back(g);
      geoms.push_back(std::move(j));
    }
    json camera = nullptr;
    const int cam = mj_name2id(m, mjOBJ_CAMERA, "front");
    if (cam >= 0) {
      double quat[4];
      mju_mat2Quat(quat, t->d->cam_xmat + 9 * cam);
      camera = {
          {"pos",
           {t->d->cam_xpos[3 * cam], t->d->cam_xpos[3 * cam + 1], t->d->cam_xpos[3 * cam + 2]}},
          {"quat", {quat[0], quat[1], quat[2], quat[3]}},
          {"fovy", m->cam_fovy[cam]}};
    }
    json inst = json::array();
    for (const Instance& i : t->instances) inst.push_back({{"name", i.name}, {"split", i.split}});
    t->scene = {{"task", t->task.name}, {"geoms", geoms},    {"meshes", meshes},
                {"camera", camera},     {"instances", inst}, {"dynamic", t->dynamic}};
    tasks_.push_back(std::move(t));
  }
}

json Studio::Setup() const {
  json tasks = json::array();
  for (const auto& t : tasks_) {
    json inst = json::array();
    for (const Instance& i : t->instances) inst.push_back({{"name", i.name}, {"split", i.split}});
    tasks.push_back({{"name", t->task.name},
                     {"T", t->task.T},
                     {"duration", t->task.duration},
                     {"instances", inst}});
  }
  return {
      {"tasks", tasks},
      {"costs", files_.is_null() ? json::array() : files_},
      {"lambda", o_.lambda},
      {"robot", tasks_[0]->model->robot_spec().name.empty() ? tasks_[0]->model->name()
                                                            : tasks_[0]->model->robot_spec().name},
      {"fps", o_.fps},
      {"exports", !o_.out.empty()}};
}

StudioReply Studio::Scene(const std::string& task) const {
  for (const auto& t : tasks_)
    if (t->task.name == task) return {200, t->scene};
  return Bad(404, "task: no task '" + task.substr(0, 64) + "' in this studio");
}

StudioReply Studio::Parse(const json& b, Request* r) const {
  if (!b.contains("task") || !b["task"].is_string()) return Bad(400, "task: expected a task name");
  for (const auto& t : tasks_)
    if (t->task.name == b["task"].get<std::string>()) r->t = t.get();
  if (!r->t) return Bad(404, "task: no task '" + b["task"].get<std::string>().substr(0, 64) + "'");
  if (!b.contains("instance") || !b["instance"].is_string())
    return Bad(400, "instance: expected an instance name");
  for (const Instance& i : r->t->instances)
    if (i.name == b["instance"].get<std::string>()) r->inst = &i;
  if (!r->inst)
    return Bad(404, "instance: task " + r->t->task.name + " has no instance '" +
                        b["instance"].get<std::string>().substr(0, 64) + "'");
  r->weights.assign(names_.size(), 0.0);
  if (b.contains("weights")) {
    if (!b["weights"].is_object())
      return Bad(400, "weights: expected an object {cost name: weight}");
    for (const auto& [k, v] : b["weights"].items()) {
      const auto it = std::find(names_.begin(), names_.end(), k);
      if (it == names_.end()) {
        std::string have;
        for (const auto& n : names_) have += (have.empty() ? "" : ", ") + n;
        return Bad(400, "weights." + k.substr(0, 64) + ": no such cost (the studio has: " +
                            (have.empty() ? "none, SSD alone" : have) + ")");
      }
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0 ||
          v.get<double>() > 100)
        return Bad(400, "weights." + k + ": expected a number in [0, 100]");
      r->weights[it - names_.begin()] = v.get<double>();
    }
  }
  r->lambda = o_.lambda;
  if (b.contains("lambda")) {
    const json& l = b["lambda"];
    if (!l.is_number() || !std::isfinite(l.get<double>()) || l.get<double>() < 0 ||
        l.get<double>() > 100)
      return Bad(400, "lambda: expected a number in [0, 100]");
    r->lambda = l.get<double>();
  }
  if (b.contains("seq")) {
    if (!b["seq"].is_number_integer()) return Bad(400, "seq: expected an integer");
    r->seq = b["seq"].get<long long>();
  }
  return {200, nullptr};
}

// The blend of the request's weights (a cost at weight 0 is left out; none: SSD alone) and, in
// *files, CostBlend::files' entries of the costs it holds.
WeightedSumCost Studio::BlendOf(const Request& r, json* files) const {
  std::vector<std::pair<const StyleCost*, double>> blend;
  std::vector<size_t> used;
  for (size_t i = 0; i < names_.size(); ++i)
    if (r.weights[i] > 0) {
      blend.push_back({&costs_->styles[i], r.weights[i]});
      used.push_back(i);
    }
  std::vector<std::string> terms;
  WeightedSumCost cost = BlendedCost(blend, r.lambda, &terms);
  if (files)
    for (size_t k = 0; k < used.size(); ++k)
      files->push_back({{"file", files_[used[k]]["file"]},
                        {"style", costs_->styles[used[k]].style},
                        {"weight", r.weights[used[k]]},
                        {"term", terms[k]}});
  return cost;
}

SolveResult Studio::PlanRequest(const Request& r, const WeightedSumCost& cost, Trajectory* traj,
                                const Eigen::MatrixXd* initial) const {
  const Task& task = r.t->task;
  return r.t->planner->Plan(cost, r.inst->start, r.inst->goal, task.T, task.duration,
                            task.name + "/" + r.inst->name, traj, initial);
}

TrackedMotion Studio::Track(const Request& r, const Trajectory& traj) const {
  TrackingOptions topt;
  topt.hold_s = o_.hold_s;
  return Execute(*r.t->model, traj, topt);
}

StudioReply Studio::Plan(const json& body) {
  const auto t0 = std::chrono::steady_clock::now();
  Request r;
  if (StudioReply bad = Parse(body, &r); bad.status != 200) return bad;
  std::lock_guard<std::mutex> lock(mu_);
  if (r.seq >= 0) {
    if (r.seq < newest_seq_) return {200, {{"seq", r.seq}, {"superseded", true}}};
    newest_seq_ = r.seq;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const WeightedSumCost cost = BlendOf(r, nullptr);
  const Task& task = r.t->task;
  Trajectory traj;
  const auto warm = r.t->warm.find(r.inst->name);
  const bool warm_started = warm != r.t->warm.end();
  SolveResult res = PlanRequest(r, cost, &traj, warm_started ? &warm->second : nullptr);
  if (!res.ok() && warm_started)  // a poor guess: plan as `stylecost plan` does
    res = PlanRequest(r, cost, &traj, nullptr);
  if (res.ok()) r.t->warm[r.inst->name] = traj.waypoints;
  const auto t2 = std::chrono::steady_clock::now();
  const TrackedMotion m = Track(r, traj);
  const auto t3 = std::chrono::steady_clock::now();
  // Frames at t = i / fps over the tracked span: the moving geoms' poses, the planned (the
  // reference) and the tracked end-effector positions.
  const mjModel* mm = r.t->model->model();
  mjData* d = r.t->d;
  const double span = m.time.size() ? m.time[m.time.size() - 1] : 0;
  const int n = static_cast<int>(std::floor(span * o_.fps + 1e-9)) + 1;
  std::vector<double> pose, ee_ref, ee_tracked;
  pose.reserve(static_cast<size_t>(n) * r.t->dynamic.size() * 7);
  const double dt = m.report.dt > 0 ? m.report.dt : 1;
  for (int i = 0; i < n; ++i) {
    const double tt = i / o_.fps;
    const int k = std::min<int>(static_cast<int>(std::lround(tt / dt)), m.num_steps() - 1);
    for (int j = 0; j < mm->nq; ++j) d->qpos[j] = m.q_ref(j, k);
    mj_kinematics(mm, d);
    if (r.t->ee_site >= 0)
      for (int c = 0; c < 3; ++c) ee_ref.push_back(R5(d->site_xpos[3 * r.t->ee_site + c]));
    const Eigen::VectorXd q = m.JointsAt(tt);
    for (int j = 0; j < mm->nq; ++j) d->qpos[j] = q[j];
    mj_kinematics(mm, d);
    for (int g : r.t->dynamic) PushPose(mm, d, g, &pose);
    if (r.t->ee_site >= 0)
      for (int c = 0; c < 3; ++c) ee_tracked.push_back(R5(d->site_xpos[3 * r.t->ee_site + c]));
  }
  const auto t4 = std::chrono::steady_clock::now();
  json terms = json::object();
  for (const auto& [name, v] : res.cost_terms) terms[name] = v;
  json reply = {
      {"seq", r.seq},
      {"task", task.name},
      {"instance", r.inst->name},
      {"cost", cost.Describe()},
      {"result", ToJson(res)},
      {"warm_start", warm_started},
      {"tracking", ToJson(m.report)},
      {"frames", {{"fps", o_.fps}, {"count", n}, {"geoms", r.t->dynamic}, {"pose", pose}}},
      {"ee_planned", ee_ref},
      {"ee_tracked", ee_tracked},
      {"times_ms",
       {{"wait", Ms(t0, t1)},
        {"plan", Ms(t1, t2)},
        {"track", Ms(t2, t3)},
        {"frames", Ms(t3, t4)}}}};
  return {200, std::move(reply)};
}

StudioReply Studio::Export(const json& body) {
  if (o_.out.empty())
    return Bad(409, "exports are off: start the studio with --out DIR to export motions");
  Request r;
  if (StudioReply bad = Parse(body, &r); bad.status != 200) return bad;
  if (!body.contains("name") || !body["name"].is_string() ||
      !GoodExportName(body["name"].get<std::string>()))
    return Bad(400, "name: expected 1-64 letters, digits, _-. (a file name stem)");
  const std::string name = body["name"];
  const bool video = body.contains("video") && body["video"].is_boolean() && body["video"];
  if (body.contains("video") && !body["video"].is_boolean())
    return Bad(400, "video: expected true or false");
  std::lock_guard<std::mutex> lock(mu_);
  json files = json::array();
  const WeightedSumCost cost = BlendOf(r, &files);
  const Task& task = r.t->task;
  Trajectory traj;
  const SolveResult res = PlanRequest(r, cost, &traj, nullptr);  // cold: as stylecost plan
  MakeDirectories(o_.out);
  const std::string path = o_.out + "/" + name + ".json";
  WriteTrajectoryFile(path, PlannedFile(task, *r.t->model, *r.inst, cost, files, r.lambda, o_.seed,
                                        res, traj, path));
  json written = {path};
  if (!files.empty()) {  // the blend, to plan it again: stylecost plan TASK --cost NAME.blend.yaml
    WriteBlendFile(o_.out + "/" + name + ".blend.yaml", files, r.lambda);
    written.push_back(o_.out + "/" + name + ".blend.yaml");
  }
  if (video) {
    const TrackedMotion m = Track(r, traj);
    ClipOptions clip;
    clip.overlay_path = true;
    const std::string mp4 = o_.out + "/" + name + ".mp4";
    RenderClip(*r.t->model, {&m}, {""}, mp4, clip);
    written.push_back(mp4);
  }
  return {200, {{"files", written}, {"cost", cost.Describe()}, {"result", ToJson(res)}}};
}

}  // namespace stylecost
