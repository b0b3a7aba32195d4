// learn/runner/experiment: the end-to-end regression, determinism, resuming an interrupted run,
// and a bad file through the program.
#include "learn/runner/experiment.h"

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/trainer.h"
#include "tests/learn/runner/experiment_test_util.h"
#include "tests/test_util.h"
#include "tools/cli/commands.h"

using namespace stylecost;
namespace fs = std::filesystem;

using namespace stylecost::test;

TEST_CASE(
    "a small experiment: both learned costs beat SSD in the simulated Study 1, and the manifest "
    "lists every file") {
  const fs::path d = test::TempDir("stylecost_experiment_quickstart");
  ExperimentConfig c =
      LoadExperiment(std::string(STYLECOST_SOURCE_DIR) + "/experiments/quickstart.yaml");
  RunArgs a;  // `stylecost run`: the run, then the plots and report of tools/cli/report.py
  a.file = c.file;
  a.options.out = (d / "run").string();
  a.options.quiet = true;
  CHECK(RunExperimentCommand(a) == 0);
  const nlohmann::json m = ReadJsonFile((d / "run/metrics.json").string(), "metrics");
  // Style rating (held-out instances): each learned cost above SSD for every style.
  std::map<std::pair<std::string, std::string>, double> rating;
  for (const auto& r : m["study1"]["style_rating"])
    rating[{r["style"].get<std::string>(), r["cost"].get<std::string>()}] = r["mean"].get<double>();
  for (const auto& st : c.styles)
    for (const char* cost : {"featurized", "neural"}) {
      INFO(st.name << " " << cost);
      CHECK(rating.at({st.name, cost}) > rating.at({st.name, "ssd"}));
    }
  // The pooled significance test (learn/runner/study_stats) for each learned cost.
  const nlohmann::json stats = ReadJsonFile((d / "run/stats.json").string(), "stats");
  int pooled = 0;
  for (const auto& t : stats["tests"])
    if (t["style"] == "all") {
      INFO(t.dump());
      CHECK(t["p_holm"].get<double>() < 0.05);
      ++pooled;
    }
  CHECK(pooled == 2);
  // Every file the manifest lists is there and not empty, and the expected kinds are listed.
  const nlohmann::json man = ReadJsonFile((d / "run/manifest.json").string(), "manifest");
  CHECK(man["status"] == "complete");
  CHECK(man["git_commit"].get<std::string>().size() == 40);
  std::set<std::string> listed;
  for (const auto& f : man["files"]) {
    const fs::path p = d / "run" / f.get<std::string>();
    INFO(p);
    CHECK(fs::exists(p));
    CHECK(fs::file_size(p) > 0);
    listed.insert(f.get<std::string>());
  }
  for (const char* f :
       {"metrics.json", "stats.json", "report.html", "weights.csv", "motions.csv",
        "study1_ratings.csv", "study1_choices.csv", "study2_ranks.csv", "learning_curve.csv",
        "labels/sad_neural.jsonl", "costs/happy_featurized.cost.json", "plots/height_over_time.png",
        "plots/paths_carry.png", "plots/study1_ratings.png", "plots/learning_curves.png",
        "trajectories/handover/held_out_table_to_person/ssd.json",
        "tracked/carry/held_out_left_to_right/sad_neural.json"}) {
    INFO(f);
    CHECK(listed.count(f) == 1);
  }
  // No temporary file survived.
  for (const auto& e : fs::recursive_directory_iterator(d / "run"))
    CHECK(e.path().string().find(".partial") == std::string::npos);
}

TEST_CASE("the same seed gives byte-identical metrics, whatever the number of parallel jobs") {
  const fs::path d = test::TempDir("stylecost_experiment_determinism");
  const ExperimentConfig c = LoadExperiment(test::WriteText(d, "small.yaml", kSmall));
  RunOptions o;
  o.quiet = true;
  o.out = (d / "one").string();
  o.jobs = 1;
  RunExperiment(c, o);
  o.out = (d / "two").string();
  o.jobs = 2;
  RunExperiment(c, o);
  for (const char* f : {"metrics.json", "motions.csv", "study1_ratings.csv", "study2_ranks.csv",
                        "costs/sad_neural.cost.json", "labels/sad_featurized.jsonl"}) {
    INFO(f);
    CHECK(Slurp(d / "one" / f) == Slurp(d / "two" / f));
  }
  // Another seed gives other motions (the comparison above can fail).
  const ExperimentConfig c2 =
      LoadExperiment(test::WriteText(d, "seed4.yaml", Replace(kSmall, "seed: 3", "seed: 4")));
  o.out = (d / "other").string();
  RunExperiment(c2, o);
  CHECK(Slurp(d / "one/metrics.json") != Slurp(d / "other/metrics.json"));
}

