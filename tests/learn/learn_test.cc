// Learning from preferences: recovering known costs, queries, raters, cost files.
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"
#include "learn/trainer.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

std::shared_ptr<const MujocoModel> Model() {
  static const auto m = MujocoModel::Load(test::ScenePath("carry"));
  return m;
}
std::shared_ptr<const RobotModel> Robot() {
  return std::make_shared<RobotModel>(Model()->world().robot);
}

// SSD's plan (T = 10, 3 s) of carry's first instance: the x0 that variations perturb.
Trajectory CarrySsdPlan(const MujocoModel& model, Planner* planner) {
  const Task task = LoadTask(ResolveTaskPath("carry"));
  const auto inst = ResolveInstances(task, model.world());
  Trajectory x0;
  REQUIRE(
      planner->Plan(PlanningCost(nullptr, 1), inst[0].start, inst[0].goal, 10, 3, "x0", &x0).ok());
  return x0;
}

// Random smooth trajectories near home: states by forward kinematics.
WaypointStates RandomStates(const RobotModel& r, int T, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0, 0.5);
  Eigen::VectorXd a(r.dof()), b(r.dof());
  for (int j = 0; j < r.dof(); ++j) {
    a[j] = r.home[j] + n(*rng);
    b[j] = r.home[j] + n(*rng);
  }
  Eigen::MatrixXd x = StraightLine(a, b, T) + SmoothPerturbation(r.dof(), T, 0.8, rng);
  return KinematicStates(r, x);
}

