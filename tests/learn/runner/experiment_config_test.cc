// learn/runner/experiment_config: experiment files, their defaults, errors at file:line and key,
// and the resolved configuration.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/kinds/neural.h"
#include "learn/pretrain.h"
#include "learn/runner/experiment.h"
#include "learn/trainer.h"
#include "tests/learn/runner/experiment_test_util.h"
#include "tests/test_util.h"
#include "tools/cli/commands.h"

using namespace stylecost;
namespace fs = std::filesystem;

using namespace stylecost::test;

TEST_CASE("experiment files: defaults and the shipped experiments load") {
  const fs::path d = test::TempDir("stylecost_experiment_ok");
  const ExperimentConfig c = LoadExperiment(test::WriteText(d, "small.yaml", kSmall));
  CHECK(c.name == "small");
  CHECK(c.seed == 3);
  CHECK(c.train.T == 10);
  CHECK(c.train.batch == 4);
  REQUIRE(c.styles.size() == 1);
  CHECK(c.styles[0].features == std::vector<std::string>{"radius", "height", "orientation"});
  CHECK(c.styles[0].rater.kind == RaterKind::kSimulated);
  CHECK(c.tasks[0].train.size() == 3);  // the task file's own split
  CHECK(c.tasks[0].held_out == std::vector<std::string>{"held_out_table_to_person"});
  CHECK(c.output.dir == "out/runs/small");
  for (const char* f :
       {"quickstart", "paper", "paper_original", "custom_style", "human_labels", "crowd"}) {
    INFO(f);
    const std::string path = std::string(STYLECOST_SOURCE_DIR) + "/experiments/" + f + ".yaml";
    CHECK_NOTHROW(LoadExperiment(path));
  }
  const ExperimentConfig paper =
      LoadExperiment(std::string(STYLECOST_SOURCE_DIR) + "/experiments/paper.yaml");
  CHECK(paper.styles.size() == 3);
  CHECK(paper.styles[0].labels == 16);
  CHECK(paper.styles[2].labels == 15);
  CHECK(paper.tasks.size() == 3);
  const ExperimentConfig human =
      LoadExperiment(std::string(STYLECOST_SOURCE_DIR) + "/experiments/human_labels.yaml");
  CHECK(human.styles[0].rater.kind == RaterKind::kHuman);
  CHECK(human.styles[0].rater.timeout_s == 0);  // a person: no timeout unless given
}

