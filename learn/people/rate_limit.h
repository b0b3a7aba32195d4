// Token buckets per client (the study server in public mode, learn/people/label_server.h): a
// client may make `burst` requests at once and `rate` a second after that.
#pragma once

#include <map>
#include <mutex>
#include <string>

namespace stylecost {

class RateLimiter {
 public:
  RateLimiter(double rate_per_s, double burst) : rate_(rate_per_s), burst_(burst) {}
  // True when the client may make a request at time now (s); else *retry_after_s says when.
  bool Allow(const std::string& client, double now, double* retry_after_s = nullptr) {
    std::lock_guard<std::mutex> l(mu_);
    if (++calls_ % 4096 == 0) Prune(now);
    auto [it, fresh] = buckets_.try_emplace(client, Bucket{burst_, now});
    Bucket& b = it->second;
    if (!fresh) b.tokens = std::min(burst_, b.tokens + (now - b.last) * rate_);
    b.last = now;
    if (b.tokens >= 1) {
      b.tokens -= 1;
      return true;
    }
    if (retry_after_s) *retry_after_s = (1 - b.tokens) / rate_;
    return false;
  }

 private:
  struct Bucket {
    double tokens, last;
  };
  void Prune(double now) {  // full buckets carry no state
    for (auto it = buckets_.begin(); it != buckets_.end();)
      it = it->second.tokens + (now - it->second.last) * rate_ >= burst_ ? buckets_.erase(it)
                                                                         : std::next(it);
  }
  double rate_, burst_;
  std::mutex mu_;
  std::map<std::string, Bucket> buckets_;
  long calls_ = 0;
};

}  // namespace stylecost
