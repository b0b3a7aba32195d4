// The local web server for people in the loop (cpp-httplib): the labeling page of a run's
// pairwise queries and the pages of the user studies, both backed by the run's SQLite database
// (learn/label_db.h). Binds to 127.0.0.1 by default; any other address requires the access
// token in every request (?token=... or the X-Stylecost-Token header). Serves only the run's
// own videos: those its database or its study design names, never a path from the request.
//
// Labeling API (JSON):
//   GET  /api/label/next?labeler=NAME   -> {query: {id, question, video_a, video_b, ...} | null,
//                                           progress, can_undo, preparing, done}
//   POST /api/label/answer {labeler, query, choice: "A" | "B" | "tie"}
//   POST /api/label/undo   {labeler}
//   POST /api/label/release {labeler}      (the page was closed: its query goes back)
// Study API:
//   POST /api/study/start  {study: 1 | 2}   -> {participant}
//   GET  /api/study/state?participant=ID    -> {page_index, pages, page | null, code}
//   POST /api/study/answer {participant, page, answer}
// Errors: 4xx with {"error": "what was wrong"}.
#pragma once

#include <memory>
#include <string>

#include "learn/people/human_study.h"

namespace stylecost {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;      // 0: any free port
  std::string token;    // required on a non-loopback bind; generated when empty
  std::string run_dir;  // the database is run_dir/people.sqlite
  bool label = true;    // serve the labeling page
  bool study = false;   // serve the study pages (needs a complete run with videos)
  double lease_s = 60;  // a query shown to a labeler is held for them this long, s
  bool log_requests = false;
};

std::string PeopleDbPath(const std::string& run_dir);  // run_dir/people.sqlite
bool IsLoopback(const std::string& bind);

class WebServer {
 public:
  // Throws InputError for a bad option or a study without a complete run.
  explicit WebServer(ServerOptions o);
  ~WebServer();
  // Binds; returns the port. Throws InputError naming the address when it cannot.
  int Bind();
  void Serve();  // blocks until Stop()
  void Stop();
  std::string Url(const std::string& page) const;  // with the token when one is required

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stylecost
