#include "learn/people/label_server.h"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/people/label_db.h"
#include "learn/people/rate_limit.h"
#include "learn/people/study_api.h"
#include "learn/preferences.h"
// Last: cpp-httplib (see there).
#include "learn/people/http_util.h"

namespace stylecost {
using nlohmann::json;

namespace {

bool GoodName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == ' ' || c == '_' || c == '-' || c == '.' || c == '@'))
      return false;
  return true;
}

// The labeler's name from a request body; on failure replies 400 and returns false.
bool BodyLabeler(const json& b, httplib::Response& res, std::string* who) {
  if (!b.contains("labeler") || !b["labeler"].is_string() ||
      !GoodName(b["labeler"].get<std::string>())) {
    Error(res, 400, "labeler: expected a name of 1-64 letters, digits, spaces, _-.@");
    return false;
  }
  *who = b["labeler"].get<std::string>();
  return true;
}

json QueryJson(const DbQuery& q) {
  return {
      {"id", q.id},          {"job", q.job},           {"style", q.style}, {"question", q.question},
      {"task", q.task},      {"instance", q.instance}, {"batch", q.batch}, {"video_a", q.video_a},
      {"video_b", q.video_b}};
}

}  // namespace

std::string PeopleDbPath(const std::string& run_dir) { return run_dir + "/people.sqlite"; }

struct WebServer::Impl {
  ServerOptions o;
  bool need_token = false;
  int port = 0;
  int listen_fd = -1;  // the listening socket (its backlog is raised after bind)
  httplib::Server svr;
  std::unique_ptr<LabelDb> db;
  std::unique_ptr<StudyDesign> design;
  std::unique_ptr<StudyApi> api;
  std::string label_html, study_html, dashboard_html;
  // Public mode (o.public_url): its origin ("https://study.example.org") and host name.
  std::string public_origin, public_host;
  std::unique_ptr<RateLimiter> requests, starts;
  bool ParticipantRoute(const httplib::Request& req) const;
  std::string Client(const httplib::Request& req) const;

  void Routes();
  void Guards();       // token, errors, logging
  void PageRoutes();   // the pages and the run's videos
  void LabelRoutes();  // /api/label/*
  void StudyRoutes();  // /api/study/*
  json LabelState(const std::string& labeler);
};

WebServer::WebServer(ServerOptions o) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = std::move(o);
  if (m.o.port < 0 || m.o.port > 65535)
    throw InputError("--port: expected 0..65535, got " + std::to_string(m.o.port));
  m.need_token = true;  // loopback included: other pages in the browser reach loopback too
  if (m.o.token.empty()) m.o.token = RandomHex(16);
  const std::string web = std::string(STYLECOST_SOURCE_DIR) + "/assets/web/";
  const std::string common = ReadFile(web + "common.js");
  auto inline_common = [&](std::string html, const std::string& file) {
    const std::string marker = "/*STYLECOST_COMMON_JS*/";
    const size_t at = html.find(marker);
    if (at == std::string::npos) throw InputError(file + ": no " + marker + " marker");
    return html.replace(at, marker.size(), common);
  };
  if (!m.o.public_url.empty()) {
    // https://HOST[:PORT], no path: the proxy serves the pages at its root.
    const std::string& u = m.o.public_url;
    const size_t scheme = u.find("://");
    const std::string rest = scheme == std::string::npos ? "" : u.substr(scheme + 3);
    const bool ok = scheme != std::string::npos &&
                    (u.compare(0, scheme, "https") == 0 || u.compare(0, scheme, "http") == 0) &&
                    !rest.empty() && rest.find_first_of("/?#@ ") == std::string::npos;
    if (!ok)
      throw InputError(
          "--public-url: expected https://HOST[:PORT] (the proxy serves the pages at "
          "its root, no path), got '" +
          u + "'");
    m.public_origin = u;
    m.public_host =
        rest[0] == '[' ? rest.substr(1, rest.find(']') - 1) : rest.substr(0, rest.find(':'));
    m.requests = std::make_unique<RateLimiter>(m.o.rate_per_s, m.o.burst);
    m.starts = std::make_unique<RateLimiter>(m.o.starts_per_min / 60, m.o.starts_per_min);
  }
  m.label_html = inline_common(ReadFile(web + "label.html"), web + "label.html");
  m.dashboard_html = inline_common(ReadFile(web + "dashboard.html"), web + "dashboard.html");
  m.study_html = inline_common(ReadFile(web + "study.html"), web + "study.html");
  if (m.o.study) m.design = std::make_unique<StudyDesign>(LoadStudyDesign(m.o.run_dir));
  m.db = std::make_unique<LabelDb>(PeopleDbPath(m.o.run_dir));
  if (m.o.study) m.api = std::make_unique<StudyApi>(*m.design, m.o.online, m.db.get());
  m.Routes();
}