TEST_CASE("an interrupted run resumes from its label log and never asks an answered query again") {
  const fs::path d = test::TempDir("stylecost_experiment_resume");
  // The rater logs every query id it is asked; once armed, it kills the whole run (SIGKILL to
  // the process group) when asked its 7th query, mid-batch.
  const std::string rater = test::WriteText(d, "rater.sh", R"(#!/bin/sh
dir=$(dirname "$0")
n=0
while IFS= read -r line; do
  n=$((n+1))
  id=$(printf '%s' "$line" | sed -n 's/.*"id":\([0-9]*\).*/\1/p')
  echo "$id" >> "$dir/asked.txt"
  if [ -f "$dir/armed" ] && [ "$n" -ge 7 ]; then
    rm -f "$dir/armed"
    # The run's process group: the rater has its own, so go up to the first other one.
    me=$(cut -d' ' -f5 /proc/$$/stat)
    p=$PPID
    pg=$(cut -d' ' -f5 /proc/$p/stat)
    while [ "$pg" = "$me" ]; do p=$(cut -d' ' -f4 /proc/$p/stat); pg=$(cut -d' ' -f5 /proc/$p/stat); done
    kill -KILL -"$pg"
  fi
  echo "{\"id\": $id, \"choice\": \"A\"}"
done
)");
  std::string cfg =
      Replace(kSmall, "labels: 8",
              "labels: 12\n    rater: {kind: external, command: \"sh " + rater + "\"}");
  cfg = Replace(cfg, "[featurized, neural, ssd]", "[featurized, ssd]");
  const std::string yaml = test::WriteText(d, "resume.yaml", cfg);
  test::WriteText(d, "armed", "");
  const std::string run = "setsid " + std::string(test::StylecostBinary()) + " run " + yaml +
                          " -q -o " + (d / "run").string() + " > " + (d / "log.txt").string() +
                          " 2>&1";
  const int st = std::system(run.c_str());
  INFO(ReadFile((d / "log.txt").string()));
  REQUIRE(st != 0);  // killed
  REQUIRE_FALSE(fs::exists(d / "armed"));
  const std::string log = (d / "run/labels/sad_featurized.jsonl").string();
  const auto answered = ReadLabelLog(log);
  CHECK(answered.size() == 6);  // the 7th was asked but never answered
  fs::remove(d / "asked.txt");
  // Re-run: continues from the log.
  REQUIRE(std::system(run.c_str()) == 0);
  std::ifstream asked(d / "asked.txt");
  std::vector<int> again;
  for (int id; asked >> id;) again.push_back(id);
  CHECK(again.size() == 6);
  for (int id : again) {
    INFO(id);
    CHECK(answered.count(id) == 0);
  }
  const auto all = ReadLabelLog(log);
  CHECK(all.size() == 12);
  CHECK(all.begin()->first == 1);
  CHECK(all.rbegin()->first == 12);
  // The resumed run's results equal those of an uninterrupted run.
  const std::string clean = std::string(test::StylecostBinary()) + " run " + yaml + " -q -o " +
                            (d / "clean").string() + " > /dev/null 2>&1";
  REQUIRE(std::system(clean.c_str()) == 0);
  CHECK(Slurp(d / "run/metrics.json") == Slurp(d / "clean/metrics.json"));
  CHECK(Slurp(d / "run/labels/sad_featurized.jsonl") ==
        Slurp(d / "clean/labels/sad_featurized.jsonl"));
  // A run directory of another configuration is refused, not overwritten.
  const std::string other = test::WriteText(d, "other.yaml", Replace(cfg, "seed: 3", "seed: 9"));
  const std::string refuse = std::string(test::StylecostBinary()) + " run " + other + " -q -o " +
                             (d / "run").string() + " > " + (d / "log2.txt").string() + " 2>&1";
  const int rc = std::system(refuse.c_str());
  CHECK(WEXITSTATUS(rc) == 2);
  CHECK_THAT(ReadFile((d / "log2.txt").string()),
             Catch::Contains("holds a run of a different configuration"));
}

