// The labeling page's server in its own process, forked before the learning jobs, with its own
// database connection. Stopped (SIGTERM) by Stop() or the destructor.
#pragma once

#include <sys/types.h>

#include <string>

#include "learn/people/label_server.h"

namespace stylecost {

class ServerProcess {
 public:
  ServerProcess() = default;
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ~ServerProcess() { Stop(); }
  // Binds and serves the labeling page of run_dir; returns its URL. Throws InputError with the
  // server's reason when it cannot bind.
  std::string Start(ServerOptions o, const std::string& run_dir);
  void Stop();
  pid_t pid() const { return pid_; }
  void Forget() { pid_ = -1; }  // the process already ended (the job pool reaped it)

 private:
  pid_t pid_ = -1;
};

}  // namespace stylecost