WebServer::~WebServer() = default;

std::string WebServer::ParticipantUrl(const std::string& page) const {
  if (impl_->public_origin.empty()) return Url(page);
  return impl_->public_origin + page;
}

bool WebServer::Impl::ParticipantRoute(const httplib::Request& req) const {
  const std::string& p = req.path;
  if (p == "/") return true;  // the bare address: a redirect to the participants' page
  if (o.study && (p == "/study" || p.rfind("/videos/stimuli/", 0) == 0 ||
                  (p.rfind("/api/study/", 0) == 0 && p != "/api/study/dashboard")))
    return true;
  return o.label && (p == "/label" || p.rfind("/api/label/", 0) == 0 ||
                     (p.rfind("/videos/", 0) == 0 && p.rfind("/videos/stimuli/", 0) != 0));
}

std::string WebServer::Impl::Client(const httplib::Request& req) const {
  // The proxy's X-Forwarded-For (its last entry: the address the proxy saw) when the peer is the
  // proxy on loopback; never a header a client could set directly.
  const std::string fwd = req.get_header_value("X-Forwarded-For");
  if (!fwd.empty() && IsLoopback(req.remote_addr)) {
    const size_t comma = fwd.rfind(',');
    std::string last = comma == std::string::npos ? fwd : fwd.substr(comma + 1);
    last.erase(0, last.find_first_not_of(' '));
    return last.substr(0, 64);
  }
  return req.remote_addr;
}

std::string WebServer::Url(const std::string& page) const {
  const std::string host = impl_->o.bind == "0.0.0.0" ? "127.0.0.1" : impl_->o.bind;
  std::string u = "http://" + host + ":" + std::to_string(impl_->port) + page;
  if (impl_->need_token)
    u += (page.find('?') == std::string::npos ? "?token=" : "&token=") + impl_->o.token;
  return u;
}

int WebServer::Bind() {
  Impl& m = *impl_;
  m.port = BindServer(m.svr, m.o.bind, m.o.port, &m.listen_fd);
  return m.port;
}

void WebServer::Serve() { impl_->svr.listen_after_bind(); }
void WebServer::Stop() { impl_->svr.stop(); }

json WebServer::Impl::LabelState(const std::string& labeler) {
  const LabelProgress p = db->Progress();
  json per = json::object();
  for (const auto& [s, v] : p.per_style) per[s] = {{"answered", v.first}, {"budget", v.second}};
  // A crowd labeler's quota (online.labels_per_person): the code once it is reached (after the
  // answer that reached it was committed), and no more queries.
  const int mine = db->AnsweredBy(labeler);
  const int quota = o.online.labels_per_person;
  std::string code = quota > 0 ? db->LabelerCode(labeler) : "";
  if (quota > 0 && code.empty() && mine >= quota)
    code = db->LabelerCode(
        labeler, o.online.completion_code.empty() ? RandomHex(4) : o.online.completion_code);
  const auto q = code.empty() ? db->Next(labeler, o.lease_s) : std::nullopt;
  json s = {{"query", q ? QueryJson(*q) : json(nullptr)},
            {"progress",
             {{"answered", p.answered},
              {"budget", p.budget},
              {"mine", mine},
              {"quota", quota > 0 ? json(quota) : json(nullptr)},
              {"per_style", per}}},
            {"can_undo", code.empty() && db->CanUndo(labeler)},
            {"preparing", p.preparing > 0},
            {"done", p.jobs > 0 && p.done == p.jobs},
            {"code", code.empty() ? json(nullptr) : json(code)},
            {"redirect", nullptr}};
  if (!code.empty() && !o.online.completion_url.empty())
    s["redirect"] = ExitUrl(o.online.completion_url, code, json::object());
  return s;
}

