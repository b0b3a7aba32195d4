#include "learn/people/label_db.h"

#include <sqlite3.h>

#include <chrono>
#include <ctime>

#include "core/error.h"

namespace stylecost {
namespace {

// 2: online studies (issue 28): participants' platform ids, entry, outcome and comprehension
// tries; answers' viewing records and check results; the time each page was first shown.
constexpr int kSchemaVersion = 2;

// Unix time in s and ISO 8601 UTC with milliseconds.
double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
std::string IsoNow() {
  const double t = UnixNow();
  const std::time_t s = static_cast<std::time_t>(t);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", std::gmtime(&s));
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>((t - s) * 1000));
  return out;
}

// A prepared statement; binds by position from 1; throws with the database's message.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) Fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& Bind(int i, int v) {
    sqlite3_bind_int(s_, i, v);
    return *this;
  }
  Stmt& Bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  bool Step() {  // true: a row
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail("step");
    return false;
  }
  void Run() {
    Step();
    Reset();
  }
  void Reset() { sqlite3_reset(s_); }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  int Int(int c) const { return sqlite3_column_int(s_, c); }
  double Double(int c) const { return sqlite3_column_double(s_, c); }
  bool Null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }

 private:
  [[noreturn]] void Fail(const char* what) {
    throw InputError(path_ + ": SQLite " + what + " failed: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* s_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when left by an exception.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& path) : db_(db), path_(path) {
    Exec("BEGIN IMMEDIATE");
  }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    Exec("COMMIT");
    done_ = true;
  }

 private:
  void Exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string m = err ? err : "?";
      sqlite3_free(err);
      throw InputError(path_ + ": SQLite: " + sql + ": " + m);
    }
  }
  sqlite3* db_;
  std::string path_;
  bool done_ = false;
};

DbQuery ReadQuery(const Stmt& s) {  // columns in QUERY_COLUMNS order
  DbQuery q;
  q.id = s.Text(0);
  q.job = s.Text(1);
  q.number = s.Int(2);
  q.batch = s.Int(3);
  q.style = s.Text(4);
  q.question = s.Text(5);
  q.task = s.Text(6);
  q.instance = s.Text(7);
  q.video_a = s.Text(8);
  q.video_b = s.Text(9);
  q.digest = s.Text(10);
  return q;
}
#define QUERY_COLUMNS \
  "id, job, number, batch, style, question, task, instance, video_a, video_b, digest"

}  // namespace

