// learn/raters: simulated raters and the external-rater protocol.
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/kinds/featurized.h"
#include "learn/kinds/neural.h"
#include "learn/linear_rater.h"
#include "learn/posterior.h"
#include "learn/query_selection.h"
#include "learn/trainer.h"
#include "tasks/robot_file.h"
#include "tests/learn/learn_test_util.h"

using namespace stylecost;
using namespace stylecost::test;
namespace fs = std::filesystem;

TEST_CASE("Simulated raters see lifted, drooping, slow and hesitant motion") {
  const auto model = LoadScene(test::ScenePath("handover"));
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
  const auto model = LoadScene(test::ScenePath("handover"));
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
