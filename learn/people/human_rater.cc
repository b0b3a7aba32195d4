#include "learn/people/human_rater.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "sim/video.h"

namespace stylecost {
namespace fs = std::filesystem;
namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
}  // namespace

namespace {
// FNV-1a over waypoints rounded to 1e-9 rad.
void Mix(const Eigen::MatrixXd* x, uint64_t* h) {
  if (!x) return;
  for (int i = 0; i < x->size(); ++i) {
    const long long v = std::llround((*x)(i)*1e9);
    *h = Fnv1a(*h, &v, sizeof v);  // its bytes, low first (x86-64), as before
  }
}
std::string Hex(uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}
}  // namespace

std::string QueryDigest(const RaterQuery& q) {
  uint64_t h = kFnvOffset;
  Mix(q.waypoints_a, &h);
  Mix(q.waypoints_b, &h);
  return Hex(h);
}

HumanRater::HumanRater(HumanRaterOptions o) : o_(std::move(o)) {
  db_ = std::make_unique<LabelDb>(o_.db);
}
HumanRater::~HumanRater() = default;

void HumanRater::Finish() { db_->SetJobStatus(o_.job, "done"); }

Choice HumanRater::Answer(const RaterQuery& q) {
  Choice out = Choice::kTie;
  AnswerBatch({q}, [&](size_t, Choice c) { out = c; });
  return out;
}

// One video per motion, named by its waypoints: a motion in two queries of a batch (x0 and the
// odd variations are) is rendered once, and a restart finds what it rendered before.
std::string HumanRater::Render(const RaterQuery& q, const TrackedMotion& m,
                               const Eigen::MatrixXd* waypoints) {
  uint64_t h = kFnvOffset;
  Mix(waypoints, &h);
  const std::string rel = "label_videos/" + o_.job + "/" + Hex(h) + ".mp4";
  const std::string path = o_.run_dir + "/" + rel;
  if (PathExists(path)) return rel;
  if (!q.model) throw std::logic_error("HumanRater: a query without its scene");
  auto& r = renderers_[q.model];
  if (!r) r = std::make_unique<Renderer>(*q.model, o_.width, o_.height, 1, o_.preset, "front");
  MakeDirectories(fs::path(path).parent_path());
  ClipOptions co;
  co.preset = o_.preset;
  RenderClip(r.get(), {&m}, {""}, path, co);  // the page labels the sides A and B
  return rel;
}

void HumanRater::AnswerBatch(const std::vector<RaterQuery>& qs,
                             const std::function<void(size_t, Choice)>& on_answer) {
  if (qs.empty()) return;
  db_->SetJobStatus(o_.job, "preparing");
  const auto t_render = Clock::now();
  std::vector<DbQuery> pub;
  std::vector<std::string> ids;
  for (const RaterQuery& q : qs) {
    DbQuery d;
    d.id = o_.job + "/" + std::to_string(q.id);
    d.job = o_.job;
    d.number = q.id;
    d.batch = q.batch;
    d.style = q.style;
    d.question = StyleQuestion(q.style);
    d.task = q.task;
    d.instance = q.instance;
    d.video_a = Render(q, *q.a, q.waypoints_a);
    d.video_b = Render(q, *q.b, q.waypoints_b);
    d.digest = QueryDigest(q);
    ids.push_back(d.id);
    pub.push_back(d);
  }
  db_->Publish(pub);
  db_->SetJobStatus(o_.job, "waiting");
  if (o_.progress) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: %zu queries on the labeling page (rendered in %.1f s)",
                  o_.job.c_str(), qs.size(), Since(t_render));
    o_.progress(buf);
  }
  const auto t_wait = Clock::now();
  bool complete = false;
  Clock::time_point complete_since;
  for (;;) {
    const bool now = db_->Answers(ids).size() == ids.size();
    if (now && !complete) complete_since = Clock::now();
    complete = now;
    if (complete && Since(complete_since) >= o_.undo_window_s) {
      std::map<std::string, DbAnswer> got;
      if (db_->Consume(ids, &got)) {
        db_->SetJobStatus(o_.job, "preparing");  // the next batch
        for (size_t i = 0; i < ids.size(); ++i) {
          const auto c = ChoiceFromString(got.at(ids[i]).choice);
          if (!c) throw RaterError(o_.db + ": query " + ids[i] + ": bad stored choice");
          on_answer(i, *c);
        }
        return;
      }
      complete = false;  // an undo came in between
    }
    if (o_.timeout_s > 0 && Since(t_wait) > o_.timeout_s)
      throw RaterError(o_.job + ": no answers on the labeling page within " +
                       std::to_string(o_.timeout_s) + " s");
    std::this_thread::sleep_for(std::chrono::duration<double>(o_.poll_s));
  }
}

}  // namespace stylecost
