// libFuzzer harnesses, one per input format (tools/fuzz/README.md). Built by tools/fuzz/fuzz.sh
// with clang and -fsanitize=fuzzer,address; STYLECOST_FUZZ_TARGET selects the format:
//   1 task YAML, 2 experiment YAML, 3 trajectory JSON, 4 cost JSON, 5 MJCF scene, 6 label log,
//   7 HTTP request to the labeling server, 8 sweep YAML, 9 study requests (JSON lines, each
//   {"op": start | state | comprehension | answer | config | dashboard, "body": {...}}, applied in
//   order to the study API of a small design with every online check configured).
// The input is written to a file (the loaders take paths, as the program does) and loaded. What
// counts as a defect (abort, so that libFuzzer keeps the input):
//   - any exception other than InputError: the program would exit 3 ("internal error") on
//     input that is just bad;
//   - an InputError whose message does not name the file, or quotes more than ~1 KB of it;
//   - for HTTP: a 5xx response, or no response within 5 s;
//   - for the study API: any exception, a 5xx status, or a reply without "error" on a 4xx;
//   - crashes, leaks and hangs are libFuzzer's and AddressSanitizer's own findings.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "core/error.h"
#include "core/trajectory_io.h"
#include "learn/people/label_server.h"
#include "learn/people/study_api.h"
#include "learn/runner/experiment_config.h"
#include "learn/runner/sweep.h"
#include "learn/style_cost.h"
#include "learn/trainer.h"
#include "sim/mujoco_model.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"

#ifndef STYLECOST_FUZZ_TARGET
#error "define STYLECOST_FUZZ_TARGET (1-8)"
#endif

namespace fs = std::filesystem;
using namespace stylecost;

namespace {

// A directory of this process's own, removed at exit.
const std::string& Dir() {
  static const std::string* d = [] {
    auto* t = new std::string(
        (fs::temp_directory_path() / ("stylecost_fuzz_" + std::to_string(getpid()))).string());
    fs::create_directories(*t);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(Dir(), ec);
    });
    return t;
  }();
  return *d;
}

