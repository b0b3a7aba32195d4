#include "tools/studio/studio_server.h"

#include "core/error.h"
#include "core/file_util.h"
#include "learn/people/study_api.h"
// Last: cpp-httplib (see there).
#include "learn/people/http_util.h"

namespace stylecost {
using nlohmann::json;

std::string StudioVendorDir() { return STYLECOST_STUDIO_VENDOR_DIR; }

struct StudioServer::Impl {
  Studio* studio = nullptr;
  StudioServerOptions o;
  httplib::Server svr;
  int port = 0, listen_fd = -1;
  std::string html;
  std::map<std::string, std::string> vendor;  // served path -> file content
};

StudioServer::StudioServer(Studio* studio, StudioServerOptions o)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.studio = studio;
  m.o = std::move(o);
  if (m.o.port < 0 || m.o.port > 65535)
    throw InputError("--port: expected 0..65535, got " + std::to_string(m.o.port));
  if (m.o.token.empty()) m.o.token = RandomHex(16);
  const std::string web = std::string(STYLECOST_SOURCE_DIR) + "/assets/web/";
  m.html = ReadFile(web + "studio.html");
  const std::string marker = "/*STYLECOST_COMMON_JS*/";
  if (const size_t at = m.html.find(marker); at != std::string::npos)
    m.html.replace(at, marker.size(), ReadFile(web + "common.js"));
  // three.js: the module, its core and the orbit controls, read now (a missing file is an error
  // at start, not a blank view).
  for (const char* rel :
       {"build/three.module.js", "build/three.core.js", "examples/jsm/controls/OrbitControls.js"}) {
    const std::string file = StudioVendorDir() + "/" + rel;
    if (!PathExists(file))
      throw InputError(file +
                       ": three.js is not vendored (the build fetches it with npm from "
                       "tools/studio/package-lock.json; run tools/scripts/bootstrap.sh, which "
                       "installs npm, then build again)");
    m.vendor[std::string("/vendor/three/") + rel] = ReadFile(file);
  }
  ConfigureServer(m.svr, &m.listen_fd, m.o.log_requests);
  m.svr.set_pre_routing_handler([&m](const httplib::Request& req, httplib::Response& res) {
    const GuardRules g{m.o.bind, m.port, m.o.token, "", "", ""};
    return RefuseRequest(req, res, g) ? httplib::Server::HandlerResponse::Handled
                                      : httplib::Server::HandlerResponse::Unhandled;
  });
  m.svr.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.status = 302;
    res.set_header("Location", "/studio");
  });
  m.svr.Get("/studio", [&m](const httplib::Request&, httplib::Response& res) {
    res.set_content(m.html, "text/html; charset=utf-8");  // 15 KB: brotli is quick
    res.set_header("Cache-Control", "no-store");
  });
  m.svr.Get(R"(/vendor/three/.+)", [&m](const httplib::Request& req, httplib::Response& res) {
    const auto it = m.vendor.find(req.path);
    if (it == m.vendor.end()) return Error(res, 404, "no file '" + req.path.substr(0, 80) + "'");
    // Not text/*: cpp-httplib would brotli-compress 2 MB at every load (http_util.h).
    res.set_content(it->second, "application/javascript; charset=utf-8");
    res.set_header("Cache-Control", "private, max-age=3600");
  });
  // Uncompressed: on loopback, compressing costs more than it saves (http_util.h).
  auto send = [](httplib::Response& res, const StudioReply& r) {
    Reply(res, r.status, r.body, false);
  };
  m.svr.Get("/api/studio/setup", [&m](const httplib::Request&, httplib::Response& res) {
    Reply(res, 200, m.studio->Setup(), false);
  });
  m.svr.Get("/api/studio/scene", [&m, send](const httplib::Request& req, httplib::Response& res) {
    send(res, m.studio->Scene(req.get_param_value("task")));
  });
  m.svr.Post("/api/studio/plan", [&m, send](const httplib::Request& req, httplib::Response& res) {
    json b;
    if (ParseBody(req, res, &b)) send(res, m.studio->Plan(b));
  });
  m.svr.Post("/api/studio/export", [&m, send](const httplib::Request& req, httplib::Response& res) {
    json b;
    if (ParseBody(req, res, &b)) send(res, m.studio->Export(b));
  });
}

StudioServer::~StudioServer() = default;

int StudioServer::Bind() {
  Impl& m = *impl_;
  m.port = BindServer(m.svr, m.o.bind, m.o.port, &m.listen_fd);
  return m.port;
}

void StudioServer::Serve() { impl_->svr.listen_after_bind(); }
void StudioServer::Stop() { impl_->svr.stop(); }

std::string StudioServer::Url() const {
  const std::string host = impl_->o.bind == "0.0.0.0" ? "127.0.0.1" : impl_->o.bind;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/studio?token=" + impl_->o.token;
}

}  // namespace stylecost
