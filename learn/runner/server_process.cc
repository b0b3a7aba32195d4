#include "learn/runner/server_process.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "core/error.h"
#include "core/process.h"

namespace stylecost {

// The child reports its URL (or why it could not bind) through a pipe: "OK url" or "ERR why".
std::string ServerProcess::Start(ServerOptions so, const std::string& run_dir) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  ChildOptions co;
  co.close = {fds[0]};
  const pid_t pid = ForkChild(
      [&] {
        std::string msg;
        try {
          so.run_dir = run_dir;
          so.label = true;
          WebServer ws(so);
          ws.Bind();
          msg = "OK " + ws.Url("/label") + "\n";
          if (::write(fds[1], msg.data(), msg.size()) < 0) return 1;
          close(fds[1]);
          ws.Serve();
          return 0;
        } catch (const std::exception& e) {
          msg = std::string("ERR ") + e.what() + "\n";
          if (::write(fds[1], msg.data(), msg.size()) < 0) return 1;
          return 2;
        }
      },
      co);
  close(fds[1]);
  std::string line;
  char buf[512];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) {
    line.append(buf, n);
    if (line.find('\n') != std::string::npos) break;
  }
  close(fds[0]);
  while (!line.empty() && line.back() == '\n') line.pop_back();
  pid_ = pid;
  if (line.rfind("OK ", 0) != 0) {
    Stop();
    throw InputError(line.rfind("ERR ", 0) == 0 ? line.substr(4)
                                                : "the labeling server did not start");
  }
  return line.substr(3);
}

void ServerProcess::Stop() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  int st;
  waitpid(pid_, &st, 0);
  pid_ = -1;
}

}  // namespace stylecost