[[maybe_unused]] std::string WriteInput(const char* name, const uint8_t* data, size_t size) {
  const std::string path = Dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

[[noreturn]] void Defect(const char* what, const std::string& message) {
  std::fprintf(stderr, "stylecost fuzz defect: %s: %.400s\n", what, message.c_str());
  std::abort();
}

// With STYLECOST_FUZZ_MESSAGES=FILE, every input error's message is appended to FILE (one
// line each; the audit of what the messages name, tools/fuzz/README.md).
[[maybe_unused]] void Record(const std::string& m) {
  static FILE* f = [] {
    const char* p = std::getenv("STYLECOST_FUZZ_MESSAGES");
    return p ? std::fopen(p, "a") : nullptr;
  }();
  if (!f) return;
  std::string line = m.substr(0, 400);
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::fprintf(f, "%s\n", line.c_str());
  std::fflush(f);
}

// Loads; an InputError must name the file (its base name) and stay short.
template <class F>
void Check(const std::string& path, F&& load) {
  try {
    load();
  } catch (const InputError& e) {
    const std::string m = e.what();
    Record(m);
    if (m.find(fs::path(path).filename().string()) == std::string::npos)
      Defect("an input error that names no file", m);
    if (m.size() > 1500) Defect("an input error that quotes too much of the input", m);
  } catch (const std::exception& e) {
    Defect("exit 3 (internal error) on bad input", e.what());
  }
}

#if STYLECOST_FUZZ_TARGET == 4
std::shared_ptr<const RobotModel> Robot() {
  static const auto robot = [] {
    const Task t = LoadTask(ResolveTaskPath("carry"));
    return std::make_shared<const RobotModel>(LoadScene(t.scene_path)->world().robot);
  }();
  return robot;
}
#endif

#if STYLECOST_FUZZ_TARGET == 7
// One labeling server for the whole run, on a free loopback port, token "fuzztoken". Inputs
// are raw requests; "@PORT@" in them becomes the port (so a seed's Host header is right).
struct Server {
  std::unique_ptr<WebServer> web;
  std::thread thread;
  int port = 0;
};
Server& TheServer() {
  static Server* s = [] {
    auto* srv = new Server;
    ServerOptions o;
    o.port = 0;
    o.token = "fuzztoken";
    o.run_dir = Dir() + "/run";
    fs::create_directories(o.run_dir);
    srv->web = std::make_unique<WebServer>(o);
    srv->port = srv->web->Bind();
    srv->thread = std::thread([srv] { srv->web->Serve(); });
    return srv;
  }();
  return *s;
}

void SendRequest(const uint8_t* data, size_t size) {
  Server& s = TheServer();
  std::string req(reinterpret_cast<const char*>(data), size);
  for (size_t at; (at = req.find("@PORT@")) != std::string::npos;)
    req.replace(at, 6, std::to_string(s.port));
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return;
  timeval tv{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  // Thousands of connections a second leave the server's side in TIME_WAIT; rotating the
  // client's source address over 127.0.0.0/8 keeps the loopback 4-tuples from running out
  // (else a connection stalls once the ephemeral ports wrap, ~10 s into a run).
  static uint32_t next_source = 0;
  sockaddr_in src{};
  src.sin_family = AF_INET;
  src.sin_addr.s_addr = htonl(0x7f000001u + (next_source++ % 250) * 256);
  const int one = 1;  // the port is picked at connect(), for the whole 4-tuple
  setsockopt(fd, IPPROTO_IP, IP_BIND_ADDRESS_NO_PORT, &one, sizeof one);
  bind(fd, reinterpret_cast<sockaddr*>(&src), sizeof src);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(s.port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int rc = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  if (rc != 0 && errno == EINTR) {  // libFuzzer's timers: the connection goes on; wait for it
    pollfd p{fd, POLLOUT, 0};
    while (poll(&p, 1, 5000) < 0 && errno == EINTR) {
    }
    int err = 0;
    socklen_t len = sizeof err;
    getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    rc = err ? -1 : 0;
    errno = err;
  }
  if (rc != 0) {
    const std::string why = std::strerror(errno);
    close(fd);
    Defect("the labeling server stopped accepting connections", why);
  }
  for (size_t sent = 0; sent < req.size();) {
    const ssize_t n = send(fd, req.data() + sent, req.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the server may close early on a bad request
    sent += static_cast<size_t>(n);
  }
  shutdown(fd, SHUT_WR);
  std::string resp;
  char buf[4096];
  for (;;) {
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      close(fd);
      Defect("no response from the labeling server within 5 s", req.substr(0, 200));
    }
    if (n < 0) break;  // reset: the server closed with part of a bad request unread
    if (n == 0) break;
    resp.append(buf, static_cast<size_t>(n));
  }
  close(fd);
  if (resp.compare(0, 10, "HTTP/1.1 5") == 0) Defect("a 5xx response", resp.substr(0, 300));
}
#endif

#if STYLECOST_FUZZ_TARGET == 9
// A small design (2 tasks x 2 instances, 2 styles, featurized and neural) and a study API with
// every online check, on one database for the whole run.
StudyApi& TheStudy() {
  static StudyApi* api = [] {
    static StudyDesign d;
    d.seed = 3;
    d.clip_seconds = 0;  // no viewing time to wait for
    d.styles = {"happy", "sad"};
    d.learned_costs = {"featurized", "neural"};
    d.tasks = {"carry", "place"};
    for (const std::string t : {"carry", "place"})
      for (const std::string i : {"i1", "i2"}) {
        d.motions.push_back({t, i, "", "ssd", "v/" + t + i + "ssd.mp4"});
        for (const auto& s : d.styles)
          for (const auto& c : d.learned_costs)
            d.motions.push_back({t, i, s, c, "v/" + t + i + s + c + ".mp4"});
      }
    for (const auto& m : d.motions) d.videos.insert(m.video);
    OnlineStudyConfig c;
    c.platform = "prolific";
    c.completion_code = "C";
    c.screenout_code = "S";
    c.comprehension = {{"q", {"a", "b"}, 1}};
    c.catch_trials = {CatchTrial{"identical", "", "ssd", 2},
                      CatchTrial{"instructed", "sad", "neural", 1}};
    c.repeats = 1;
    ApplyPlatformPreset(&c, false);
    fs::create_directories(Dir() + "/study");
    static LabelDb db(Dir() + "/study/people.sqlite");
    return new StudyApi(d, c, &db);
  }();
  return *api;
}

void StudyRequests(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  static std::string last;  // see "@P@" below
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, end - start);
    start = end + 1;
    // "@P@" is the participant the last start made (ids are random: the fuzzer cannot know them).
    for (size_t at; !last.empty() && (at = line.find("@P@")) != std::string::npos;)
      line.replace(at, 3, last);
    const nlohmann::json r = nlohmann::json::parse(line, nullptr, false);
    if (r.is_discarded() || !r.is_object()) continue;
    // Not r.value(): it throws on an "op" of another type, and the harness must not.
    const std::string op =
        r.contains("op") && r["op"].is_string() ? r["op"].get<std::string>() : "";
    const nlohmann::json body = r.contains("body") ? r["body"] : nlohmann::json::object();
    ApiReply a;
    try {
      StudyApi& api = TheStudy();
      if (op == "start")
        a = api.Start(body);
      else if (op == "comprehension")
        a = api.Comprehension(body);
      else if (op == "answer")
        a = api.Answer(body);
      else if (op == "config")
        a = api.Config(body.is_object() && body.contains("s") && body["s"] == 2 ? 2 : 1);
      else if (op == "dashboard")
        a = api.Dashboard();
      else if (op == "state")
        a = api.State(body.contains("participant") && body["participant"].is_string()
                          ? body["participant"].get<std::string>()
                          : "");
      else
        continue;
    } catch (const std::exception& e) {
      Defect("the study API threw", std::string(e.what()) + " on " + line.substr(0, 200));
    }
    if (a.status >= 500) Defect("a 5xx from the study API", line.substr(0, 200));
    if (a.status == 200 && a.body.contains("participant") && a.body["participant"].is_string())
      last = a.body["participant"].get<std::string>();
    if (a.status >= 400 && !(a.body.contains("error") && a.body["error"].is_string()))
      Defect("a 4xx from the study API without an error message", line.substr(0, 200));
  }
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 20)) return -1;  // the loaders' own size limits are tested elsewhere
#if STYLECOST_FUZZ_TARGET == 1
  const std::string p = WriteInput("input_task.yaml", data, size);
  Check(p, [&] { LoadTask(p); });