void WebServer::Impl::Routes() {
  Guards();
  PageRoutes();
  if (o.label) LabelRoutes();
  if (o.study) StudyRoutes();
}

void WebServer::Impl::Guards() {
  ConfigureServer(svr, &listen_fd, o.log_requests);
  svr.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    using R = httplib::Server::HandlerResponse;
    const bool participant = requests && ParticipantRoute(req);
    if (participant) {
      const double now =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
              .count();
      double wait = 0;
      const std::string who = Client(req);
      if (!requests->Allow(who, now, &wait) ||
          (req.path == "/api/study/start" && !starts->Allow(who, now, &wait))) {
        res.set_header("Retry-After", std::to_string(static_cast<int>(std::ceil(wait))));
        Error(res, 429, "too many requests: wait a moment and try again");
        return R::Handled;
      }
    }
    // The page's close beacon to /release may come as text/plain.
    const GuardRules g{o.bind, port, o.token, public_host, public_origin, "/api/label/release"};
    return RefuseRequest(req, res, g, !participant) ? R::Handled : R::Unhandled;
  });
}

void WebServer::Impl::PageRoutes() {
  svr.Get("/", [this](const httplib::Request&, httplib::Response& res) {
    res.status = 302;
    std::string to = o.study && !o.label ? "/study" : "/label";
    res.set_header("Location", to);
  });
  auto page = [](const std::string& html) {
    return [&html](const httplib::Request&, httplib::Response& res) {
      res.set_content(html, "text/html; charset=utf-8");
      res.set_header("Cache-Control", "no-store");
    };
  };
  if (o.label) svr.Get("/label", page(label_html));
  if (o.study) svr.Get("/study", page(study_html));
  if (o.study) svr.Get("/dashboard", page(dashboard_html));
  // Videos: only those the database or the study design names.
  svr.Get(R"(/videos/(.+))", [this](const httplib::Request& req, httplib::Response& res) {
    std::string rel = req.matches[1];
    if (design && rel.rfind("stimuli/", 0) == 0)
      rel = design->Resolve(rel);
    else if (!(o.label && db->IsQueryVideo(rel)))
      rel.clear();
    if (rel.empty())
      return Error(res, 404, "no video '" + std::string(req.matches[1]) + "' in this run");
    // Cached by the browser (and a proxy) for an hour; revalidated by size and time.
    struct stat st {};
    if (::stat((o.run_dir + "/" + rel).c_str(), &st) != 0)
      return Error(res, 404, "the video '" + rel + "' is missing from the run directory");
    char etag[64];
    std::snprintf(etag, sizeof etag, "\"%llx-%llx\"", static_cast<unsigned long long>(st.st_size),
                  static_cast<unsigned long long>(st.st_mtime));
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", "private, max-age=3600");
    if (req.get_header_value("If-None-Match") == etag) {
      res.status = 304;
      return;
    }
    std::ifstream in(o.run_dir + "/" + rel, std::ios::binary);
    if (!in) return Error(res, 404, "the video '" + rel + "' is missing from the run directory");
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    res.set_content(std::move(data), rel.size() > 5 && rel.substr(rel.size() - 5) == ".webm"
                                         ? "video/webm"
                                         : "video/mp4");
  });
}