// Labels drawn from a Bradley-Terry model of `cost` (lower preferred) with temperature beta.
std::vector<LabeledPair> DrawPairs(const std::function<double(const WaypointStates&)>& cost,
                                   double beta, int n, const RobotModel& r, std::mt19937_64* rng) {
  std::vector<LabeledPair> out;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    LabeledPair p;
    p.a = RandomStates(r, 10, rng);
    p.b = RandomStates(r, 10, rng);
    const double pa = 1 / (1 + std::exp(-beta * (cost(p.b) - cost(p.a))));
    p.choice = u(*rng) < pa ? Choice::kA : Choice::kB;
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST_CASE("The linear trainer recovers a known linear cost from its labels") {
  const auto robot = Robot();
  std::mt19937_64 rng(21);
  const std::vector<std::string> feats = {"radius", "height", "orientation"};
  const FeaturizedCost probe(robot, feats, Eigen::VectorXd::Zero(3), 10);
  const Eigen::Vector3d truth = Eigen::Vector3d(0.97, 0.42, -0.50).normalized();  // paper's w_sad
  const auto cost = [&](const WaypointStates& s) { return truth.dot(probe.Features(s)); };
  const auto pairs = DrawPairs(cost, 20, 300, *robot, &rng);
  std::vector<Eigen::VectorXd> pa, pb;
  std::vector<Choice> ch;
  for (const auto& p : pairs) {
    pa.push_back(probe.Features(p.a));
    pb.push_back(probe.Features(p.b));
    ch.push_back(p.choice);
  }
  FitReport rep;
  const Eigen::VectorXd w = FitLinear(pa, pb, ch, 1e-4, &rep);
  INFO(rep.Describe() << "; w = " << w.transpose());
  CHECK(w.normalized().dot(truth) >= 0.95);
  CHECK(rep.iterations < 30);
  // 16 labels (the paper's budget) still point the right way more often than not.
  std::vector<Eigen::VectorXd> pa16(pa.begin(), pa.begin() + 16), pb16(pb.begin(), pb.begin() + 16);
  std::vector<Choice> ch16(ch.begin(), ch.begin() + 16);
  const Eigen::VectorXd w16 = FitLinear(pa16, pb16, ch16, 1e-4, nullptr);
  CHECK(w16.normalized().dot(truth) > 0.5);
  // Ties pull the costs together: a tie-only data set gives w = 0.
  const Eigen::VectorXd wt =
      FitLinear(pa16, pb16, std::vector<Choice>(16, Choice::kTie), 1e-4, nullptr);
  CHECK(wt.norm() < 1e-6);
}

TEST_CASE("The neural trainer fits a known non-linear preference on held-out pairs") {
  const auto robot = Robot();
  std::mt19937_64 rng(8);
  // Preferred: the hand 0.3 m above the base on average, whatever the direction (non-linear).
  const auto cost = [&](const WaypointStates& s) {
    return 20 * std::abs(s.position.row(2).mean() - s.base.z() - 0.3);
  };
  const auto train = DrawPairs(cost, 3, 300, *robot, &rng);
  const auto test = DrawPairs(cost, 1e6, 300, *robot, &rng);  // noise-free held-out labels
  NeuralTrainOptions o;
  o.steps = 600;
  FitReport rep;
  const NeuralCost nn = FitNeural(robot, train, o, &rep);
  const double acc = PreferenceAccuracy([&](const WaypointStates& s) { return nn.Value(s); }, test);
  INFO(rep.Describe() << "; held-out accuracy " << acc);
  CHECK(acc >= 0.75);
  // A linear cost on the same features cannot represent the V shape as well.
  CHECK(nn.mlp().sizes() == std::vector<int>{21, 42, 21, 21});
}

TEST_CASE("Difference inputs fold into the first layer exactly and context 3 trains") {
  const auto robot = Robot();
  std::mt19937_64 rng(12);
  for (int context : {2, 3}) {
    const int n = NeuralInputSize(7, context);
    const Mlp net({n, 9, 5}, 3);
    const Eigen::MatrixXd M = DifferenceInputMap(7, context);
    const Eigen::VectorXd mean = Eigen::VectorXd::Random(n),
                          scale = Eigen::VectorXd::Random(n).cwiseAbs().array() + 0.1;
    const Mlp folded = FoldInputMap(net, M, mean, scale);
    const Eigen::MatrixXd in = NeuralInputs(RandomStates(*robot, 10, &rng), context);
    const Eigen::MatrixXd z = ((M * in).colwise() - mean).array().colwise() / scale.array();
    CHECK((net.Forward(z, nullptr) - folded.Forward(in, nullptr)).cwiseAbs().maxCoeff() < 1e-12);
    // Row 0 (x[t] joint 1) passes through; the step rows are x[t] - x[t-1].
    CHECK((M * in).row(7 + 2).isApprox(in.row(2) - in.row(7 + 2)));
  }
  // Through the trainer: with difference inputs and context 3 the folded cost still learns the
  // height preference of the test above (a fold that did not match training would not).
  const auto cost = [&](const WaypointStates& s) {
    return 20 * std::abs(s.position.row(2).mean() - s.base.z() - 0.3);
  };
  const auto train = DrawPairs(cost, 3, 300, *robot, &rng);
  const auto test = DrawPairs(cost, 1e6, 300, *robot, &rng);
  NeuralTrainOptions o;
  o.steps = 600;
  o.context = 3;
  o.differences = true;
  FitReport rep;
  const NeuralCost nn = FitNeural(robot, train, o, &rep);
  CHECK(nn.context() == 3);
  CHECK(nn.mlp().inputs() == 28);
  CHECK(nn.input_mean().cwiseAbs().maxCoeff() == 0);  // folded: the network reads raw inputs
  const double acc = PreferenceAccuracy([&](const WaypointStates& s) { return nn.Value(s); }, test);
  INFO(rep.Describe() << "; held-out accuracy " << acc);
  CHECK(acc >= 0.75);
}

TEST_CASE("Perturbations are smooth, keep the endpoints, have the norm, variations stay valid") {
  std::mt19937_64 rng(4);
  for (int T : {5, 10, 25}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::MatrixXd d = SmoothPerturbation(7, T, 0.6, &rng);
      CHECK(d.norm() == Approx(0.6));
      CHECK(d.col(0).norm() == 0);
      CHECK(d.col(T - 1).norm() == 0);
      // Second differences: a single-waypoint move of the same norm has |d2| = 2 * 0.6 at the
      // waypoint; the smoothed one spreads it (A^-1 of a spike is a tent).
      double d2 = 0;
      for (int t = 1; t + 1 < T; ++t)
        d2 = std::max(d2, (d.col(t + 1) - 2 * d.col(t) + d.col(t - 1)).norm());
      CHECK(d2 < (T < 10 ? 0.6 : 0.45) * 2 * 0.6);
    }
  }
  const auto model = Model();
  Planner planner(model->world(), PlannerOptions{});
  const Trajectory x0 = CarrySsdPlan(*model, &planner);
  QueryOptions qo;
  int redraws = 0;
  const auto vars = Variations(x0.waypoints, 6, &planner, qo, &rng, &redraws);
  REQUIRE(vars.size() == 6);
  for (const auto& v : vars) {
    CHECK((v - x0.waypoints).norm() == Approx(qo.norm));
    CHECK((v.col(0) - x0.waypoints.col(0)).norm() == 0);
    const PathCheck c = planner.CheckPath(v, 0.01);
    CHECK(c.min_clearance >= qo.clearance);
    CHECK(c.max_limit_violation <= 0);
    CHECK(CheckPathWithMujoco(*model, v, 50).colliding_points == 0);
  }
}

