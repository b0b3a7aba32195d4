// learn/label_log: appended answers read back; a torn last line is cut, a bad line elsewhere is an
// error naming its line.
#include "learn/label_log.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

TEST_CASE("Label log: answers read back by query id, a torn last line cut off the file") {
  const fs::path d = test::TempDir("stylecost_label_log");
  const std::string log = (d / "labels.jsonl").string();
  {
    LabelLog l(log);
    l.Append({{"query", 1}, {"choice", "A"}});
    l.Append({{"query", 2}, {"choice", "tie"}});
  }
  auto read = ReadLabelLog(log);
  REQUIRE(read.size() == 2);
  CHECK(read[2]["choice"] == "tie");
  const std::string good = ReadFile(log);
  WriteFileAtomic(log, good + "{\"query\": 3, \"cho");  // killed mid-write
  read = ReadLabelLog(log);
  CHECK(read.size() == 2);
  CHECK(ReadFile(log) == good);  // the unfinished answer was never committed
  WriteFileAtomic(log, "{\"query\": 1, \"choice\": \"A\"}\nnot json\n" + good);
  CHECK_THROWS_WITH(ReadLabelLog(log), Catch::Contains("labels.jsonl:2: expected one JSON answer"));
  CHECK(ReadLabelLog((d / "missing.jsonl").string()).empty());
}