void WebServer::Impl::LabelRoutes() {
  {
    svr.Get("/api/label/next", [this](const httplib::Request& req, httplib::Response& res) {
      const std::string who = req.get_param_value("labeler");
      if (!GoodName(who))
        return Error(res, 400, "labeler: expected a name of 1-64 letters, digits, spaces, _-.@");
      Reply(res, 200, LabelState(who));
    });
    svr.Post("/api/label/answer", [this](const httplib::Request& req, httplib::Response& res) {
      json b;
      if (!ParseBody(req, res, &b)) return;
      std::string who;
      if (!BodyLabeler(b, res, &who)) return;
      if (!b.contains("query") || !b["query"].is_string())
        return Error(res, 400, "query: expected a query id (text)");
      if (!b.contains("choice") || !b["choice"].is_string() ||
          !ChoiceFromString(b["choice"].get<std::string>()))
        return Error(res, 400, "choice: expected \"A\", \"B\" or \"tie\"");
      const std::string q = b["query"];
      std::string by;
      switch (db->Answer(q, who, b["choice"], &by, o.lease_s)) {
        case AnswerStatus::kOk:
          return Reply(res, 200, LabelState(who));
        case AnswerStatus::kHeldByOther:
          return Error(res, 409,
                       "query '" + q + "': not shown to " + who +
                           " (another labeler holds it, or its lease ended); ask "
                           "/api/label/next for a query");
        case AnswerStatus::kUnknownQuery:
          return Error(res, 404, "query '" + q + "': no such query in this run");
        case AnswerStatus::kAlreadyAnswered:
          return Error(res, 409, "query '" + q + "': already answered by " + by);
        case AnswerStatus::kConsumed:
          return Error(res, 409, "query '" + q + "': already used for learning");
      }
    });
    // The page gives its query back when it is closed (navigator.sendBeacon on pagehide).
    svr.Post("/api/label/release", [this](const httplib::Request& req, httplib::Response& res) {
      json b;
      if (!ParseBody(req, res, &b)) return;
      std::string who;
      if (!BodyLabeler(b, res, &who)) return;
      db->Release(who);
      Reply(res, 200, {{"released", true}});
    });
    svr.Post("/api/label/undo", [this](const httplib::Request& req, httplib::Response& res) {
      json b;
      if (!ParseBody(req, res, &b)) return;
      std::string who;
      if (!BodyLabeler(b, res, &who)) return;
      if (o.online.labels_per_person > 0 && !db->LabelerCode(who).empty())
        return Error(res, 409, who + " has finished (the completion code is issued): no undo");
      std::string q;
      switch (db->UndoLast(who, &q)) {
        case UndoStatus::kOk: {
          json s = LabelState(who);
          s["undone"] = q;
          return Reply(res, 200, s);
        }
        case UndoStatus::kNothing:
          return Error(res, 409, "nothing to undo: " + who + " has no answer");
        case UndoStatus::kConsumed:
          return Error(res, 409,
                       "query '" + q +
                           "': the answer was already used for learning and cannot "
                           "be undone");
      }
    });
  }
}

void WebServer::Impl::StudyRoutes() {
  auto send = [](httplib::Response& res, const ApiReply& r) { Reply(res, r.status, r.body); };
  svr.Get("/api/study/config", [this, send](const httplib::Request& req, httplib::Response& res) {
    send(res, api->Config(req.get_param_value("s") == "2" ? 2 : 1));
  });
  svr.Post("/api/study/start", [this, send](const httplib::Request& req, httplib::Response& res) {
    json b;
    if (ParseBody(req, res, &b)) send(res, api->Start(b));
  });
  svr.Get("/api/study/state", [this, send](const httplib::Request& req, httplib::Response& res) {
    send(res, api->State(req.get_param_value("participant")));
  });
  svr.Post("/api/study/comprehension",
           [this, send](const httplib::Request& req, httplib::Response& res) {
             json b;
             if (ParseBody(req, res, &b)) send(res, api->Comprehension(b));
           });
  svr.Post("/api/study/answer", [this, send](const httplib::Request& req, httplib::Response& res) {
    json b;
    if (ParseBody(req, res, &b)) send(res, api->Answer(b));
  });
  svr.Get("/api/study/dashboard", [this, send](const httplib::Request&, httplib::Response& res) {
    send(res, api->Dashboard());
  });
}

}  // namespace stylecost
