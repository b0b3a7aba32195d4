// What stylecost's local web servers share (cpp-httplib): the labeling and study server
// (learn/people/label_server.h) and the style studio (tools/studio/studio_server.h). As
// Jupyter does, every request of a local server needs its access token (?token=..., the
// X-Stylecost-Token header, or the HttpOnly SameSite=Strict cookie a visit with the token
// sets), its Host must name the server (against DNS rebinding), and a POST must come from its
// origin and carry JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

// Last: it pulls in <resolv.h>, whose _res macro breaks Eigen's headers included after it.
// Debian's cpp-httplib is a compiled library: its CPPHTTPLIB_* sizes (8 threads, a backlog of
// 5) are fixed there, so ConfigureServer() and the servers' Bind() set them at run time.
#include <httplib.h>
#undef _res

namespace stylecost {

// A no-store JSON reply. cpp-httplib compresses a body whose type is exactly "application/json"
// or text/* when the client accepts it, brotli first at its slowest quality (+60 ms on the
// studio's 70 KB plan reply in Chromium); compress = false gives the type with a charset, which
// it leaves alone (what a loopback server wants).
void Reply(httplib::Response& res, int status, const nlohmann::json& j, bool compress = true);
void Error(httplib::Response& res, int status, const std::string& msg);  // {"error": msg}
// Parses a JSON object body; on failure replies 400 and returns false.
bool ParseBody(const httplib::Request& req, httplib::Response& res, nlohmann::json* out);

bool IsLoopback(const std::string& bind);
// The host part of a Host header ("127.0.0.1:8080" -> "127.0.0.1", "[::1]:80" -> "::1").
std::string HostName(const std::string& host);
// Whether a Host header's name is this server's: its bind address, localhost names on a
// loopback bind, any on a wildcard bind, or the public host (empty: none).
bool HostAllowed(const std::string& host, const std::string& bind,
                 const std::string& public_host = "");
// The token a request gives: ?token=, then X-Stylecost-Token, then the server's cookie.
std::string GivenToken(const httplib::Request& req, int port);
std::string TokenCookie(int port);                           // its name
bool SameToken(const std::string& a, const std::string& b);  // constant time

// Worker pool (a thread per connection up to 500), TCP_NODELAY, SO_REUSEADDR, read/write and
// keep-alive timeouts, a 1 MiB body limit, exceptions as 500 {"error"}, and optional request
// logging. *listen_fd receives the listening socket (a second listen() raises its backlog).
void ConfigureServer(httplib::Server& svr, int* listen_fd, bool log_requests);

// Binds svr (after ConfigureServer) to bind:port (port 0: any free one) and raises the listen
// backlog to 128; returns the port. InputError naming the address when it cannot listen.
int BindServer(httplib::Server& svr, const std::string& bind, int port, const int* listen_fd);

// The guard of a server that serves only the person holding the token on this machine or
// network: Host, token (when need_token), Origin and JSON checks (above); sets the cookie on a
// GET with the token. Returns true when the request was refused (the reply is written).
struct GuardRules {
  std::string bind;
  int port = 0;
  std::string token;
  std::string public_host, public_origin;  // behind a proxy: also accepted (empty: none)
  std::string json_exempt_path;            // a POST route that may send another type
};
bool RefuseRequest(const httplib::Request& req, httplib::Response& res, const GuardRules& g,
                   bool need_token = true);

}  // namespace stylecost