TEST_CASE("experiment files: bad configurations fail before any work, naming file, line and key") {
  // Each case: the edit and a piece of the message.
  CHECK_THAT(ConfigError(std::string(kSmall) + "colour: blue\n"),
             Catch::Contains("bad.yaml:16: colour: unknown key"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nbatch: four")),
             Catch::Contains("bad.yaml:3: batch: expected an integer, got 'four'"));
  CHECK_THAT(
      ConfigError(Replace(kSmall, "labels: 8", "labels: -3")),
      Catch::Contains("bad.yaml:7: styles[0].labels: expected an integer in [1, 100000], got -3"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nT: 2")),
             Catch::Contains("bad.yaml:3: T: expected an integer in [3, 1000], got 2"));
  CHECK_THAT(ConfigError(Replace(kSmall, "  - task: handover",
                                 "  - task: handover\n    train: [table_left_to_person]\n"
                                 "    held_out: [held_out_table_to_person, table_left_to_person]")),
             Catch::Contains("bad.yaml:6: tasks[0].held_out[1]: instance 'table_left_to_person' "
                             "is also a training instance"));
  CHECK_THAT(ConfigError(Replace(kSmall, "name: sad", "name: proud")),
             Catch::Contains("styles[0].rater: style 'proud' has no rater"));
  CHECK_THAT(ConfigError(Replace(kSmall, "labels: 8", "labels: 8\n    rater: ~")),
             Catch::Contains("styles[0].rater: style 'sad' has no rater"));
  CHECK_THAT(ConfigError(Replace(kSmall, "labels: 8", "labels: 8\n    features: [height, wiggle]")),
             Catch::Contains("bad.yaml:8: styles[0].features[1]: unknown feature 'wiggle'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "labels: 8", "labels: 8\n    rater: {kind: robot}")),
             Catch::Contains("styles[0].rater.kind: expected one of simulated, external, human"));
  CHECK_THAT(ConfigError(Replace(kSmall, "labels: 8", "labels: 8\n    rater: {kind: human}")),
             Catch::Equals("(no error)"));  // a person on the labeling page
  CHECK_THAT(ConfigError(Replace(kSmall, "labels: 8",
                                 "labels: 8\n    rater: {kind: human, timeout_s: -1}")),
             Catch::Contains("styles[0].rater.timeout_s"));
  CHECK_THAT(ConfigError(Replace(kSmall, "labels: 8", "labels: 8\n    rater: {kind: external}")),
             Catch::Contains("styles[0].rater.command: an external rater needs a command"));
  CHECK_THAT(ConfigError(Replace(kSmall, "[featurized, neural, ssd]", "[featurized, neural]")),
             Catch::Contains("bad.yaml:8: costs: expected the ssd baseline"));
  CHECK_THAT(
      ConfigError(Replace(kSmall, "[featurized, neural, ssd]", "[featurized, nn, ssd]")),
      Catch::Contains("costs[1]: expected one of featurized, neural, trajectory, ssd, got 'nn'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "task: handover", "task: juggle")),
             Catch::Contains("tasks[0].task:"));
  CHECK_THAT(
      ConfigError(Replace(kSmall, "  - task: handover", "  - task: handover\n    train: [nope]")),
      Catch::Contains("tasks[0].train[0]: task 'handover' has no instance 'nope'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "heldout_pairs: 10",
                                 "heldout_pairs: 10\n  participants: {beta: [5, 1]}")),
             Catch::Contains("evaluation.participants.beta: expected [min, max]"));
  CHECK_THAT(ConfigError(Replace(kSmall, "name: small", "name: small\nvideo: hd")),
             Catch::Contains("bad.yaml:2: video: expected one of off, fast, study, got 'hd'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "name: small", "name: small\nrobot: ur3")),
             Catch::Contains("bad.yaml:2: robot: robot 'ur3' is not a shipped robot (jaco7"));
  CHECK_THAT(ConfigError(Replace(kSmall, "name: small", "name: small\nrobot: arms/none.yaml")),
             Catch::Contains("bad.yaml:2: robot: ") && Catch::Contains("robot file not found"));
  CHECK_THAT(ConfigError(Replace(kSmall, "labels: 8", "labels: 8\n  - name: sad")),
             Catch::Contains("styles[1].name: style 'sad' is listed twice"));
  CHECK_THAT(ConfigError("name: [1, 2\n"), Catch::Contains("bad.yaml:"));
  // Query strategies and the learners' options.
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nqueries: {strategy: magic}")),
             Catch::Contains("bad.yaml:3: queries.strategy: expected one of random, "
                             "information_gain, disagreement, got 'magic'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nqueries: {candidates: 0}")),
             Catch::Contains("bad.yaml:3: queries.candidates: expected an integer >= 2, got 0"));
  CHECK_THAT(
      ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nqueries: {neural_strategy: disagreement}")),
      Catch::Contains("ensemble: disagreement queries for the neural cost need an ensemble of "
                      "at least 2 networks, got 1 (queries.neural_strategy: disagreement)"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3",
                                 "seed: 3\nensemble: 3\nqueries: {neural_strategy: disagreement}")),
             Catch::Equals("(no error)"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nqueries: {strategy: disagreement}")),
             Catch::Equals("(no error)"));  // the featurized committee needs no ensemble
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3",
                                 "seed: 3\nqueries: {strategy: information_gain, candidates: 5}")),
             Catch::Contains("queries: candidates: expected at least 2 motions per pool instance"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nfeaturized: {estimate: median}")),
             Catch::Contains("featurized.estimate: expected one of mean, map, got 'median'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nfeaturized: {prior_norm: 0}")),
             Catch::Contains("featurized.prior_norm: expected a finite positive number"));
}