TEST_CASE("Retimed variations keep the path and its ends and vary the speed step by step") {
  std::mt19937_64 rng(7);
  const int T = 10;
  // A straight line in joint space at constant speed: a retiming keeps every waypoint on it, in
  // order (monotone phase), and makes the steps unequal.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(7), b = Eigen::VectorXd::LinSpaced(7, 0.2, 1.4);
  Eigen::MatrixXd line(7, T);
  for (int t = 0; t < T; ++t) line.col(t) = a + (b - a) * t / (T - 1.0);
  double widest = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::MatrixXd r = Retime(line, 0.6, &rng);
    CHECK((r.col(0) - line.col(0)).norm() == 0);
    CHECK((r.col(T - 1) - line.col(T - 1)).norm() == 0);
    double lo = 1e9, hi = 0;
    for (int t = 1; t < T; ++t) {
      const Eigen::VectorXd step = r.col(t) - r.col(t - 1);
      // Along the line, forwards (the spline through collinear points stays on the line).
      CHECK(step.dot(b - a) > 0);
      CHECK((step - step.dot(b - a) / (b - a).squaredNorm() * (b - a)).norm() < 1e-9);
      lo = std::min(lo, step.norm());
      hi = std::max(hi, step.norm());
    }
    widest = std::max(widest, hi / lo);
  }
  CHECK(widest > 1.5);
  CHECK_THROWS(Retime(line, 1.0, &rng));
  // Variations: without retiming (the paper's pools, or retime 0) the draws are unchanged; with
  // retime 1 every variation is retimed and still valid.
  const auto model = Model();
  Planner planner(model->world(), PlannerOptions{});
  const Trajectory x0 = CarrySsdPlan(*model, &planner);
  // The paper's variations are `norm` in size, an active pool's `pool_norm`; the same draws
  // otherwise (the direction and waypoint come first from the stream).
  QueryOptions qo;
  REQUIRE(qo.pool_norm != qo.norm);
  std::mt19937_64 r1(3), r2(3), r3(3), r4(3);
  const auto plain = Variations(x0.waypoints, 4, &planner, qo, &r1);
  for (const auto& v : plain) CHECK(std::abs((v - x0.waypoints).norm() - qo.norm) < 1e-9);
  qo.retime = 0;
  const auto wide = Variations(x0.waypoints, 4, &planner, qo, &r4, nullptr, true);
  for (const auto& v : wide) CHECK(std::abs((v - x0.waypoints).norm() - qo.pool_norm) < 1e-9);
  qo.pool_norm = qo.norm;
  const auto none = Variations(x0.waypoints, 4, &planner, qo, &r2, nullptr, true);
  REQUIRE(plain.size() == none.size());
  for (size_t i = 0; i < plain.size(); ++i) CHECK((plain[i] - none[i]).norm() == 0);
  qo.retime = 1;
  const auto timed = Variations(x0.waypoints, 6, &planner, qo, &r3, nullptr, true);
  REQUIRE(timed.size() == 6);
  int off_norm = 0;
  for (const auto& v : timed) {
    off_norm += std::abs((v - x0.waypoints).norm() - qo.norm) > 1e-3;
    CHECK((v.col(0) - x0.waypoints.col(0)).norm() == 0);
    CHECK((v.col(9) - x0.waypoints.col(9)).norm() == 0);
    const PathCheck c = planner.CheckPath(v, 0.01);
    CHECK(c.min_clearance >= qo.clearance);
    CHECK(c.max_limit_violation <= 0);
  }
  CHECK(off_norm >= 5);  // a retimed perturbation no longer has exactly the norm
}

