// A rater that is a person on the labeling page (learn/label_server.h). For each batch it
// renders the queries' videos, publishes the queries in the run's database and waits for their
// answers; a batch is used (and its answers can no longer be undone) once every query has an
// answer and none was withdrawn for undo_window_s.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "learn/people/label_db.h"
#include "learn/raters.h"
#include "sim/render.h"

namespace stylecost {

struct HumanRaterOptions {
  std::string run_dir;            // videos go to run_dir/label_videos/JOB/
  std::string db;                 // the run's database
  std::string job;                // "sad_featurized": query ids are JOB/NUMBER
  int width = 480, height = 360;  // per video, px
  RenderPreset preset = RenderPreset::kFast;
  double poll_s = 0.05;        // how often the database is read while waiting, s
  double undo_window_s = 1.0;  // a complete batch waits this long for an undo, s
  double timeout_s = 0;        // per batch; 0: wait as long as it takes
  std::function<void(const std::string&)> progress;  // status lines
};

class HumanRater final : public Rater {
 public:
  explicit HumanRater(HumanRaterOptions o);
  ~HumanRater() override;
  Choice Answer(const RaterQuery& q) override;
  void AnswerBatch(const std::vector<RaterQuery>& qs,
                   const std::function<void(size_t, Choice)>& on_answer) override;
  std::string Describe() const override { return "human (labeling page)"; }
  void Finish() override;  // tells the page this job asks no more

 private:
  std::string Render(const RaterQuery& q, const TrackedMotion& m, const Eigen::MatrixXd* waypoints);
  HumanRaterOptions o_;
  std::unique_ptr<LabelDb> db_;
  std::map<const MujocoModel*, std::unique_ptr<Renderer>> renderers_;
};

// FNV-1a over both motions' waypoints (rounded to 1e-9 rad), hex.
std::string QueryDigest(const RaterQuery& q);

}  // namespace stylecost
