// Cost kinds and query strategies are open for extension: a toy kind and a toy strategy, each one
// file (tests/learn/toys/) plus one registry line, train through the same code as the shipped
// ones, from an experiment file and from `stylecost train`; and the CLI's training flags accept
// exactly what experiment files accept, being made from the same fields and rules.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/runner/experiment.h"
#include "learn/style_cost.h"
#include "learn/train_config.h"
#include "tasks/robot_file.h"
#include "tests/learn/toys/toys.h"
#include "tests/test_util.h"
#include "tools/cli/commands.h"
#include "tools/cli/subcommand.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

void RegisterToys() {
  static const bool once = [] {
    RegisterCostKind(test::MakeToyHeightKind());             // the kind's registry line
    RegisterQueryStrategy(test::MakeUncertaintyStrategy());  // the strategy's registry line
    return true;
  }();
  (void)once;
}

std::vector<nlohmann::json> Lines(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(nlohmann::json::parse(l));
  return out;
}

// Parses and runs `stylecost ARGS` in-process, with the program's table of subcommands.
int RunCli(const std::vector<std::string>& args) {
  CLI::App app{"stylecost"};
  app.require_subcommand(1);
  std::vector<Subcommand> subs;
  for (AddSubcommand add : Subcommands()) subs.push_back(add(&app));
  std::vector<std::string> rev(args.rbegin(), args.rend());
  try {
    app.parse(rev);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
  return RunChosen(subs);
}

}  // namespace

TEST_CASE("A toy cost kind and query strategy train through an experiment file") {
  RegisterToys();
  CHECK(FindCostKind("toy_height"));
  CHECK(FindQueryStrategy("uncertainty"));
  const fs::path d = test::TempDir("stylecost_registry_yaml");
  const std::string yaml = test::WriteText(d, "toy.yaml", R"(name: toy
seed: 2
tasks:
  - task: handover
styles:
  - name: sad
    labels: 8
costs: [toy_height, featurized, ssd]
queries:
  toy_height_strategy: uncertainty
  candidates: 12
toy_height:
  magnitude: 2
evaluation:
  heldout_pairs: 8
  study1_participants: 6
  study2_participants: 3
output:
  plots: false
  report: false
)");
  const ExperimentConfig c = LoadExperiment(yaml);
  CHECK(c.StrategyOf("toy_height") == "uncertainty");
  CHECK(c.StrategyOf("featurized") == "information_gain");
  RunOptions o;
  o.quiet = true;
  o.out = (d / "run").string();
  const RunSummary s = RunExperiment(c, o);
  CHECK(s.plans_failed == 0);
  // Study 1's groups are the file's costs (metrics.json said featurized, neural, ssd for any).
  CHECK_THAT(ReadJsonFile((d / "run/metrics.json").string())["study1"]["design"].get<std::string>(),
             Catch::Contains("groups {toy_height, featurized, ssd}"));
  const auto robot =
      std::make_shared<RobotModel>(LoadScene(test::ScenePath("handover"))->world().robot);
  const StyleCost cost = LoadStyleCost((d / "run/costs/sad_toy_height.cost.json").string(), robot);
  CHECK(cost.kind_name() == "toy_height");
  // The simulated sad rater prefers the lower hand: the vote makes height costly.
  CHECK(cost.training["vote"].get<int>() < 0);
  // Its option came from the file's toy_height: section.
  CHECK(ReadJsonFile((d / "run/costs/sad_toy_height.cost.json").string())["toy_weight"] == 2.0);
  CHECK(cost.training["queries"] == "uncertainty");
  const auto lines = Lines(d / "run/labels/sad_toy_height.jsonl");
  REQUIRE(lines.size() == 8);
  for (const auto& l : lines) CHECK(l["strategy"] == "uncertainty");
  const nlohmann::json m = ReadJsonFile((d / "run/metrics.json").string());
  bool learned = false;
  for (const auto& e : m["learning"]) learned |= e["cost"] == "toy_height";
  CHECK(learned);
  CHECK(m.contains("featurized_weights"));
  // A file naming a kind or strategy nobody registered fails at its line.
  const std::string bad = test::WriteText(
      d, "bad.yaml", ReadFile(yaml).replace(ReadFile(yaml).find("uncertainty"), 11, "certainty"));
  CHECK_THROWS_WITH(
      LoadExperiment(test::WriteText(
          d, "neg.yaml",
          ReadFile(yaml).replace(ReadFile(yaml).find("magnitude: 2"), 12, "magnitude: -2"))),
      Catch::Contains(
          "neg.yaml:13: toy_height.magnitude: expected a finite positive number, got -2"));
  CHECK_THROWS_WITH(LoadExperiment(bad),
                    Catch::Contains("bad.yaml:10: queries.toy_height_strategy: expected one of "
                                    "random, information_gain, disagreement, uncertainty"));
}