LabelDb::LabelDb(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path + ": cannot open the database: " + m);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    Exec("PRAGMA journal_mode=WAL");
    Exec("PRAGMA synchronous=FULL");
    Exec("PRAGMA foreign_keys=ON");
    Exec(
        "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "CREATE TABLE IF NOT EXISTS jobs(job TEXT PRIMARY KEY, style TEXT NOT NULL, budget INTEGER "
        "NOT NULL, status TEXT NOT NULL, updated REAL NOT NULL);"
        "CREATE TABLE IF NOT EXISTS queries(seq INTEGER PRIMARY KEY AUTOINCREMENT, id TEXT UNIQUE "
        "NOT NULL, job TEXT NOT NULL, number INTEGER NOT NULL, batch INTEGER NOT NULL, style TEXT "
        "NOT NULL, question TEXT NOT NULL, task TEXT NOT NULL, instance TEXT NOT NULL, video_a "
        "TEXT "
        "NOT NULL, video_b TEXT NOT NULL, digest TEXT NOT NULL, published TEXT NOT NULL, consumed "
        "INTEGER NOT NULL DEFAULT 0, leased_by TEXT, leased_at REAL);"
        "CREATE TABLE IF NOT EXISTS answers(seq INTEGER PRIMARY KEY AUTOINCREMENT, query TEXT NOT "
        "NULL REFERENCES queries(id), labeler TEXT NOT NULL, choice TEXT NOT NULL CHECK (choice IN "
        "('A','B','tie')), time TEXT NOT NULL, undone TEXT);"
        "CREATE UNIQUE INDEX IF NOT EXISTS one_answer ON answers(query) WHERE undone IS NULL;"
        "CREATE TABLE IF NOT EXISTS participants(id TEXT PRIMARY KEY, study INTEGER NOT NULL, "
        "number INTEGER NOT NULL, plan TEXT NOT NULL, started TEXT NOT NULL, finished TEXT, code "
        "TEXT, UNIQUE(study, number));"
        "CREATE TABLE IF NOT EXISTS study_answers(participant TEXT NOT NULL REFERENCES "
        "participants(id), page INTEGER NOT NULL, answer TEXT NOT NULL, time TEXT NOT NULL, "
        "PRIMARY KEY(participant, page));");
    // A new database starts at version 1's tables and migrates like an old one.
    Stmt v(db_, path_, "INSERT OR IGNORE INTO meta(key, value) VALUES('schema', '1')");
    v.Run();
    Stmt r(db_, path_, "SELECT value FROM meta WHERE key = 'schema'");
    const std::string version = r.Step() ? r.Text(0) : "?";
    r.Reset();
    if (version == "1") {
      Transaction t(db_, path_);  // another process may have migrated meanwhile: look again
      Stmt again(db_, path_, "SELECT value FROM meta WHERE key = 'schema'");
      const bool still_1 = again.Step() && again.Text(0) == "1";
      again.Reset();
      if (still_1)
        Exec(
            "ALTER TABLE participants ADD COLUMN external_id TEXT;"
            "ALTER TABLE participants ADD COLUMN entry TEXT NOT NULL DEFAULT '{}';"
            "ALTER TABLE participants ADD COLUMN outcome TEXT;"
            "ALTER TABLE participants ADD COLUMN comprehension_tries INTEGER NOT NULL DEFAULT 0;"
            "ALTER TABLE participants ADD COLUMN comprehension_passed TEXT;"
            "CREATE UNIQUE INDEX one_attempt ON participants(study, external_id) WHERE "
            "external_id IS NOT NULL;"
            "ALTER TABLE study_answers ADD COLUMN viewing TEXT NOT NULL DEFAULT '{}';"
            "ALTER TABLE study_answers ADD COLUMN passed INTEGER;"
            "CREATE TABLE page_views(participant TEXT NOT NULL REFERENCES participants(id), page "
            "INTEGER NOT NULL, served REAL NOT NULL, PRIMARY KEY(participant, page));"
            "CREATE TABLE labelers(name TEXT PRIMARY KEY, code TEXT NOT NULL, finished TEXT NOT "
            "NULL);"
            "CREATE TABLE study_events(seq INTEGER PRIMARY KEY AUTOINCREMENT, participant TEXT NOT "
            "NULL REFERENCES participants(id), time TEXT NOT NULL, kind TEXT NOT NULL, detail TEXT "
            "NOT NULL);"
            "UPDATE meta SET value = '2' WHERE key = 'schema';");
      t.Commit();
    } else if (version != std::to_string(kSchemaVersion)) {
      throw InputError(path + ": a stylecost database of another schema version (" + version +
                       ", expected " + std::to_string(kSchemaVersion) + ")");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

LabelDb::~LabelDb() { sqlite3_close(db_); }

void LabelDb::Exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string m = err ? err : "?";
    sqlite3_free(err);
    throw InputError(path_ + ": " + m +
                     (m.find("not a database") != std::string::npos
                          ? " (expected a stylecost SQLite database)"
                          : ""));
  }
}

void LabelDb::RegisterJob(const std::string& job, const std::string& style, int budget) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_,
         "INSERT INTO jobs(job, style, budget, status, updated) VALUES(?, ?, ?, 'preparing', ?) "
         "ON CONFLICT(job) DO UPDATE SET style = excluded.style, budget = excluded.budget");
  s.Bind(1, job).Bind(2, style).Bind(3, budget).Bind(4, UnixNow()).Run();
}

void LabelDb::SetJobStatus(const std::string& job, const std::string& status) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_, "UPDATE jobs SET status = ?, updated = ? WHERE job = ?");
  s.Bind(1, status).Bind(2, UnixNow()).Bind(3, job).Run();
}

