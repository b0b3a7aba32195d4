// The web server's worker threads: a thread for every connection at once, up to a cap.
// cpp-httplib gives a connection a thread from accept until it closes, and a client that sends
// its request header a byte a second (under the read timeout) keeps it; with a fixed pool of 64,
// 64 such clients starved every other request. Here a connection waits for a thread only when
// `max` connections are open at once; threads beyond `keep` end after 10 s idle. (cpp-httplib
// 0.11 has no hook to wait for the header before a thread is given: its per-connection function
// is private. A public server for crowd studies belongs behind a front such as nginx.)
#pragma once

#include <httplib.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace stylecost {

class ElasticPool : public httplib::TaskQueue {
 public:
  ElasticPool(size_t keep, size_t max) : keep_(keep), max_(max) {}
  ~ElasticPool() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    std::unique_lock<std::mutex> l(mu_);
    jobs_.push_back(std::move(fn));
    if (jobs_.size() > idle_ && live_ < max_) {
      ++live_;
      std::thread([this] { Work(); }).detach();
    }
    cv_.notify_one();
  }

  void shutdown() override {
    std::unique_lock<std::mutex> l(mu_);
    stop_ = true;
    cv_.notify_all();
    done_.wait(l, [this] { return live_ == 0; });
  }

  size_t live() {
    std::lock_guard<std::mutex> l(mu_);
    return live_;
  }

 private:
  void Work() {
    std::unique_lock<std::mutex> l(mu_);
    while (true) {
      if (jobs_.empty()) {
        if (stop_) break;
        ++idle_;
        const bool woke =
            cv_.wait_for(l, std::chrono::seconds(10), [this] { return stop_ || !jobs_.empty(); });
        --idle_;
        if (!woke && live_ > keep_) break;  // idle extra thread
        continue;
      }
      std::function<void()> fn = std::move(jobs_.front());
      jobs_.pop_front();
      l.unlock();
      fn();
      l.lock();
    }
    --live_;
    done_.notify_all();
  }

  const size_t keep_, max_;
  std::mutex mu_;
  std::condition_variable cv_, done_;
  std::deque<std::function<void()>> jobs_;
  size_t live_ = 0, idle_ = 0;
  bool stop_ = false;
};

}  // namespace stylecost
