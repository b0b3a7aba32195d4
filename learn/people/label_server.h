// The local web server for people in the loop (cpp-httplib): the labeling page of a run's
// pairwise queries and the pages of the user studies, both backed by the run's SQLite database
// (learn/label_db.h). Binds to 127.0.0.1 by default. As Jupyter does, against other web pages
// the person has open:
// - every request needs the access token, loopback included: ?token=... (in the printed URL),
//   the X-Stylecost-Token header, or the cookie a page visit with the token sets (HttpOnly,
//   SameSite=Strict), so that links without the token still work in that browser;
// - the Host header must name this server (the bound address, localhost or 127.0.0.1 on a
//   loopback bind), against DNS rebinding;
// - a POST must come from this origin (an Origin header, when sent, must match the Host) and
//   carry JSON (Content-Type: application/json; the page's close beacon to /release excepted);
// - an answer counts only from the labeler holding the query's lease.
// Serves only the run's own videos: those its database or its study design names, never a path
// from the request. Slow clients cannot starve it: read and write timeouts, a thread pool of
// 64, a listen backlog of 128, TCP_NODELAY.
//
// Labeling API (JSON):
//   GET  /api/label/next?labeler=NAME   -> {query: {id, question, video_a, video_b, ...} | null,
//                                           progress, can_undo, preparing, done}
//   POST /api/label/answer {labeler, query, choice: "A" | "B" | "tie"}
//   POST /api/label/undo   {labeler}
//   POST /api/label/release {labeler}      (the page was closed: its query goes back)
// Study API: learn/people/study_api.h. Operator (always with the token):
//   GET  /dashboard, /api/study/dashboard   -> progress, checks, outcomes and codes
// Errors: 4xx with {"error": "what was wrong"}.
#pragma once

#include <memory>
#include <string>

#include "learn/people/human_study.h"
#include "learn/people/online_study.h"

namespace stylecost {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;           // 0: any free port
  std::string token;         // the access token; generated when empty
  std::string run_dir;       // the database is run_dir/people.sqlite
  bool label = true;         // serve the labeling page
  bool study = false;        // serve the study pages (needs a complete run with videos)
  OnlineStudyConfig online;  // the study's entry, checks and exit (learn/people/study_api.h)
  double lease_s = 60;       // a query shown to a labeler is held for them this long, s
  bool log_requests = false;
  // Behind a reverse proxy (tools/deploy/): the participants' address, https://HOST[:PORT]. The
  // study's and labeling page's participant routes then need no token (the platform's ids
  // identify people; the operator's dashboard still needs it), the Host and Origin may name it,
  // and each client (X-Forwarded-For from a loopback proxy, else the peer) is rate limited.
  std::string public_url;
  double rate_per_s = 20, burst = 60;  // per client, every request
  double starts_per_min = 10;          // per client, new participants (burst of as many)
};

std::string PeopleDbPath(const std::string& run_dir);  // run_dir/people.sqlite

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
  // The participants' URL of a page: the public URL's, without the token, in public mode.
  std::string ParticipantUrl(const std::string& page) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stylecost