void LabelDb::Publish(const std::vector<DbQuery>& queries) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  for (const DbQuery& q : queries) {
    Stmt f(db_, path_, "SELECT digest FROM queries WHERE id = ?");
    f.Bind(1, q.id);
    if (f.Step()) {
      if (f.Text(0) != q.digest)
        throw InputError(path_ + ": query " + q.id +
                         ": the published query differs from the one this setup asks (the "
                         "configuration or the code changed); start a fresh run");
      continue;
    }
    Stmt s(db_, path_,
           "INSERT INTO queries(id, job, number, batch, style, question, task, instance, video_a, "
           "video_b, digest, published) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.Bind(1, q.id).Bind(2, q.job).Bind(3, q.number).Bind(4, q.batch).Bind(5, q.style);
    s.Bind(6, q.question).Bind(7, q.task).Bind(8, q.instance).Bind(9, q.video_a);
    s.Bind(10, q.video_b).Bind(11, q.digest).Bind(12, IsoNow()).Run();
  }
  t.Commit();
}

std::map<std::string, DbAnswer> LabelDb::Answers(const std::vector<std::string>& ids) {
  std::lock_guard<std::mutex> l(mu_);
  return CurrentAnswers(ids);
}

std::map<std::string, DbAnswer> LabelDb::CurrentAnswers(const std::vector<std::string>& ids) {
  std::map<std::string, DbAnswer> out;
  Stmt s(db_, path_,
         "SELECT query, labeler, choice, time FROM answers WHERE query = ? AND undone IS NULL");
  for (const std::string& id : ids) {
    s.Bind(1, id);
    if (s.Step()) out[id] = {s.Text(0), s.Text(1), s.Text(2), s.Text(3)};
    s.Reset();
  }
  return out;
}

bool LabelDb::Consume(const std::vector<std::string>& ids,
                      std::map<std::string, DbAnswer>* answers) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  std::map<std::string, DbAnswer> got = CurrentAnswers(ids);
  if (got.size() != ids.size()) return false;
  Stmt u(db_, path_, "UPDATE queries SET consumed = 1 WHERE id = ?");
  for (const std::string& id : ids) u.Bind(1, id).Run();
  t.Commit();
  if (answers) *answers = std::move(got);
  return true;
}

std::optional<DbQuery> LabelDb::Next(const std::string& labeler, double lease_s) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  const double now = UnixNow();
  // First the query this labeler holds, then the first free one.
  Stmt s(db_, path_,
         "SELECT " QUERY_COLUMNS
         " FROM queries q WHERE NOT EXISTS (SELECT 1 FROM answers a WHERE a.query = q.id AND "
         "a.undone IS NULL) AND (leased_by IS NULL OR leased_by = ?1 OR leased_at < ?2) ORDER BY "
         "(leased_by IS ?1 AND leased_at >= ?2) DESC, seq LIMIT 1");
  s.Bind(1, labeler).Bind(2, now - lease_s);
  if (!s.Step()) return std::nullopt;
  DbQuery q = ReadQuery(s);
  Stmt u(db_, path_, "UPDATE queries SET leased_by = ?, leased_at = ? WHERE id = ?");
  u.Bind(1, labeler).Bind(2, now).Bind(3, q.id).Run();
  t.Commit();
  return q;
}

void LabelDb::Release(const std::string& labeler) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_, "UPDATE queries SET leased_by = NULL, leased_at = NULL WHERE leased_by = ?");
  s.Bind(1, labeler).Run();
}

AnswerStatus LabelDb::Answer(const std::string& query, const std::string& labeler,
                             const std::string& choice, std::string* answered_by, double lease_s) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  // Held by another labeler: leased to someone else and that lease still runs. A labeler whose
  // own lease ran out (a person watching the videos for minutes) still answers while nobody else
  // took the query.
  Stmt q(db_, path_,
         "SELECT consumed, leased_by IS NOT NULL AND leased_by != ?2 AND leased_at >= ?3 FROM "
         "queries WHERE id = ?1");
  q.Bind(1, query).Bind(2, labeler).Bind(3, UnixNow() - lease_s);
  if (!q.Step()) return AnswerStatus::kUnknownQuery;
  if (q.Int(0)) return AnswerStatus::kConsumed;
  const bool other = q.Int(1) == 1;
  Stmt a(db_, path_, "SELECT labeler FROM answers WHERE query = ? AND undone IS NULL");
  a.Bind(1, query);
  if (a.Step()) {
    if (answered_by) *answered_by = a.Text(0);
    return AnswerStatus::kAlreadyAnswered;
  }
  if (lease_s > 0 && other) return AnswerStatus::kHeldByOther;
  Stmt s(db_, path_, "INSERT INTO answers(query, labeler, choice, time) VALUES(?, ?, ?, ?)");
  s.Bind(1, query).Bind(2, labeler).Bind(3, choice).Bind(4, IsoNow()).Run();
  Stmt u(db_, path_, "UPDATE queries SET leased_by = NULL, leased_at = NULL WHERE id = ?");
  u.Bind(1, query).Run();
  t.Commit();
  return AnswerStatus::kOk;
}