TEST_CASE("The optimizer with each style cost returns collision-free trajectories") {
  const auto robot = Robot();
  std::vector<StyleCost> costs;
  costs.push_back(MakeFeaturizedStyleCost(
      "sad", std::make_shared<FeaturizedCost>(
                 robot, std::vector<std::string>{"radius", "height", "orientation"},
                 Eigen::Vector3d(0.97, 0.42, -0.50), 10)));
  Eigen::VectorXd wh(12);
  wh << 0.5, 0.4, -0.3, -0.2, -0.2, -0.2, -0.2, 0.2, 0.2, 0.2, 0.2, 0.2;
  costs.push_back(MakeFeaturizedStyleCost(
      "hesitant",
      std::make_shared<FeaturizedCost>(
          robot, std::vector<std::string>{"radius", "height", "orientation", "velocity"}, wh,
          10)));
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(21), scale = Eigen::VectorXd::Ones(21);
  costs.push_back(FindCostKind("neural")->Make(
      "happy", std::make_shared<NeuralModel>(std::make_shared<NeuralCost>(
                   robot, Mlp({21, 42, 21, 21}, 3), mean, scale))));
  for (const char* name : {"carry", "place", "handover"}) {
    const Task task = LoadTask(ResolveTaskPath(name));
    const auto model = MujocoModel::Load(task.scene_path);
    Planner planner(model->world(), PlannerOptions{});
    const auto inst = ResolveInstances(task, model->world());
    for (const StyleCost& c : costs)
      for (size_t i = 0; i < inst.size(); i += 2) {
        Trajectory traj;
        const SolveResult r = planner.Plan(PlanningCost(&c, 1.0), inst[i].start, inst[i].goal, 10,
                                           3, inst[i].name, &traj);
        INFO(name << "/" << inst[i].name << " " << c.cost()->Describe() << ": " << r.message);
        CHECK(r.ok());
        CHECK(CheckPathWithMujoco(*model, traj.waypoints, 50).colliding_points == 0);
        CHECK(r.cost_terms.front().first == "style");
      }
  }
}

TEST_CASE("Simulated raters see lifted, drooping, slow and hesitant motion") {
  const auto model = MujocoModel::Load(test::ScenePath("handover"));
  const RobotModel& r = model->world().robot;
  Eigen::VectorXd a = r.home, b = r.home;
  a[0] = 0.8;
  b[0] = -0.8;
  const Eigen::MatrixXd line = StraightLine(a, b, 10);
  Eigen::MatrixXd lifted = line, low = line;
  for (int t = 1; t < 9; ++t) {
    const double bump = std::sin(M_PI * t / 9.0);
    lifted(1, t) -= 0.35 * bump;  // shoulder back: the hand rises
    low(1, t) += 0.2 * bump;      // forward: the hand sinks
  }
  // Hesitant: the same path, waypoints bunched in the middle (a pause), then a second surge.
  Eigen::MatrixXd pause(7, 10);
  const double s[10] = {0, 0.15, 0.35, 0.45, 0.47, 0.49, 0.51, 0.6, 0.85, 1};
  for (int t = 0; t < 10; ++t) pause.col(t) = a + s[t] * (b - a);
  const TrackedMotion ml = Execute(*model, Trajectory{lifted, 3});
  const TrackedMotion mo = Execute(*model, Trajectory{low, 3});
  const TrackedMotion ms = Execute(*model, Trajectory{line, 3});
  const TrackedMotion mp = Execute(*model, Trajectory{pause, 3});
  const MotionTraits tl = Traits(ml), to = Traits(mo), ts = Traits(ms), tp = Traits(mp);
  CHECK(tl.lift > ts.lift + 0.03);
  CHECK(to.lift < ts.lift - 0.02);
  CHECK(tp.pause_fraction > ts.pause_fraction + 0.1);
  CHECK(tp.speed_peaks >= 2);
  CHECK(ts.speed_peaks == 1);
  CHECK(StyleScore("happy", tl) < StyleScore("happy", to));
  CHECK(StyleScore("sad", to) < StyleScore("sad", tl));
  CHECK(StyleScore("hesitant", tp) < StyleScore("hesitant", ts));
  CHECK_THROWS_WITH(StyleScore("angry", tl), Catch::Contains("no definition for style 'angry'"));
  // Boltzmann rationality: a rational rater (no lapse) picks the lower score; seeded.
  SimulatedRater sad("sad", 50, 0, 1), sad2("sad", 50, 0, 1);
  RaterQuery q;
  q.style = "sad";
  q.a = &ml;
  q.b = &mo;
  CHECK(sad.ProbabilityA(ml, mo) < 0.01);
  int b_count = 0;
  for (int i = 0; i < 20; ++i) {
    const Choice c = sad.Answer(q);
    CHECK(c == sad2.Answer(q));
    b_count += c == Choice::kB;
  }
  CHECK(b_count == 20);
  // A lapse of 1 answers at random.
  SimulatedRater random("sad", 50, 1.0, 3);
  CHECK(random.ProbabilityA(ml, mo) == Approx(0.5));
}

