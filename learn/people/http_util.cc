#include "learn/people/http_util.h"

#include <sys/socket.h>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/people/elastic_pool.h"

namespace stylecost {
using nlohmann::json;

namespace {
// Open connections served at once (each has a thread); under the 1,024 file descriptors a
// process may have by default.
constexpr size_t kMaxConnections = 500;

// The value of cookie `name` in a Cookie header, or "".
std::string CookieValue(const std::string& header, const std::string& name) {
  size_t pos = 0;
  while (pos < header.size()) {
    const size_t end = std::min(header.find(';', pos), header.size());
    std::string kv = header.substr(pos, end - pos);
    const size_t b = kv.find_first_not_of(' ');
    kv = b == std::string::npos ? "" : kv.substr(b);
    if (kv.rfind(name + "=", 0) == 0) return kv.substr(name.size() + 1);
    pos = end + 1;
  }
  return "";
}
}  // namespace

void Reply(httplib::Response& res, int status, const json& j, bool compress) {
  res.status = status;
  // Invalid UTF-8 from the request (a Host header quoted in an error) is replaced, not a 500.
  res.set_content(j.dump(-1, ' ', false, json::error_handler_t::replace),
                  compress ? "application/json" : "application/json; charset=utf-8");
  res.set_header("Cache-Control", "no-store");
}

void Error(httplib::Response& res, int status, const std::string& msg) {
  Reply(res, status, {{"error", msg}});
}

bool ParseBody(const httplib::Request& req, httplib::Response& res, json* out) {
  std::optional<json> parsed = TryParseJson(req.body, nullptr);
  if (parsed) *out = std::move(*parsed);
  if (!parsed || !out->is_object()) {
    Error(res, 400, "malformed request body: expected a JSON object");
    return false;
  }
  return true;
}

bool IsLoopback(const std::string& b) {
  return b == "127.0.0.1" || b == "localhost" || b == "::1" || b.rfind("127.", 0) == 0;
}

std::string HostName(const std::string& host) {
  if (!host.empty() && host[0] == '[') {
    const size_t close = host.find(']');
    return close == std::string::npos ? host : host.substr(1, close - 1);
  }
  return host.substr(0, host.find(':'));
}

bool HostAllowed(const std::string& host_header, const std::string& bind,
                 const std::string& public_host) {
  const std::string host = HostName(host_header);
  return bind == "0.0.0.0" || bind == "::" || host == bind ||
         (IsLoopback(bind) && (host == "localhost" || host == "127.0.0.1" || host == "::1")) ||
         (!public_host.empty() && host == public_host);
}

std::string TokenCookie(int port) { return "stylecost_token_" + std::to_string(port); }

std::string GivenToken(const httplib::Request& req, int port) {
  if (req.has_param("token")) return req.get_param_value("token");
  if (req.has_header("X-Stylecost-Token")) return req.get_header_value("X-Stylecost-Token");
  return CookieValue(req.get_header_value("Cookie"), TokenCookie(port));
}

bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

void ConfigureServer(httplib::Server& svr, int* listen_fd, bool log_requests) {
  svr.set_payload_max_length(1 << 20);
  // Slow clients must not starve the server: a thread per open connection up to 500 (a
  // half-sent request holds one; ElasticPool), no Nagle delay on keep-alive responses, a deep
  // backlog (the servers' Bind()).
  svr.new_task_queue = [] { return new ElasticPool(16, kMaxConnections); };
  svr.set_tcp_nodelay(true);
  svr.set_socket_options([listen_fd](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    *listen_fd = sock;
  });
  svr.set_read_timeout(2, 0);  // a client that sends nothing for 2 s is dropped
  svr.set_write_timeout(5, 0);
  svr.set_keep_alive_timeout(2);
  svr.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "internal error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        Error(res, 500, what);
      });
  if (log_requests)
    svr.set_logger([](const httplib::Request& req, const httplib::Response& res) {
      std::fprintf(stderr, "%s %s %d\n", req.method.c_str(), req.path.c_str(), res.status);
    });
}

int BindServer(httplib::Server& svr, const std::string& bind, int port, const int* listen_fd) {
  if (port == 0) {
    port = svr.bind_to_any_port(bind);
    if (port < 0) throw InputError("--bind " + bind + ": cannot listen on this address");
  } else if (!svr.bind_to_port(bind, port)) {
    throw InputError("--bind " + bind + " --port " + std::to_string(port) +
                     ": cannot listen (address in use or not on this machine)");
  }
  if (*listen_fd >= 0) ::listen(*listen_fd, 128);  // Linux: a second listen() sets the backlog
  return port;
}

bool RefuseRequest(const httplib::Request& req, httplib::Response& res, const GuardRules& g,
                   bool need_token) {
  // DNS rebinding: a foreign name resolving to this address.
  if (!HostAllowed(req.get_header_value("Host"), g.bind, g.public_host)) {
    Error(res, 403,
          "Host '" + HostName(req.get_header_value("Host")).substr(0, 80) +
              "' is not this server's address (" + g.bind + "); open the URL it printed");
    return true;
  }
  if (need_token && !SameToken(GivenToken(req, g.port), g.token)) {
    Error(res, 401,
          "missing or wrong access token: open the URL the server printed (with ?token=...)");
    return true;
  }
  if (req.method == "POST") {
    const std::string origin = req.get_header_value("Origin");
    if (!origin.empty() && origin != "http://" + req.get_header_value("Host") &&
        (g.public_origin.empty() || origin != g.public_origin)) {
      Error(res, 403, "Origin '" + origin.substr(0, 80) + "' is not this server");
      return true;
    }
    if (req.get_header_value("Content-Type").rfind("application/json", 0) != 0 &&
        (g.json_exempt_path.empty() || req.path != g.json_exempt_path)) {
      Error(res, 415, "Content-Type: expected application/json");
      return true;
    }
  }
  // A page opened with the token keeps it in a cookie: links without it work afterwards.
  if (need_token && req.has_param("token") && req.method == "GET")
    res.set_header("Set-Cookie",
                   TokenCookie(g.port) + "=" + g.token + "; Path=/; HttpOnly; SameSite=Strict");
  return false;
}

}  // namespace stylecost