TEST_CASE("experiment files: every planner and path option, 64-bit seeds, checked with file:line") {
  const fs::path d = test::TempDir("stylecost_experiment_planner");
  const ExperimentConfig c = LoadExperiment(test::WriteText(
      d, "p.yaml",
      Replace(kSmall, "seed: 3",
              "seed: 18446744073709551615\nplanner:\n  max_iterations: 50\n  linear_solver: mumps\n"
              "  check_skipping: false\n  restart_seed: 9\n"
              "  path: {margin: 0.03, samples_per_segment: 4, group_by_shape: true}")));
  CHECK(c.seed == UINT64_MAX);
  CHECK(c.planner.max_iterations == 50);
  CHECK(c.planner.linear_solver == "mumps");
  CHECK_FALSE(c.planner.check_skipping);
  CHECK(c.planner.restart_seed == 9);
  CHECK(c.planner.path.margin == 0.03);
  CHECK(c.planner.path.samples_per_segment == 4);
  CHECK(c.planner.path.group_by_shape);
  CHECK(c.planner.tolerance == PlannerOptions().tolerance);  // untouched: the default
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: -1")),
             Catch::Contains("bad.yaml:2: seed: expected an integer in [0, 2^64 - 1], got '-1'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3",
                                 "seed: 3\nplanner:\n  path:\n    samples_per_segment: 1")),
             Catch::Contains("bad.yaml:5: planner.path.samples_per_segment: expected an integer "
                             ">= 2, got 1"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nplanner:\n  path: {margin: 0.5}")),
             Catch::Contains("bad.yaml:4: planner.path.cap_distance: must exceed path.margin"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nplanner:\n  wobble: 1")),
             Catch::Contains("bad.yaml:4: planner.wobble: unknown key (expected one of: path, "
                             "max_iterations"));
  CHECK_THAT(
      ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nplanner: {linear_solver: ma27}")),
      Catch::Contains("planner.linear_solver: expected one of condensed, mumps, got 'ma27'"));
  CHECK_THAT(ConfigError(Replace(kSmall, "seed: 3", "seed: 3\nneural: {dropout: 1}")),
             Catch::Contains("bad.yaml:3: neural.dropout: expected a number in [0, 1), got 1"));
}

TEST_CASE("experiment files: the resolved configuration is itself an experiment file") {
  // ToJson lists every key once through the same Visit that reads them: reading it back gives
  // the same configuration (JSON is YAML).
  for (const char* f :
       {"quickstart", "paper", "paper_original", "custom_style", "human_labels", "crowd"}) {
    INFO(f);
    const ExperimentConfig c =
        LoadExperiment(std::string(STYLECOST_SOURCE_DIR) + "/experiments/" + f + ".yaml");
    const fs::path d = test::TempDir("stylecost_experiment_roundtrip");
    const ExperimentConfig back = LoadExperiment(test::WriteText(d, "r.yaml", ToJson(c).dump(1)));
    CHECK(ToJson(back) == ToJson(c));
    CHECK(Fingerprint(back) == Fingerprint(c));
  }
}

