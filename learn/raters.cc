#include "learn/raters.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/process.h"
#include "learn/styles.h"

namespace stylecost {

std::string StyleQuestion(const std::string& style) {
  return "Which robot looks more " + style + "?";
}

MotionTraits Traits(const TrackedMotion& m) {
  MotionTraits tr;
  // Samples within the trajectory's duration (not the hold afterwards).
  int n = 0;
  while (n < m.num_steps() && m.time[n] <= m.duration + 1e-9) ++n;
  if (n < 3) return tr;
  const Eigen::Vector3d p0 = m.ee[0].position, p1 = m.ee[n - 1].position;
  std::vector<double> speed(n);
  double lift = 0, up = 0;
  for (int k = 0; k < n; ++k) {
    const double s = m.time[k] / m.duration;
    lift += m.ee[k].position.z() - (p0.z() + s * (p1.z() - p0.z()));
    up += m.ee[k].direction.z();
    speed[k] = m.ee[k].velocity.norm();
  }
  tr.lift = lift / n;
  tr.pointing_up = up / n;
  tr.peak_speed = *std::max_element(speed.begin(), speed.end());
  const double peak = std::max(tr.peak_speed, 1e-9);
  int mid = 0, slow = 0;
  for (int k = 0; k < n; ++k) {
    const double s = m.time[k] / m.duration;
    if (s < 0.1 || s > 0.9) continue;
    ++mid;
    slow += speed[k] < 0.15 * peak;
  }
  tr.pause_fraction = mid ? slow / static_cast<double>(mid) : 0;
  // Peaks (hysteresis against ripples): a peak ends when the speed falls below half its
  // maximum; the next one starts when the speed rises above 30% of the overall peak and
  // above twice the lowest speed since the last one ended.
  bool in_peak = false;
  double run_max = 0, run_min = 0;
  for (int k = 0; k < n; ++k) {
    if (!in_peak) {
      run_min = std::min(run_min, speed[k]);
      if (speed[k] > 0.3 * peak && speed[k] > 2 * run_min) {
        in_peak = true;
        run_max = speed[k];
        ++tr.speed_peaks;
      }
    } else {
      run_max = std::max(run_max, speed[k]);
      if (speed[k] < 0.5 * run_max) {
        in_peak = false;
        run_min = speed[k];
      }
    }
  }
  // Jerk: third differences of position at the control rate, smoothed over 10 ms windows.
  const int w = std::max(1, static_cast<int>(std::lround(0.01 / m.report.dt)));
  double j2 = 0;
  int nj = 0;
  for (int k = 0; k + 3 * w < n; k += w) {
    const double h = m.time[k + w] - m.time[k];
    const Eigen::Vector3d j = (m.ee[k + 3 * w].position - 3 * m.ee[k + 2 * w].position +
                               3 * m.ee[k + w].position - m.ee[k].position) /
                              (h * h * h);
    j2 += j.squaredNorm();
    ++nj;
  }
  tr.jerk = nj ? std::sqrt(j2 / nj) : 0;
  return tr;
}

double TraitWeights::Intensity(const MotionTraits& t) const {
  return lift * t.lift + pointing_up * t.pointing_up + peak_speed * t.peak_speed +
         pause_fraction * t.pause_fraction + speed_peaks * t.speed_peaks + jerk * t.jerk;
}

const std::vector<std::string>& TraitWeights::Names() {
  static const std::vector<std::string> names{"lift",           "pointing_up", "peak_speed",
                                              "pause_fraction", "speed_peaks", "jerk"};
  return names;
}

double& TraitWeights::operator[](size_t i) {
  double* f[] = {&lift, &pointing_up, &peak_speed, &pause_fraction, &speed_peaks, &jerk};
  return *f[i];
}

double TraitWeights::operator[](size_t i) const { return const_cast<TraitWeights&>(*this)[i]; }

bool HasBuiltinRater(const std::string& style) { return FindBuiltinStyle(style) != nullptr; }

TraitWeights BuiltinTraitWeights(const std::string& style) {
  if (const BuiltinStyle* s = FindBuiltinStyle(style)) return s->traits;
  std::string list;
  for (const auto& n : BuiltinStyleNames()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("simulated rater: no definition for style '" + style +
                   "' (simulated raters know " + list +
                   "; give trait weights or use an external rater)");
}

double StyleScore(const std::string& style, const MotionTraits& t) {
  return -BuiltinTraitWeights(style).Intensity(t);
}

SimulatedRater::SimulatedRater(std::string style, double beta, double lapse, uint64_t seed,
                               double tie_band)
    : SimulatedRater(style, BuiltinTraitWeights(style), beta, lapse, seed, tie_band) {}

SimulatedRater::SimulatedRater(std::string style, const TraitWeights& w, double beta, double lapse,
                               uint64_t seed, double tie_band)
    : style_(std::move(style)),
      weights_(w),
      beta_(beta),
      lapse_(lapse),
      tie_band_(tie_band),
      seed_(seed) {
  if (!(beta_ >= 0) || !(lapse_ >= 0 && lapse_ <= 1) || !(tie_band_ >= 0))
    throw InputError("simulated rater: beta >= 0, lapse in [0, 1], tie band >= 0");
}

std::string SimulatedRater::Describe() const {
  return "simulated " + style_ + " rater (beta " + std::to_string(beta_) + ", lapse " +
         std::to_string(lapse_) + ")";
}

double SimulatedRater::ProbabilityA(const TrackedMotion& a, const TrackedMotion& b) const {
  return ProbabilityA(-weights_.Intensity(Traits(a)), -weights_.Intensity(Traits(b)));
}

double SimulatedRater::ProbabilityA(double sa, double sb) const {
  return (1 - lapse_) / (1 + std::exp(-beta_ * (sb - sa))) + lapse_ / 2;
}

Choice SimulatedRater::Answer(const RaterQuery& q) {
  const double sa = -weights_.Intensity(Traits(*q.a)), sb = -weights_.Intensity(Traits(*q.b));
  std::mt19937_64 rng(seed_ ^ (0x9e3779b97f4a7c15ULL * (static_cast<uint64_t>(q.id) + 1)));
  std::uniform_real_distribution<double> u(0, 1);
  const double r = u(rng);
  if (std::abs(sa - sb) < tie_band_) return Choice::kTie;
  return r < ProbabilityA(sa, sb) ? Choice::kA : Choice::kB;
}

// ---------------------------------------------------------------------------------------------

namespace {

nlohmann::json MotionJson(const TrackedMotion& m, const std::string& video) {
  nlohmann::json pos = nlohmann::json::array(), quat = nlohmann::json::array();
  for (const EeState& e : m.ee) {
    pos.push_back({e.position.x(), e.position.y(), e.position.z()});
    quat.push_back({e.orientation.w(), e.orientation.x(), e.orientation.y(), e.orientation.z()});
  }
  nlohmann::json wp = nlohmann::json::array();
  for (int t = 0; t < m.waypoint_q.cols(); ++t)
    wp.push_back(std::vector<double>(m.waypoint_q.col(t).data(),
                                     m.waypoint_q.col(t).data() + m.waypoint_q.rows()));
  return {
      {"duration_s", m.duration},
      {"waypoint_times_s", std::vector<double>(m.waypoint_time.data(),
                                               m.waypoint_time.data() + m.waypoint_time.size())},
      {"waypoints_rad", wp},
      {"times_s", std::vector<double>(m.time.data(), m.time.data() + m.time.size())},
      {"ee_position_m", pos},
      {"ee_quat_wxyz", quat},
      {"video", video.empty() ? nlohmann::json(nullptr) : nlohmann::json(video)}};
}

}  // namespace

std::string ExternalRater::QueryLine(const RaterQuery& q, int protocol) {
  nlohmann::json j = {{"type", "query"},
                      {"protocol", protocol},
                      {"id", q.id},
                      {"style", q.style},
                      {"question", StyleQuestion(q.style)},
                      {"task", q.task},
                      {"instance", q.instance},
                      {"a", MotionJson(*q.a, q.video_a)},
                      {"b", MotionJson(*q.b, q.video_b)}};
  return j.dump() + "\n";
}

ExternalRater::ExternalRater(std::string command, double timeout_s, int protocol)
    : command_(std::move(command)), timeout_s_(timeout_s), protocol_(protocol) {
  if (command_.empty()) throw InputError("external rater: no command given");
  if (!(timeout_s_ > 0)) throw InputError("external rater: timeout must be positive");
  if (protocol_ != 1 && protocol_ != 2)
    throw InputError("external rater: protocol: expected 1 or 2, got " + std::to_string(protocol_));
  signal(SIGPIPE, SIG_IGN);  // a crashed rater must become an error, not kill us
  Start();
}

ExternalRater::~ExternalRater() { Stop(); }

void ExternalRater::Start() {
  int in[2], out[2];
  if (pipe(in) != 0 || pipe(out) != 0) throw RaterError("external rater: pipe failed");
  ChildOptions co;
  co.own_group = true;  // Stop() ends the program and everything it started
  co.in = in[0];
  co.out = out[1];
  co.close = {in[0], in[1], out[0], out[1]};
  try {
    pid_ = SpawnProgram({"/bin/sh", "-c", command_}, co);
  } catch (const std::runtime_error&) {
    throw RaterError("external rater: fork failed");
  }
  close(in[0]);
  close(out[1]);
  to_child_ = in[1];
  from_child_ = out[0];
  fcntl(to_child_, F_SETFD, FD_CLOEXEC);
  fcntl(to_child_, F_SETFL, fcntl(to_child_, F_GETFL) | O_NONBLOCK);
  fcntl(from_child_, F_SETFD, FD_CLOEXEC);
}

void ExternalRater::Stop() {
  if (to_child_ >= 0) close(to_child_);
  if (from_child_ >= 0) close(from_child_);
  to_child_ = from_child_ = -1;
  if (pid_ > 0) {
    // Give it a moment to exit on EOF, then kill its process group (the shell and whatever it
    // started: a program that closed its output but kept running included).
    bool exited = false;
    for (int i = 0; i < 20 && !exited; ++i) {
      exited = waitpid(pid_, nullptr, WNOHANG) == pid_;
      if (!exited) usleep(5000);
    }
    kill(-pid_, SIGKILL);
    if (!exited) waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
}

namespace {

int MsLeft(std::chrono::steady_clock::time_point deadline) {
  return static_cast<int>(std::ceil(
      1e3 * std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count()));
}

// The choice in an answer line, or why it is not one ("" in *error when it is).
std::optional<Choice> ParseAnswer(const std::string& ans, int protocol, int id,
                                  std::string* error) {
  const std::optional<nlohmann::json> parsed = TryParseJson(ans, nullptr);
  if (!parsed) {
    *error = "malformed answer '" + ans.substr(0, 200) +
             "' (expected {\"choice\": \"A\" | \"B\" | \"tie\"})";
    return std::nullopt;
  }
  const nlohmann::json& j = *parsed;
  const std::string c = j.is_object() && j.contains("choice") && j["choice"].is_string()
                            ? j["choice"].get<std::string>()
                            : "";
  const auto choice = ChoiceFromString(c);
  if (!choice) {
    *error = "malformed answer '" + ans.substr(0, 200) + "' (expected {" +
             (protocol == 2 ? "\"id\": " + std::to_string(id) + ", " : "") +
             "\"choice\": \"A\" | \"B\" | \"tie\"})";
    return std::nullopt;
  }
  if (protocol == 2) {
    const bool has_id = j.contains("id") && j["id"].is_number_integer();
    if (!has_id || j["id"].get<long long>() != id) {
      *error = "the answer '" + ans.substr(0, 200) + "' " +
               (has_id ? "is for query " + std::to_string(j["id"].get<long long>())
                       : std::string("carries no \"id\"")) +
               " (protocol 2: every answer echoes its query's id; give the rater protocol: 1 "
               "for answers without ids)";
      return std::nullopt;
    }
  }
  return choice;
}

}  // namespace

void ExternalRater::Send(const std::string& line, Deadline deadline, const std::string& ctx) {
  size_t sent = 0;
  while (sent < line.size()) {
    if (MsLeft(deadline) <= 0) {
      Stop();
      throw RaterError(ctx + ": the rater did not read the query within " +
                       std::to_string(timeout_s_) + " s (no answer within the timeout)");
    }
    pollfd p{to_child_, POLLOUT, 0};
    const int r = poll(&p, 1, MsLeft(deadline));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue;
    if (p.revents & (POLLERR | POLLHUP)) {
      Stop();
      throw RaterError(ctx + ": the rater exited (could not send the query)");
    }
    const ssize_t w = write(to_child_, line.data() + sent, line.size() - sent);
    if (w < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (w <= 0) {
      Stop();
      throw RaterError(ctx + ": the rater exited (could not send the query)");
    }
    sent += w;
  }
}

std::string ExternalRater::ReadLine(Deadline deadline, const std::string& ctx) {
  for (;;) {
    const size_t nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      const std::string ans = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return ans;
    }
    if (MsLeft(deadline) <= 0) {
      Stop();
      throw RaterError(ctx + ": no answer within " + std::to_string(timeout_s_) + " s");
    }
    pollfd p{from_child_, POLLIN, 0};
    const int r = poll(&p, 1, MsLeft(deadline));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue;  // deadline check above
    char buf[65536];
    const ssize_t n = read(from_child_, buf, sizeof buf);
    if (n > 0) {
      buffer_.append(buf, n);
      continue;
    }
    // Its output is closed: wait for its exit status, but never past the deadline (a program
    // that closed its output may keep running; Stop() then ends its process group).
    int status = 0;
    std::string how = "closed its output (and kept running)";
    for (;;) {
      if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) {
        kill(-pid_, SIGKILL);  // anything it left behind
        pid_ = -1;
        how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                : "was killed by signal " + std::to_string(WTERMSIG(status));
        break;
      }
      if (MsLeft(deadline) <= 0 || pid_ <= 0) break;
      usleep(std::min(10000, 1000 * std::max(1, MsLeft(deadline))));
    }
    Stop();
    throw RaterError(ctx + ": the rater " + how + " before answering");
  }
}

Choice ExternalRater::Answer(const RaterQuery& q) {
  const std::string ctx = "external rater '" + command_ + "', query " + std::to_string(q.id);
  if (to_child_ < 0) throw RaterError(ctx + ": the rater is not running");
  const Deadline deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(timeout_s_));
  Send(QueryLine(q, protocol_), deadline, ctx);
  const std::string ans = ReadLine(deadline, ctx);
  std::string error;
  const std::optional<Choice> choice = ParseAnswer(ans, protocol_, q.id, &error);
  if (!choice) {
    Stop();
    throw RaterError(ctx + ": " + error);
  }
  return *choice;
}

const char* ToString(RaterKind k) {
  switch (k) {
    case RaterKind::kSimulated:
      return "simulated";
    case RaterKind::kExternal:
      return "external";
    case RaterKind::kHuman:
      return "human";
  }
  return "?";
}

std::optional<RaterKind> RaterKindFromString(const std::string& s) {
  for (RaterKind k : {RaterKind::kSimulated, RaterKind::kExternal, RaterKind::kHuman})
    if (s == ToString(k)) return k;
  return std::nullopt;
}

}  // namespace stylecost