UndoStatus LabelDb::UndoLast(const std::string& labeler, std::string* query) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  Stmt s(db_, path_,
         "SELECT a.seq, a.query, q.consumed FROM answers a JOIN queries q ON q.id = a.query WHERE "
         "a.labeler = ? AND a.undone IS NULL ORDER BY a.seq DESC LIMIT 1");
  s.Bind(1, labeler);
  if (!s.Step()) return UndoStatus::kNothing;
  if (query) *query = s.Text(1);
  if (s.Int(2)) return UndoStatus::kConsumed;
  const int seq = s.Int(0);
  const std::string qid = s.Text(1);
  Stmt u(db_, path_, "UPDATE answers SET undone = ? WHERE seq = ?");
  u.Bind(1, IsoNow()).Bind(2, seq).Run();
  // The labeler gets the query back first.
  Stmt lq(db_, path_, "UPDATE queries SET leased_by = ?, leased_at = ? WHERE id = ?");
  lq.Bind(1, labeler).Bind(2, UnixNow()).Bind(3, qid).Run();
  t.Commit();
  return UndoStatus::kOk;
}

bool LabelDb::CanUndo(const std::string& labeler) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_,
         "SELECT q.consumed FROM answers a JOIN queries q ON q.id = a.query WHERE a.labeler = ? "
         "AND a.undone IS NULL ORDER BY a.seq DESC LIMIT 1");
  s.Bind(1, labeler);
  return s.Step() && s.Int(0) == 0;
}

int LabelDb::AnsweredBy(const std::string& labeler) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_, "SELECT COUNT(*) FROM answers WHERE labeler = ? AND undone IS NULL");
  s.Bind(1, labeler);
  return s.Step() ? s.Int(0) : 0;
}

std::string LabelDb::LabelerCode(const std::string& labeler, const std::string& code) {
  std::lock_guard<std::mutex> l(mu_);
  if (!code.empty()) {
    Stmt i(db_, path_, "INSERT OR IGNORE INTO labelers(name, code, finished) VALUES(?, ?, ?)");
    i.Bind(1, labeler).Bind(2, code).Bind(3, IsoNow()).Run();
  }
  Stmt s(db_, path_, "SELECT code FROM labelers WHERE name = ?");
  s.Bind(1, labeler);
  return s.Step() ? s.Text(0) : "";
}

LabelProgress LabelDb::Progress() {
  std::lock_guard<std::mutex> l(mu_);
  LabelProgress p;
  Stmt j(db_, path_, "SELECT style, budget, status FROM jobs");
  while (j.Step()) {
    ++p.jobs;
    p.budget += j.Int(1);
    p.per_style[j.Text(0)].second += j.Int(1);
    const std::string st = j.Text(2);
    p.preparing += st == "preparing";
    p.waiting += st == "waiting";
    p.done += st == "done";
  }
  // A job whose published queries are all answered is about to use them: preparing too.
  Stmt w(db_, path_,
         "SELECT COUNT(*) FROM jobs j WHERE status = 'waiting' AND NOT EXISTS (SELECT 1 FROM "
         "queries q WHERE q.job = j.job AND q.consumed = 0 AND NOT EXISTS (SELECT 1 FROM answers a "
         "WHERE a.query = q.id AND a.undone IS NULL))");
  if (w.Step()) {
    p.preparing += w.Int(0);
    p.waiting -= w.Int(0);
  }
  Stmt a(db_, path_,
         "SELECT q.style, COUNT(*) FROM answers a JOIN queries q ON q.id = a.query WHERE a.undone "
         "IS NULL GROUP BY q.style");
  while (a.Step()) {
    p.answered += a.Int(1);
    p.per_style[a.Text(0)].first += a.Int(1);
  }
  return p;
}