TEST_CASE("experiment files: neural.pretrained is relative to the file and checked at its line") {
  const fs::path d = test::TempDir("stylecost_experiment_pretrained");
  fs::create_directories(d / "bodies");
  NeuralBody b;
  b.net = Mlp({21, 42, 21, 42}, 1);
  b.outputs = 21;
  b.styles = {"happy", "sad"};
  b.input_mean = Eigen::VectorXd::Zero(21);
  b.input_scale = Eigen::VectorXd::Ones(21);
  WriteNeuralBody(b, (d / "bodies" / "b.json").string(), {});
  const std::string with =
      Replace(kSmall, "seed: 3", "seed: 3\nneural:\n  pretrained: bodies/b.json");
  const ExperimentConfig c = LoadExperiment(test::WriteText(d, "pre.yaml", with));
  CHECK(NeuralOptions(c.train).pretrained == (d / "bodies" / "b.json").lexically_normal().string());
  CHECK(NeuralOptions(TrainConfigFor(c, 0, "neural")).pretrained ==
        NeuralOptions(c.train).pretrained);
  // The body's bytes are part of the configuration: a resumed run with another body is refused.
  const std::string before = Fingerprint(c);
  CHECK(PretrainedBodyHash(c).size() == 16);
  b.net = Mlp({21, 42, 21, 42}, 2);
  WriteNeuralBody(b, (d / "bodies" / "b.json").string(), {});
  CHECK(Fingerprint(c) != before);
  const auto error = [&](const std::string& text) {
    try {
      LoadExperiment(test::WriteText(d, "bad.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error(Replace(with, "bodies/b.json", "bodies/none.json")),
             Catch::Contains("bad.yaml:4: neural.pretrained: ") &&
                 Catch::Contains("none.json: file not found"));
  CHECK_THAT(error(Replace(with, "pretrained:", "inputs: motion\n  pretrained:")),
             Catch::Contains("bad.yaml:5: neural.pretrained: ") &&
                 Catch::Contains("reads the 'paper' inputs; neural.inputs is 'motion'"));
  CHECK_THAT(error(Replace(with, "pretrained:", "fine_tune: some\n  pretrained:")),
             Catch::Contains("bad.yaml:4: neural.fine_tune: expected one of head, all"));
}

TEST_CASE(
    "experiment files: the online section is checked at its line and kept out of the fingerprint") {
  const std::string base = std::string(kSmall) + "online:\n";
  CHECK_THAT(ConfigError(base + "  platform: qualtrics\n"),
             Catch::Contains("bad.yaml:17: online.platform: expected one of none, prolific, "
                             "mturk, got 'qualtrics'"));
  CHECK_THAT(ConfigError(base + "  platform: prolific\n"),
             Catch::Contains("bad.yaml:17: online.completion_code: Prolific gives each study"));
  CHECK_THAT(ConfigError(base + "  catch_trials:\n    - {kind: identical, style: angry, cost: "
                                "neural}\n"),
             Catch::Contains("bad.yaml:18: online.catch_trials[0].style: 'angry' names no style"));
  CHECK_THAT(ConfigError(base + "  catch_trials:\n    - {kind: instructed, cost: trajectory}\n"),
             Catch::Contains("online.catch_trials[0].cost: 'trajectory' is not one of the run's"));
  CHECK_THAT(ConfigError(base + "  catch_trials:\n    - {kind: blink}\n"),
             Catch::Contains("bad.yaml:18: online.catch_trials[0].kind: expected one of "
                             "identical, instructed"));
  CHECK_THAT(ConfigError(base + "  consent_file: no_such_consent.html\n"),
             Catch::Contains("bad.yaml:17: online.consent_file: no such file:"));
  CHECK_THAT(
      ConfigError(base + "  comprehension:\n    - {question: Which one, choices: [a], answer: "
                         "0}\n"),
      Catch::Contains("online.comprehension[0].choices: expected at least 2 choices"));
  CHECK_THAT(ConfigError(base + "  completion_url: https://x.org/?w={workerId}\n"),
             Catch::Contains("bad.yaml:17: online.completion_url: {workerId} is neither"));
  CHECK_THAT(ConfigError(base + "  exclude_after_failed: 0\n"),
             Catch::Contains("bad.yaml:17: online.exclude_after_failed: expected an integer"));
  // A study's settings do not change what the run computes: same fingerprint.
  const fs::path d = test::TempDir("stylecost_experiment_online");
  const ExperimentConfig plain = LoadExperiment(test::WriteText(d, "a.yaml", kSmall));
  const ExperimentConfig online = LoadExperiment(test::WriteText(
      d, "b.yaml",
      base + "  platform: mturk\n  repeats: 2\n  catch_trials:\n    - {kind: identical}\n"));
  CHECK(Fingerprint(plain) == Fingerprint(online));
  CHECK(online.online.id_params.front() == "workerId");
  CHECK(ToJson(online)["online"]["catch_trials"][0]["kind"] == "identical");
}