TEST_CASE("External raters: the protocol, a crash, garbage, a timeout") {
  const auto model = MujocoModel::Load(test::ScenePath("handover"));
  const RobotModel& r = model->world().robot;
  Eigen::VectorXd a = r.home, b = r.home;
  b[0] = 0.5;
  const TrackedMotion m1 = Execute(*model, Trajectory{StraightLine(a, b, 10), 3});
  const TrackedMotion m2 = Execute(*model, Trajectory{StraightLine(a, b, 10), 2});
  RaterQuery q;
  q.id = 7;
  q.style = "sad";
  q.a = &m1;
  q.b = &m2;
  const nlohmann::json line = nlohmann::json::parse(ExternalRater::QueryLine(q));
  CHECK(line["type"] == "query");
  CHECK(line["id"] == 7);
  CHECK(line["question"] == "Which robot looks more sad?");
  CHECK(line["a"]["waypoints_rad"].size() == 10);
  CHECK(line["a"]["ee_position_m"].size() == static_cast<size_t>(m1.num_steps()));
  CHECK(line["b"]["duration_s"] == 2.0);
  CHECK(line["a"]["video"].is_null());

  // A rater that reads the query and answers by the style it was asked about.
  // Protocol 1 (answers without ids, asked for explicitly).
  ExternalRater ok(
      R"(while read -r line; do case "$line" in *'"style":"sad"'*) echo '{"choice": "B"}';; *) echo '{"choice": "tie"}';; esac; done)",
      30, 1);
  CHECK(ok.Answer(q) == Choice::kB);
  q.style = "happy";
  CHECK(ok.Answer(q) == Choice::kTie);
  CHECK(ok.Answer(q) == Choice::kTie);  // the same process answers again

  ExternalRater crash(R"(read -r line; echo '{"id": 7, "choice": "A"}'; read -r line; exit 3)");
  CHECK(crash.Answer(q) == Choice::kA);
  CHECK_THROWS_WITH(crash.Answer(q), Catch::Contains("exited with status 3 before answering"));
  ExternalRater garbage(R"(read -r line; echo 'hello')");
  CHECK_THROWS_WITH(garbage.Answer(q), Catch::Contains("malformed answer 'hello'"));
  ExternalRater wrong(R"(read -r line; echo '{"choice": "C"}')");
  CHECK_THROWS_WITH(wrong.Answer(q), Catch::Contains("malformed answer"));
  ExternalRater slow("sleep 5", 0.3);
  CHECK_THROWS_WITH(slow.Answer(q), Catch::Contains("no answer within"));

  // Protocol 2 (the default): the query carries its protocol; an answer must echo its id.
  CHECK(nlohmann::json::parse(ExternalRater::QueryLine(q))["protocol"] == 2);
  ExternalRater echo(
      R"(while read -r line; do id=$(printf '%s' "$line" | sed -n 's/.*"id":\([0-9]*\).*/\1/p'); echo "{\"id\": $id, \"choice\": \"B\"}"; done)");
  CHECK(echo.Answer(q) == Choice::kB);
  ExternalRater no_id(R"(read -r line; echo '{"choice": "A"}')");
  CHECK_THROWS_WITH(no_id.Answer(q),
                    Catch::Contains("query 7") && Catch::Contains("carries no \"id\""));
  ExternalRater wrong_id(R"(read -r line; echo '{"id": 6, "choice": "A"}')");
  CHECK_THROWS_WITH(wrong_id.Answer(q), Catch::Contains("is for query 6"));
  // A doubled answer (../shared/repro/rater_double_answer.py): the extra line is refused at the
  // next query instead of shifting every later label.
  ExternalRater twice(
      R"(while read -r line; do id=$(printf '%s' "$line" | sed -n 's/.*"id":\([0-9]*\).*/\1/p'); echo "{\"id\": $id, \"choice\": \"A\"}"; echo "{\"id\": $id, \"choice\": \"A\"}"; done)");
  CHECK(twice.Answer(q) == Choice::kA);
  q.id = 8;
  CHECK_THROWS_WITH(twice.Answer(q), Catch::Contains("is for query 7"));
}

TEST_CASE("The external-rater timeout holds when the rater closes its output and keeps running") {
  // ../shared/repro/rater_closes_stdout.py: EOF on its output, but the program lives on (exec:
  // no shell in between). The answer must fail within the timeout, and the process group die.
  RaterQuery q;
  TrackedMotion m;
  m.duration = 1;
  q.a = q.b = &m;
  q.id = 1;
  q.style = "sad";
  const std::string pidfile = (fs::temp_directory_path() / "stylecost_closes_stdout.pid").string();
  fs::remove(pidfile);
  ExternalRater r("echo $$ > " + pidfile + "; exec 1>&-; exec sleep 30", 0.5);
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(r.Answer(q), Catch::Contains("closed its output (and kept running)"));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(s < 10.0);  // the 0.5 s timeout (plus the 0.1 s grace of Stop), not the 30 s sleep
  std::ifstream in(pidfile);
  long pid = 0;
  in >> pid;
  REQUIRE(pid > 0);
  CHECK(kill(static_cast<pid_t>(pid), 0) != 0);  // ended (its group killed and reaped)
}

TEST_CASE("A rater crashing mid-batch stops training and loses no label given before") {
  const fs::path dir = test::TempDir("stylecost_train_crash_test");
  TrainOptions o;
  o.config.style = "sad";
  o.config.labels = 8;
  o.config.batch = 4;
  o.label_log = (dir / "labels.jsonl").string();
  const auto scenes = LoadTrainingScenes({"handover"}, {}, PlannerOptions{}, o.config.seed);
  // Answers five queries, then crashes inside the second batch.
  ExternalRater rater(
      R"(n=0; while read -r line; do n=$((n+1)); if [ $n -gt 5 ]; then exit 9; fi; echo '{"choice": "A"}'; done)",
      30, 1);
  CHECK_THROWS_AS(TrainStyleCost(o, scenes, &rater), RaterError);
  std::ifstream in(o.label_log);
  int lines = 0;
  std::string l;
  while (std::getline(in, l)) {
    const nlohmann::json j = nlohmann::json::parse(l);
    CHECK(j["choice"] == "A");
    CHECK(j["a_waypoints_rad"].size() == 10);
    ++lines;
  }
  CHECK(lines == 5);
}

TEST_CASE("Training with a simulated rater, cost files round-trip and bad ones are rejected") {
  const fs::path dir = test::TempDir("stylecost_train_test");
  const auto robot = Robot();
  for (const std::string kind : {"featurized", "neural"}) {
    TrainOptions o;
    o.config.style = "happy";
    o.config.kind = kind;
    o.config.labels = 8;
    o.config.neural.steps = 100;
    const auto scenes = LoadTrainingScenes({"handover"}, {}, PlannerOptions{}, o.config.seed);
    SimulatedRater rater("happy", 5, 0.05, 1);
    int batches = 0;
    const TrainResult r = TrainStyleCost(o, scenes, &rater, [&](const BatchLog&) { ++batches; });
    CHECK(batches == 2);
    CHECK(r.pairs.size() == 8);
    const std::string path = (dir / (kind + ".json")).string();
    SaveStyleCost(path, r.cost, robot->joint_names);
    const StyleCost back = LoadStyleCost(path, robot);
    CHECK(back.kind_name() == kind);
    CHECK(back.style == "happy");
    for (const LabeledPair& p : r.pairs) CHECK(back.Score(p.a) == Approx(r.cost.Score(p.a)));
    if (const auto w = back.model->Weights()) CHECK(w->values.norm() == Approx(1));
    // Deterministic from the seed: the same run again gives the same labels and cost.
    SimulatedRater rater2("happy", 5, 0.05, 1);
    const TrainResult again = TrainStyleCost(o, scenes, &rater2);
    REQUIRE(again.pairs.size() == r.pairs.size());
    for (size_t i = 0; i < r.pairs.size(); ++i) {
      CHECK(again.pairs[i].choice == r.pairs[i].choice);
      CHECK(again.cost.Score(r.pairs[i].a) == r.cost.Score(r.pairs[i].a));
    }
  }
  auto write = [&](const std::string& name, const nlohmann::json& j) {
    const std::string p = (dir / name).string();
    WriteFileAtomic(p, j.dump());
    return p;
  };
  nlohmann::json good = nlohmann::json::parse(ReadFile((dir / "featurized.json").string()));
  nlohmann::json j = good;
  j["weights"].push_back(1.0);
  CHECK_THROWS_WITH(LoadStyleCost(write("w.json", j), robot),
                    Catch::Contains("w.json: featurized cost: 4 weights for features of 3 values"));
  j = good;
  j["joint_names"][0] = "shoulder";
  CHECK_THROWS_WITH(LoadStyleCost(write("names.json", j), robot),
                    Catch::Contains("names.json: joint_names: this cost was learned for joints"));
  j = good;
  j["features"][1] = "speed";
  CHECK_THROWS_WITH(LoadStyleCost(write("feat.json", j), robot),
                    Catch::Contains("feat.json: features[1]: unknown feature 'speed'"));
  j = good;
  j["kind"] = "quadratic";
  CHECK_THROWS_WITH(
      LoadStyleCost(write("kind.json", j), robot),
      Catch::Contains("kind: expected \"featurized\" or \"neural\", got \"quadratic\""));
  j = nlohmann::json::parse(ReadFile((dir / "neural.json").string()));
  j["params"].erase(0);
  CHECK_THROWS_WITH(LoadStyleCost(write("p.json", j), robot),
                    Catch::Contains("p.json: params: expected 2289 parameters"));
}

TEST_CASE("Training errors name the configuration's field") {
  const auto scenes = LoadTrainingScenes({"handover"}, {}, PlannerOptions{}, 1);
  SimulatedRater rater("sad", 5, 0.05, 1);
  TrainOptions o;
  o.config.labels = 0;
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater),
                    Catch::StartsWith("labels: expected an integer in [1, 100000], got 0"));
  o.config.labels = 4;
  o.config.features = {"height", "wiggle"};
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater), Catch::StartsWith("features[1]: "));
  o.config.features = {};
  o.config.kind = "neural";
  o.config.strategy = "disagreement";
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater),
                    Catch::StartsWith("ensemble: disagreement queries for the neural cost need"));
  o.config.kind = "quadratic";
  CHECK_THROWS_WITH(TrainStyleCost(o, scenes, &rater),
                    Catch::StartsWith("kind: expected one of featurized, neural"));
  CHECK_THROWS_WITH(LoadTrainingScenes({"carry", "juggle"}, {}, PlannerOptions{}, 1),
                    Catch::StartsWith("--tasks[1]: "));
}
