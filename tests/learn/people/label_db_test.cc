// learn/people/label_db: the run's SQLite store (queries, leases, answers, undo, use for
// learning, study participants' pages).
#include "learn/people/label_db.h"

#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "learn/people/human_study.h"
#include "tests/learn/people/people_test_util.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;
using nlohmann::json;

TEST_CASE("label database: leases, answers, undo and use for learning") {
  const fs::path dir = test::TempDir("stylecost_label_db");
  const std::string path = (dir / "people.sqlite").string();
  std::vector<std::string> ids;
  {
    LabelDb db(path);
    db.RegisterJob("sad_featurized", "sad", 8);
    std::vector<DbQuery> qs;
    for (int n = 1; n <= 4; ++n) {
      qs.push_back(test::Q(n));
      ids.push_back(qs.back().id);
    }
    db.Publish(qs);
    db.Publish(qs);  // again after a restart: nothing changes
    CHECK(db.IsQueryVideo("label_videos/sad_featurized/q2_b.mp4"));
    CHECK_FALSE(db.IsQueryVideo("manifest.json"));
    // Two labelers get different queries; each keeps theirs while the lease lasts.
    const auto a = db.Next("alice", 60), b = db.Next("bob", 60);
    REQUIRE(a);
    REQUIRE(b);
    CHECK(a->id == ids[0]);
    CHECK(b->id == ids[1]);
    CHECK(db.Next("alice", 60)->id == ids[0]);
    CHECK(db.Next("carol", 60)->id == ids[2]);
    // An expired lease (0 s) frees the query for another labeler.
    CHECK(db.Next("dave", 0)->id == ids[0]);
    // So does closing the page: carol's query goes to erin.
    db.Release("carol");
    CHECK(db.Next("erin", 60)->id == ids[2]);
    CHECK(db.Answer(ids[0], "alice", "A") == AnswerStatus::kOk);
    std::string by;
    CHECK(db.Answer(ids[0], "bob", "B", &by) == AnswerStatus::kAlreadyAnswered);
    CHECK(by == "alice");
    CHECK(db.Answer("sad_featurized/99", "bob", "B") == AnswerStatus::kUnknownQuery);
    CHECK(db.Answer(ids[1], "bob", "B") == AnswerStatus::kOk);
    CHECK(db.Answer(ids[2], "alice", "tie") == AnswerStatus::kOk);
    CHECK(db.Progress().answered == 3);
    CHECK(db.Progress().budget == 8);
    CHECK(db.AnsweredBy("alice") == 2);
    // Not all answered: not used.
    std::map<std::string, DbAnswer> got;
    CHECK_FALSE(db.Consume(ids, &got));
    // Undo withdraws alice's last answer and gives her that query back first.
    std::string undone;
    CHECK(db.UndoLast("alice", &undone) == UndoStatus::kOk);
    CHECK(undone == ids[2]);
    CHECK(db.Answers(ids).size() == 2);
    CHECK(db.Next("alice", 60)->id == ids[2]);
    CHECK(db.Answer(ids[2], "alice", "B") == AnswerStatus::kOk);
    CHECK(db.Answer(ids[3], "bob", "A") == AnswerStatus::kOk);
    CHECK(db.CanUndo("alice"));
    REQUIRE(db.Consume(ids, &got));
    CHECK(got.at(ids[2]).choice == "B");
    CHECK(got.at(ids[0]).labeler == "alice");
    // Used for learning: no more undo or answers.
    CHECK_FALSE(db.CanUndo("alice"));
    CHECK(db.UndoLast("alice") == UndoStatus::kConsumed);
    CHECK(db.Answers(ids).size() == 4);
    CHECK(db.UndoLast("nobody") == UndoStatus::kNothing);
    CHECK_FALSE(db.Next("alice", 60));
    // A regenerated query that differs from the published one is refused.
    CHECK_THROWS_WITH(db.Publish({test::Q(2, "other")}),
                      Catch::Contains("differs from the one this setup asks"));
  }
  {  // Everything committed is there after reopening.
    LabelDb db(path);
    const auto got = db.Answers(ids);
    REQUIRE(got.size() == 4);
    CHECK(got.at(ids[0]).choice == "A");
    CHECK(got.at(ids[1]).choice == "B");
    CHECK(got.at(ids[2]).choice == "B");
    CHECK(got.at(ids[3]).choice == "A");
    CHECK_FALSE(got.at(ids[0]).time.empty());
  }
  // A file that is not a stylecost database, and one of another schema version.
  const std::string junk = test::WriteText(dir, "junk.sqlite", "this is not a database at all");
  CHECK_THROWS_WITH(LabelDb(junk), Catch::Contains("junk.sqlite"));
  {
    sqlite3* raw = nullptr;
    REQUIRE(sqlite3_open(path.c_str(), &raw) == SQLITE_OK);
    REQUIRE(sqlite3_exec(raw, "UPDATE meta SET value = '99' WHERE key = 'schema'", nullptr, nullptr,
                         nullptr) == SQLITE_OK);
    sqlite3_close(raw);
  }
  CHECK_THROWS_WITH(LabelDb(path), Catch::Contains("another schema version (99"));
}

TEST_CASE(
    "label database: an answer after the own lease ran out is kept while nobody else holds it") {
  const fs::path dir = test::TempDir("stylecost_label_db_lease");
  LabelDb db((dir / "people.sqlite").string());
  db.RegisterJob("sad_featurized", "sad", 8);
  std::vector<DbQuery> qs = {test::Q(1), test::Q(2)};
  db.Publish(qs);
  REQUIRE(db.Next("dave", 60)->id == qs[0].id);
  // dave watched for longer than the lease (here: a lease of 1 ns): nobody else took it.
  CHECK(db.Answer(qs[0].id, "dave", "A", nullptr, 1e-9) == AnswerStatus::kOk);
  // A query another labeler holds (unexpired) is refused.
  REQUIRE(db.Next("erin", 60)->id == qs[1].id);
  CHECK(db.Answer(qs[1].id, "dave", "B", nullptr, 60) == AnswerStatus::kHeldByOther);
  // Once erin's lease has run out, dave's answer counts.
  CHECK(db.Answer(qs[1].id, "dave", "B", nullptr, 1e-9) == AnswerStatus::kOk);
}

TEST_CASE("label database: study participants answer their pages in order, once") {
  const fs::path dir = test::TempDir("stylecost_study_db");
  LabelDb db((dir / "people.sqlite").string());
  const auto p1 = db.NewParticipant(1, "aaa", [](int n) { return "[1,2]"; });
  const auto p2 = db.NewParticipant(1, "bbb", [](int n) { return "[1,2]"; });
  const auto q1 = db.NewParticipant(2, "ccc", [](int n) { return "[" + std::to_string(n) + "]"; });
  CHECK(p1.number == 1);
  CHECK(p2.number == 2);
  CHECK(q1.number == 1);                                                // numbered per study
  CHECK(db.AnswerPage("aaa", 1, "{}") == AnswerStatus::kUnknownQuery);  // not the next page
  CHECK(db.AnswerPage("aaa", 0, "{\"x\":1}") == AnswerStatus::kOk);
  CHECK(db.AnswerPage("aaa", 0, "{}") == AnswerStatus::kAlreadyAnswered);
  CHECK(db.PagesAnswered("aaa") == 1);
  db.Finish("aaa", "code-1");
  db.Finish("aaa", "code-2");  // the first code stays
  CHECK(db.FindParticipant("aaa")->code == "code-1");
  CHECK_FALSE(db.FindParticipant("zzz"));
  CHECK(db.PageAnswers().size() == 1);
}