bool LabelDb::IsQueryVideo(const std::string& rel) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_, "SELECT 1 FROM queries WHERE video_a = ?1 OR video_b = ?1 LIMIT 1");
  s.Bind(1, rel);
  return s.Step();
}

namespace {
constexpr const char* kParticipantColumns =
    "id, study, number, plan, started, finished, code, external_id, entry, outcome, "
    "comprehension_tries, comprehension_passed";

LabelDb::Participant ReadParticipant(const Stmt& s) {
  LabelDb::Participant p;
  p.id = s.Text(0);
  p.study = s.Int(1);
  p.number = s.Int(2);
  p.plan = s.Text(3);
  p.started = s.Text(4);
  p.finished = s.Text(5);
  p.code = s.Text(6);
  p.external_id = s.Text(7);
  p.entry = s.Null(8) ? "{}" : s.Text(8);
  p.outcome = s.Text(9);
  p.comprehension_tries = s.Int(10);
  p.comprehension_passed = s.Text(11);
  return p;
}
}  // namespace

LabelDb::Participant LabelDb::NewParticipant(int study, const std::string& id,
                                             const std::function<std::string(int)>& plan,
                                             const std::string& external_id,
                                             const std::string& entry) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  if (!external_id.empty()) {
    const std::string sql = std::string("SELECT ") + kParticipantColumns +
                            " FROM participants WHERE study = ? AND external_id = ?";
    Stmt f(db_, path_, sql.c_str());
    f.Bind(1, study).Bind(2, external_id);
    if (f.Step()) {
      Participant p = ReadParticipant(f);
      p.resumed = true;
      return p;  // the transaction rolls back: nothing was written
    }
  }
  Stmt n(db_, path_, "SELECT COALESCE(MAX(number), 0) + 1 FROM participants WHERE study = ?");
  n.Bind(1, study);
  n.Step();
  Participant p;
  p.number = n.Int(0);
  p.id = id;
  p.study = study;
  p.plan = plan(p.number);
  p.started = IsoNow();
  p.external_id = external_id;
  p.entry = entry;
  Stmt s(db_, path_,
         "INSERT INTO participants(id, study, number, plan, started, external_id, entry) "
         "VALUES(?, ?, ?, ?, ?, NULLIF(?, ''), ?)");
  s.Bind(1, p.id).Bind(2, study).Bind(3, p.number).Bind(4, p.plan).Bind(5, p.started);
  s.Bind(6, external_id).Bind(7, entry).Run();
  t.Commit();
  return p;
}

std::optional<LabelDb::Participant> LabelDb::FindParticipant(const std::string& id) {
  std::lock_guard<std::mutex> l(mu_);
  const std::string sql =
      std::string("SELECT ") + kParticipantColumns + " FROM participants WHERE id = ?";
  Stmt s(db_, path_, sql.c_str());
  s.Bind(1, id);
  if (!s.Step()) return std::nullopt;
  return ReadParticipant(s);
}

int LabelDb::PagesAnswered(const std::string& participant) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_, "SELECT COUNT(*) FROM study_answers WHERE participant = ?");
  s.Bind(1, participant);
  return s.Step() ? s.Int(0) : 0;
}

int LabelDb::FailedChecks(const std::string& participant) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_, "SELECT COUNT(*) FROM study_answers WHERE participant = ? AND passed = 0");
  s.Bind(1, participant);
  return s.Step() ? s.Int(0) : 0;
}

double LabelDb::PageServed(const std::string& participant, int page) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt i(db_, path_, "INSERT OR IGNORE INTO page_views(participant, page, served) VALUES(?, ?, ?)");
  i.Bind(1, participant).Bind(2, page).Bind(3, UnixNow()).Run();
  Stmt s(db_, path_, "SELECT served FROM page_views WHERE participant = ? AND page = ?");
  s.Bind(1, participant).Bind(2, page);
  return s.Step() ? s.Double(0) : 0;
}

