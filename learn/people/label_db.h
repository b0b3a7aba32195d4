// The run's SQLite database (RUN_DIR/people.sqlite, WAL): pairwise-label queries published by
// the learning jobs, the answers people give on the labeling page, and the participants and
// answers of the user studies. Every answer is one transaction, committed (synchronous=FULL)
// before the server replies, so a killed server or learning job loses no given answer.
//
// Several processes share the file: each learning job (a forked process) publishes its queries
// and waits for their answers; the server process hands queries out and records answers. Each
// process opens its own LabelDb; one LabelDb may be used by many threads (a mutex guards it).
#pragma once

#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace stylecost {

struct DbQuery {
  std::string id;  // "<job>/<number>", e.g. "sad_featurized/7"
  std::string job, style, question, task, instance;
  int number = 0, batch = 0;
  std::string video_a, video_b;  // relative to the run directory
  std::string digest;            // of both motions' waypoints: a regenerated query must match
};

struct DbAnswer {
  std::string query, labeler, choice, time;  // choice: A | B | tie; time: ISO 8601 UTC
};

struct LabelProgress {
  int answered = 0;   // current answers to published queries
  int budget = 0;     // total labels the registered jobs will ask for
  int preparing = 0;  // jobs preparing queries (planning, executing, rendering)
  int waiting = 0;    // jobs waiting for answers
  int done = 0, jobs = 0;
  std::map<std::string, std::pair<int, int>> per_style;  // style -> (answered, budget)
};

// kHeldByOther: lease_s > 0 and the query is leased, unexpired, to another labeler. A labeler
// whose own lease ran out (a person who watched the videos for minutes) still answers while
// nobody else holds the query.
enum class AnswerStatus { kOk, kUnknownQuery, kAlreadyAnswered, kConsumed, kHeldByOther };
enum class UndoStatus { kOk, kNothing, kConsumed };

class LabelDb {
 public:
  // Opens or creates the database. Throws InputError naming the path when it cannot, or when it
  // is not a stylecost database of this version.
  explicit LabelDb(const std::string& path);
  ~LabelDb();
  LabelDb(const LabelDb&) = delete;
  LabelDb& operator=(const LabelDb&) = delete;
  const std::string& path() const { return path_; }

  // ---- Learning jobs.
  void RegisterJob(const std::string& job, const std::string& style, int budget);
  void SetJobStatus(const std::string& job, const std::string& status);  // preparing|waiting|done
  // Inserts queries not yet present. A present query must have the same digest, else
  // InputError (the configuration or the code changed since it was asked).
  void Publish(const std::vector<DbQuery>& queries);
  // Current (not undone) answers of these queries, by query id.
  std::map<std::string, DbAnswer> Answers(const std::vector<std::string>& ids);
  // In one transaction: if every query has an answer, marks them consumed (no more undo) and
  // returns true with the answers; else false.
  bool Consume(const std::vector<std::string>& ids, std::map<std::string, DbAnswer>* answers);

  // ---- The labeling page.
  // The first published, unanswered query not held by another labeler (a lease of lease_s);
  // leases it to this labeler. Queries come in publication order.
  std::optional<DbQuery> Next(const std::string& labeler, double lease_s);
  // Gives back the queries this labeler holds (the page was closed).
  void Release(const std::string& labeler);
  // lease_s > 0: only the labeler holding the query's lease (of lease_s) may answer it.
  AnswerStatus Answer(const std::string& query, const std::string& labeler,
                      const std::string& choice, std::string* answered_by = nullptr,
                      double lease_s = 0);
  // Withdraws this labeler's last answer if its batch was not yet used for learning.
  UndoStatus UndoLast(const std::string& labeler, std::string* query = nullptr);
  bool CanUndo(const std::string& labeler);
  int AnsweredBy(const std::string& labeler);
  // A crowd labeler's completion code (online.labels_per_person): the stored one, or `code`
  // stored now (the first call wins); "" for `code` "" and none stored.
  std::string LabelerCode(const std::string& labeler, const std::string& code = "");
  LabelProgress Progress();
  bool IsQueryVideo(const std::string& rel);

  // ---- User studies. A page's answer is a JSON text; pages are numbered from 0.
  struct Participant {
    int number = 0;  // 1, 2, ... in order of arrival, per study
    std::string id;  // random, given to the browser
    int study = 0;
    std::string plan;  // JSON: the participant's pages
    std::string started, finished, code;
    // Online studies (learn/people/online_study.h): the platform's id (unique per study), the
    // entry link's stored parameters (JSON object), "complete" | "screened_out" once finished.
    std::string external_id, entry = "{}", outcome;
    int comprehension_tries = 0;
    std::string comprehension_passed;  // time of the passing try, "" before
    bool resumed = false;              // NewParticipant: an existing participant of this id
  };
  // A new participant, or (external_id given and known in this study) that participant again,
  // with resumed set: one attempt per platform id.
  Participant NewParticipant(int study, const std::string& id,
                             const std::function<std::string(int number)>& plan,
                             const std::string& external_id = "", const std::string& entry = "{}");
  std::optional<Participant> FindParticipant(const std::string& id);
  int PagesAnswered(const std::string& participant);
  int FailedChecks(const std::string& participant);
  // The time (Unix s) the page was first shown to the participant, recorded on the first call.
  double PageServed(const std::string& participant, int page);
  // A comprehension try; returns the tries so far (this one included).
  int RecordComprehension(const std::string& participant, const std::string& answers_json,
                          bool passed);
  // kOk; kAlreadyAnswered when the page is answered (pages are answered in order: a page other
  // than the next is kUnknownQuery). passed: -1 not a check, 0 failed, 1 passed. A non-empty
  // finish_code finishes the participant (outcome) in the same transaction as the answer, so a
  // code exists only for committed answers.
  AnswerStatus AnswerPage(const std::string& participant, int page, const std::string& json,
                          const std::string& viewing = "{}", int passed = -1,
                          const std::string& finish_code = "",
                          const std::string& outcome = "complete");
  void Finish(const std::string& participant, const std::string& code,
              const std::string& outcome = "complete");
  std::vector<Participant> Participants();
  // (participant id, page, JSON, time) of every study answer, in order.
  struct PageAnswer {
    std::string participant;
    int page;
    std::string json, time;
    std::string viewing = "{}";  // {plays, replays, ms} from the page
    int passed = -1;             // a check page: 0 or 1
    double served = 0;           // Unix s the page was first shown (0: unknown)
  };
  std::vector<PageAnswer> PageAnswers();

 private:
  void Exec(const std::string& sql);
  std::map<std::string, DbAnswer> CurrentAnswers(const std::vector<std::string>& ids);  // unlocked
  std::string path_;
  sqlite3* db_ = nullptr;
  std::mutex mu_;
};

}  // namespace stylecost
