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
  // A complete (newline-terminated) last line is no torn write: an error, and the file is kept.
  const std::string typo = good + "{\"query\": 3, \"choise\": \"A\"}\n";
  WriteFileAtomic(log, typo);
  CHECK_THROWS_WITH(ReadLabelLog(log), Catch::Contains("labels.jsonl:3: expected one JSON answer"));
  CHECK(ReadFile(log) == typo);
  // A second, different answer to a query names both lines; the same answer twice is harmless.
  WriteFileAtomic(log, good + "{\"query\": 1, \"choice\": \"B\"}\n");
  CHECK_THROWS_WITH(ReadLabelLog(log), Catch::Contains("labels.jsonl:3: query 1 answered again") &&
                                           Catch::Contains("line 1 has 'A'"));
  WriteFileAtomic(log, good + "{\"query\": 1, \"choice\": \"A\"}\n");
  CHECK(ReadLabelLog(log).size() == 2);
  // Fields of the wrong type are named, not a JSON type error.
  WriteFileAtomic(log, "{\"query\": 1, \"choice\": \"A\", \"style\": 3}\n");
  CHECK_THROWS_WITH(ReadLabelLog(log), Catch::Contains("labels.jsonl:1: style: expected text"));
}