int LabelDb::RecordComprehension(const std::string& participant, const std::string& answers,
                                 bool passed) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  Stmt e(db_, path_,
         "INSERT INTO study_events(participant, time, kind, detail) VALUES(?, ?, "
         "'comprehension', ?)");
  const std::string detail = std::string("{\"answers\": ") + answers +
                             ", \"passed\": " + (passed ? "true" : "false") + "}";
  e.Bind(1, participant).Bind(2, IsoNow()).Bind(3, detail).Run();
  Stmt u(db_, path_,
         "UPDATE participants SET comprehension_tries = comprehension_tries + 1, "
         "comprehension_passed = CASE WHEN ?2 AND comprehension_passed IS NULL THEN ?3 ELSE "
         "comprehension_passed END WHERE id = ?1");
  u.Bind(1, participant).Bind(2, passed ? 1 : 0).Bind(3, IsoNow()).Run();
  Stmt c(db_, path_, "SELECT comprehension_tries FROM participants WHERE id = ?");
  c.Bind(1, participant);
  const int tries = c.Step() ? c.Int(0) : 0;
  c.Reset();
  t.Commit();
  return tries;
}

AnswerStatus LabelDb::AnswerPage(const std::string& participant, int page, const std::string& json,
                                 const std::string& viewing, int passed,
                                 const std::string& finish_code, const std::string& outcome) {
  std::lock_guard<std::mutex> l(mu_);
  Transaction t(db_, path_);
  Stmt c(db_, path_, "SELECT COUNT(*) FROM study_answers WHERE participant = ?");
  c.Bind(1, participant);
  c.Step();
  const int answered = c.Int(0);
  c.Reset();
  if (page < answered) return AnswerStatus::kAlreadyAnswered;
  if (page > answered) return AnswerStatus::kUnknownQuery;
  Stmt s(db_, path_,
         "INSERT INTO study_answers(participant, page, answer, time, viewing, passed) VALUES(?, "
         "?, ?, ?, ?, CASE WHEN ? < 0 THEN NULL ELSE ?6 END)");
  s.Bind(1, participant).Bind(2, page).Bind(3, json).Bind(4, IsoNow()).Bind(5, viewing);
  s.Bind(6, passed).Run();
  if (!finish_code.empty()) {
    Stmt f(db_, path_,
           "UPDATE participants SET finished = ?, code = ?, outcome = ? WHERE id = ? AND "
           "finished IS NULL");
    f.Bind(1, IsoNow()).Bind(2, finish_code).Bind(3, outcome).Bind(4, participant).Run();
  }
  t.Commit();
  return AnswerStatus::kOk;
}

void LabelDb::Finish(const std::string& participant, const std::string& code,
                     const std::string& outcome) {
  std::lock_guard<std::mutex> l(mu_);
  Stmt s(db_, path_,
         "UPDATE participants SET finished = ?, code = ?, outcome = ? WHERE id = ? AND finished "
         "IS NULL");
  s.Bind(1, IsoNow()).Bind(2, code).Bind(3, outcome).Bind(4, participant).Run();
}

std::vector<LabelDb::Participant> LabelDb::Participants() {
  std::lock_guard<std::mutex> l(mu_);
  std::vector<Participant> out;
  const std::string sql =
      std::string("SELECT ") + kParticipantColumns + " FROM participants ORDER BY study, number";
  Stmt s(db_, path_, sql.c_str());
  while (s.Step()) out.push_back(ReadParticipant(s));
  return out;
}

std::vector<LabelDb::PageAnswer> LabelDb::PageAnswers() {
  std::lock_guard<std::mutex> l(mu_);
  std::vector<PageAnswer> out;
  Stmt s(db_, path_,
         "SELECT a.participant, a.page, a.answer, a.time, a.viewing, COALESCE(a.passed, -1), "
         "COALESCE(v.served, 0) FROM study_answers a LEFT JOIN page_views v ON v.participant = "
         "a.participant AND v.page = a.page ORDER BY a.participant, a.page");
  while (s.Step()) {
    PageAnswer a{s.Text(0), s.Int(1), s.Text(2), s.Text(3)};
    a.viewing = s.Text(4);
    a.passed = s.Int(5);
    a.served = s.Double(6);
    out.push_back(a);
  }
  return out;
}

}  // namespace stylecost