#elif STYLECOST_FUZZ_TARGET == 2
  const std::string p = WriteInput("input_experiment.yaml", data, size);
  Check(p, [&] { LoadExperiment(p); });
#elif STYLECOST_FUZZ_TARGET == 3
  const std::string p = WriteInput("input_trajectory.json", data, size);
  Check(p, [&] { ReadTrajectoryFile(p); });
#elif STYLECOST_FUZZ_TARGET == 4
  const auto robot = Robot();
  const std::string p = WriteInput("input_cost.json", data, size);
  Check(p, [&] { LoadStyleCost(p, robot); });
#elif STYLECOST_FUZZ_TARGET == 5
  // In a copy of assets/, as assets/scenes/fuzz/, so that a scene's includes resolve.
  static const std::string dir = [] {
    fs::copy(STYLECOST_ASSETS_DIR, Dir() + "/assets",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    fs::create_directories(Dir() + "/assets/scenes/fuzz");
    return Dir() + "/assets/scenes/fuzz";
  }();
  const std::string p = dir + "/input_scene.xml";
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  Check(p, [&] { LoadScene(p); });
#elif STYLECOST_FUZZ_TARGET == 6
  const std::string p = WriteInput("input_labels.jsonl", data, size);
  Check(p, [&] { ReadLabelLog(p); });
#elif STYLECOST_FUZZ_TARGET == 7
  SendRequest(data, size);
#elif STYLECOST_FUZZ_TARGET == 8
  const std::string p = WriteInput("input_sweep.yaml", data, size);
  Check(p, [&] { LoadSweep(p); });
#elif STYLECOST_FUZZ_TARGET == 9
  StudyRequests(data, size);
#endif
  return 0;
}
