// The studio's web server (cpp-httplib; learn/people/http_util.h's guard: the access token on
// every request, loopback included, the Host and Origin checked). Routes:
//   GET /, /studio                       the page (assets/web/studio.html)
//   GET /vendor/three/...                three.js, vendored from npm at build time (three files)
//   GET /api/studio/setup, /scene, POST /api/studio/plan, /export: tools/studio/studio.h
#pragma once

#include <memory>
#include <string>

#include "tools/studio/studio.h"

namespace stylecost {

struct StudioServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8090;    // 0: any free port
  std::string token;  // generated when empty
  bool log_requests = false;
};

class StudioServer {
 public:
  // Throws InputError for a bad option, or when three.js was not vendored (the build needs npm).
  StudioServer(Studio* studio, StudioServerOptions o);
  ~StudioServer();
  int Bind();    // returns the port; InputError naming the address when it cannot listen
  void Serve();  // blocks until Stop()
  void Stop();
  std::string Url() const;  // the page's, with the token

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Where the build vendored three.js (its package directory), and whether it is there.
std::string StudioVendorDir();

}  // namespace stylecost