TEST_CASE("stylecost run: a bad experiment file exits 2 with its message and writes nothing") {
  const fs::path d = test::TempDir("stylecost_experiment_cli");
  const std::string bad = test::WriteText(d, "bad.yaml", Replace(kSmall, "labels: 8", "labels: 0"));
  const std::string cmd = std::string(test::StylecostBinary()) + " run " + bad + " -o " +
                          (d / "run").string() + " > " + (d / "log.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(rc) == 2);
  CHECK_THAT(ReadFile((d / "log.txt").string()),
             Catch::Contains("bad.yaml:7: styles[0].labels: expected an integer in [1, 100000]"));
  CHECK_FALSE(fs::exists(d / "run"));
  // --check validates a good file without running it.
  const std::string good = test::WriteText(d, "good.yaml", kSmall);
  const std::string check = std::string(test::StylecostBinary()) + " run " + good + " --check -o " +
                            (d / "run").string() + " > /dev/null 2>&1";
  CHECK(std::system(check.c_str()) == 0);
  CHECK_FALSE(fs::exists(d / "run"));
}

TEST_CASE(
    "a style only an external program judges learns and plans with the simulated studies off") {
  const fs::path d = test::TempDir("stylecost_experiment_no_traits");
  // A labeler of its own (no simulated-rater traits): prefers the first motion of each pair.
  const std::string rater = test::WriteText(d, "proud.sh", R"(#!/bin/sh
while IFS= read -r line; do
  id=$(printf '%s' "$line" | sed -n 's/.*"id":\([0-9]*\).*/\1/p')
  echo "{\"id\": $id, \"choice\": \"A\"}"
done
)");
  std::string cfg = Replace(kSmall, "name: sad\n    labels: 8",
                            "name: proud\n    labels: 8\n    features: [height]\n    rater: {kind: "
                            "external, command: \"sh " +
                                rater + "\"}");
  cfg = Replace(cfg, "[featurized, neural, ssd]", "[featurized, ssd]");
  cfg = Replace(cfg, "  plots: false\n  report: false", "  plots: true\n  report: true");
  // A simulated rater still needs traits.
  CHECK_THAT(
      ConfigError(Replace(cfg, "kind: external, command: \"sh " + rater + "\"", "kind: simulated")),
      Catch::Contains("style 'proud' has no rater"));
  const std::string yaml = test::WriteText(d, "proud.yaml", cfg);
  const std::string run = std::string(test::StylecostBinary()) + " run " + yaml + " -q -o " +
                          (d / "run").string() + " > " + (d / "log.txt").string() + " 2>&1";
  const int rc = std::system(run.c_str());
  INFO(ReadFile((d / "log.txt").string()));
  REQUIRE(WEXITSTATUS(rc) == 0);
  const nlohmann::json m = ReadJsonFile((d / "run/metrics.json").string(), "metrics");
  CHECK(m["simulated_studies"]["off"] == true);
  CHECK_THAT(m["simulated_studies"]["why"].get<std::string>(), Catch::Contains("proud"));
  CHECK(m["learning"][0]["heldout_accuracy"].is_null());  // nobody labels held-out pairs
  CHECK(m["plans"]["failed"] == 0);
  const nlohmann::json st = ReadJsonFile((d / "run/stats.json").string(), "stats");
  CHECK(st["simulated_studies"] == "off");
  CHECK(fs::exists(d / "run/costs/proud_featurized.cost.json"));
  CHECK_THAT(Slurp(d / "run/report.html"), Catch::Contains("Not simulated"));
  // The resolved configuration reads back the same (no traits invented for it).
  const nlohmann::json man = ReadJsonFile((d / "run/manifest.json").string(), "manifest");
  CHECK_FALSE(man["config"]["styles"][0]["rater"].contains("traits"));
}
