// Shared helpers of the people tests: a labelling query and a small study design.
#pragma once

#include <string>

#include "learn/people/human_study.h"
#include "learn/people/label_db.h"

namespace stylecost::test {

inline DbQuery Q(int n, const std::string& digest = "d") {
  DbQuery q;
  q.id = "sad_featurized/" + std::to_string(n);
  q.job = "sad_featurized";
  q.number = n;
  q.batch = (n - 1) / 4 + 1;
  q.style = "sad";
  q.question = "Which robot looks more sad?";
  q.task = "carry";
  q.instance = "i";
  q.video_a = "label_videos/sad_featurized/q" + std::to_string(n) + "_a.mp4";
  q.video_b = "label_videos/sad_featurized/q" + std::to_string(n) + "_b.mp4";
  q.digest = digest + std::to_string(n);
  return q;
}

inline StudyDesign Design() {
  StudyDesign d;
  d.seed = 7;
  d.styles = {"happy", "sad", "hesitant"};
  d.learned_costs = {"featurized", "neural"};
  d.tasks = {"carry", "place"};
  for (const std::string& t : d.tasks)
    for (const std::string i : {"i1", "i2"}) {
      d.motions.push_back({t, i, "", "ssd", "videos/" + t + "/" + i + "/ssd.mp4"});
      for (const auto& s : d.styles)
        for (const auto& c : d.learned_costs)
          d.motions.push_back({t, i, s, c, "videos/" + t + "/" + i + "/" + s + "_" + c + ".mp4"});
    }
  for (const auto& m : d.motions) d.videos.insert(m.video);
  return d;
}

}  // namespace stylecost::test
