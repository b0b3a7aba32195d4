#include "learn/query_strategy.h"

#include <mutex>
#include <stdexcept>

namespace stylecost {
namespace {

struct Registry {
  std::mutex mu;
  std::vector<std::shared_ptr<const QueryStrategy>> all;
};

Registry& Strategies() {
  static Registry* r = [] {
    auto* reg = new Registry;
    // The built-in strategies, one line each.
    reg->all.push_back(MakeRandomStrategy());
    reg->all.push_back(MakeInformationGainStrategy());
    reg->all.push_back(MakeDisagreementStrategy());
    return reg;
  }();
  return *r;
}

}  // namespace

const QueryStrategy* FindQueryStrategy(const std::string& name) {
  Registry& r = Strategies();
  std::lock_guard<std::mutex> lock(r.mu);
  for (const auto& s : r.all)
    if (s->name() == name) return s.get();
  return nullptr;
}

std::vector<std::string> QueryStrategyNames() {
  Registry& r = Strategies();
  std::lock_guard<std::mutex> lock(r.mu);
  std::vector<std::string> out;
  for (const auto& s : r.all) out.push_back(s->name());
  return out;
}

std::string QueryStrategyList() {
  std::string s;
  for (const auto& n : QueryStrategyNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void RegisterQueryStrategy(std::shared_ptr<const QueryStrategy> s) {
  if (!s || s->name().empty())
    throw std::invalid_argument("RegisterQueryStrategy: a strategy needs a name");
  if (FindQueryStrategy(s->name()))
    throw std::invalid_argument("RegisterQueryStrategy: '" + s->name() + "' is taken");
  Registry& r = Strategies();
  std::lock_guard<std::mutex> lock(r.mu);
  r.all.push_back(std::move(s));
}

}  // namespace stylecost