TEST_CASE("A toy cost kind and query strategy train through stylecost train") {
  RegisterToys();
  const fs::path d = test::TempDir("stylecost_registry_cli");
  const std::string out = (d / "toy.json").string();
  REQUIRE(RunCli({"train", "--style", "happy", "--cost", "toy_height", "--queries", "uncertainty",
                  "--labels", "8", "--candidates", "12", "--toy-height-magnitude", "0.5", "--tasks",
                  "handover", "-o", out}) == 0);
  const nlohmann::json j = ReadJsonFile(out);
  CHECK(j["kind"] == "toy_height");
  CHECK(j["training"]["queries"] == "uncertainty");
  CHECK(j["training"]["vote"].get<int>() > 0);  // happy: the preferred hand is higher
  CHECK(j["toy_weight"] == -0.5);
  for (const auto& l : Lines(out + ".labels.jsonl")) CHECK(l["strategy"] == "uncertainty");
  // The choices the CLI offers come from the registries.
  CHECK(RunCli({"train", "--style", "happy", "--cost", "toy_heights", "-o", out}) != 0);
}

namespace {

// Every numeric field of the shared training configuration: its dotted key and rule.
struct FieldList {
  struct Field {
    std::string key;
    Rule rule;
    bool integer;
  };
  std::vector<Field> fields;
  std::string prefix;
  void operator()(const char* k, double&, Rule r = {}) { fields.push_back({Key(k), r, false}); }
  void operator()(const char* k, int&, Rule r = {}) { fields.push_back({Key(k), r, true}); }
  template <class T>
  void operator()(const char*, T&, Rule = {}) {}
  void OneOf(const char*, std::string&, std::initializer_list<const char*>) {}
  void OneOf(const char*, std::string&, const std::vector<std::string>&) {}
  template <class T>
  void Map(const char* key, T& sub) {
    FieldList in;
    in.prefix = Key(key);
    sub.Visit(in);
    fields.insert(fields.end(), in.fields.begin(), in.fields.end());
  }
  std::string Key(const char* k) const { return prefix.empty() ? k : prefix + "." + k; }
};

// Values at the edges of a rule: some it accepts, some it refuses.
std::vector<double> Probes(const Rule& r, bool integer) {
  const double step = integer ? 1 : 1e-3;
  switch (r.kind) {
    case Rule::kAny:
      return {-1, 0, 1};
    case Rule::kPositive:
      return {0, step, -step};
    case Rule::kNonNegative:
    case Rule::kProbability:
    case Rule::kUnitOpen:
      return {-step, 0, 1, 1 + step};
    case Rule::kAtLeast:
      return {r.lo - step, r.lo};
    case Rule::kRange:
      return {r.lo - step, r.lo, r.hi, r.hi + step};
    case Rule::kPositiveAtMost:
      return {0, r.hi, r.hi + step};
  }
  return {};
}

std::string Yaml(const std::string& dotted, const std::string& value) {
  const size_t dot = dotted.find('.');
  if (dot == std::string::npos) return dotted + ": " + value + "\n";
  return dotted.substr(0, dot) + ":\n  " + dotted.substr(dot + 1) + ": " + value + "\n";
}

}  // namespace

TEST_CASE("The train CLI's flags accept exactly what experiment files accept") {
  TrainConfig c;
  FieldList list;
  c.VisitShared(list);
  list.Map("queries", c.queries);
  REQUIRE(list.fields.size() > 20);
  const fs::path d = test::TempDir("stylecost_registry_bounds");
  int compared = 0;
  for (const auto& f : list.fields)
    for (double v : Probes(f.rule, f.integer)) {
      std::ostringstream s;
      s << v;
      INFO(f.key << " = " << s.str());
      const std::string flag = CliFlags::FlagOf(TrainFlagNames(), f.key);
      CLI::App app{"stylecost"};
      TrainArgs args;
      CLI::App* t = app.add_subcommand("train");
      CliFlags flags(t, &TrainFlagNames());
      args.config.Visit(flags);
      bool cli_ok = true;
      try {
        app.parse(std::vector<std::string>{"sad", "--style", s.str(), flag, "train"});
      } catch (const CLI::ParseError&) {
        cli_ok = false;
      }
      bool yaml_ok = true;
      try {
        LoadExperiment(test::WriteText(
            d, "b.yaml",
            "name: b\ntasks: [handover]\nstyles:\n  - name: sad\n" + Yaml(f.key, s.str())));
      } catch (const InputError& e) {  // refused by this field's rule, or for another reason
        const std::string m = e.what();
        yaml_ok = m.find(f.key + ": expected " + f.rule.Describe(f.integer)) == std::string::npos;
      }
      CHECK(cli_ok == yaml_ok);
      ++compared;
    }
  CHECK(compared > 60);
}
