// Off-screen rendering (OSMesa, no display) and video files (FFmpeg's libraries).
#include "sim/render.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "sim/video.h"
#include "tasks/robot_file.h"
#include "tests/test_util.h"

using namespace stylecost;
namespace fs = std::filesystem;

namespace {

struct Stats {
  double mean = 0, stddev = 0;
  int distinct = 0;  // distinct colours (quantized to 5 bits per channel)
};
Stats Luminance(const Image& im, int x0 = 0, int x1 = -1) {
  if (x1 < 0) x1 = im.width;
  Stats s;
  double sum = 0, sum2 = 0;
  std::vector<bool> seen(1 << 15, false);
  const int n = (x1 - x0) * im.height;
  for (int y = 0; y < im.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const uint8_t* p = im.pixel(x, y);
      const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      sum += l;
      sum2 += l * l;
      const int key = (p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3);
      if (!seen[key]) s.distinct++;
      seen[key] = true;
    }
  s.mean = sum / n;
  s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
  return s;
}

// Pixels whose colour differs by more than 40 (sum over channels) between a and b.
int Changed(const Image& a, const Image& b, int x0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = a.width;
  if (y1 < 0) y1 = a.height;
  int n = 0;
  for (int y = 0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const uint8_t *p = a.pixel(x, y), *q = b.pixel(x, y);
      n += std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 40;
    }
  return n;
}

// A short motion: tracked in MuJoCo from home to a pose turned about the base.
TrackedMotion ShortMotion(const MujocoModel& model, double duration, double turn) {
  const RobotModel& r = model.world().robot;
  Eigen::VectorXd goal = r.home;
  goal[0] += turn;
  goal[1] -= 0.3;
  return Execute(model, Trajectory{StraightLine(r.home, goal, 5), duration});
}

}  // namespace

TEST_CASE("Rendered frames are real images of the arm, with DISPLAY unset") {
  unsetenv("DISPLAY");
  const auto model = LoadScene(test::ScenePath("carry"));
  const RobotModel& robot = model->world().robot;
  Renderer fast(*model, 320, 240, 1, RenderPreset::kFast, "front");
  CHECK_THAT(fast.gl_renderer(), Catch::Contains("llvmpipe") || Catch::Contains("softpipe"));
  View v;
  v.q = robot.home;
  const Image a = fast.Render({v});
  REQUIRE(a.width == 320);
  REQUIRE(a.height == 240);
  REQUIRE(a.rgb.size() == 320u * 240u * 3u);
  const Stats s = Luminance(a);
  CHECK(s.stddev > 20);     // not a flat image
  CHECK(s.distinct > 100);  // shaded geometry, not a few flat colours
  CHECK(s.mean > 20);
  CHECK(s.mean < 235);
  // The arm's pixels move when the arm moves; the same pose renders the same image.
  v.q[0] += 0.8;
  v.q[1] -= 0.5;
  const Image b = fast.Render({v});
  CHECK(Changed(a, b) > 1500);
  v.q = robot.home;
  CHECK(Changed(a, fast.Render({v})) == 0);
  // Rows are top to bottom: the table (brown, lit) is in the lower half, the sky in the upper.
  double top = 0, bottom = 0;
  for (int x = 0; x < 320; ++x) {
    top += a.pixel(x, 2)[0] + a.pixel(x, 2)[1] + a.pixel(x, 2)[2];
    bottom += a.pixel(x, 237)[0] + a.pixel(x, 237)[1] + a.pixel(x, 237)[2];
  }
  CHECK(bottom > top + 320 * 30);

  // Study preset: same framing, smoother (multisampled) edges, so more distinct colours.
  Renderer study(*model, 320, 240, 1, RenderPreset::kStudy, "front");
  const Image c = study.Render({v});
  CHECK(Luminance(c).distinct > s.distinct);
  // The path overlay adds pixels along the end-effector path.
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k <= 50; ++k)
    path.push_back(Eigen::Vector3d(0.1 + 0.01 * k, -0.4 + 0.016 * k, 1.0 + 0.004 * k));
  v.path = &path;
  CHECK(Changed(a, fast.Render({v})) > 80);  // a thin line: ~150 pixels here
}

TEST_CASE("Side-by-side panels carry their letters and each shows its own motion") {
  unsetenv("DISPLAY");
  const auto model = LoadScene(test::ScenePath("carry"));
  const RobotModel& robot = model->world().robot;
  Renderer one(*model, 320, 240, 1, RenderPreset::kFast, "front");
  Renderer two(*model, 320, 240, 2, RenderPreset::kFast, "front");
  REQUIRE(two.width() == 640);
  View a, b;
  a.q = robot.home;
  b.q = robot.home;
  b.q[0] += 1.0;
  const Image single_a = one.Render({a});
  const Image single_b = one.Render({b});
  a.label = "A";
  b.label = "B";
  const Image pair = two.Render({a, b});
  // Crop the panels.
  auto crop = [&](int x0) {
    Image im;
    im.width = 320;
    im.height = 240;
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x)
        for (int c = 0; c < 3; ++c) im.rgb.push_back(pair.pixel(x0 + x, y)[c]);
    return im;
  };
  const Image left = crop(0), right = crop(320);
  // Outside the letter's corner each panel is its own single render.
  const int corner = 80;
  CHECK(Changed(left, single_a, 0, 320, 240) - Changed(left, single_a, 0, corner, corner) < 20);
  CHECK(Changed(right, single_b, 0, 320, 240) - Changed(right, single_b, 0, corner, corner) < 20);
  // The letters are drawn in the corner.
  CHECK(Changed(left, single_a, 0, corner, corner) > 20);
  CHECK(Changed(right, single_b, 0, corner, corner) > 20);
  CHECK(Changed(left, right) > 1000);
}

TEST_CASE("Written videos decode back with the expected frames, size and duration") {
  unsetenv("DISPLAY");
  const auto model = LoadScene(test::ScenePath("carry"));
  const TrackedMotion m = ShortMotion(*model, 1.0, 0.6);
  const TrackedMotion m2 = ShortMotion(*model, 1.2, -0.6);
  const fs::path dir = test::TempDir("stylecost_video_test");
  ClipOptions o;
  o.width = 320;
  o.height = 240;
  o.fps = 30;
  int progress_calls = 0;
  o.progress = [&](int done, int total) { ++progress_calls; };
  const int n = ClipFrameCount({&m}, 30);
  CHECK(n == 31);  // t = 0, 1/30, ..., 1 s
  for (const char* ext : {".mp4", ".webm"}) {
    const std::string path = (dir / (std::string("clip") + ext)).string();
    const ClipStats s = RenderClip(*model, {&m}, {""}, path, o);
    CHECK(s.frames == n);
    const VideoInfo info = ProbeVideo(path);
    INFO(path << ": " << info.container << " " << info.codec);
    CHECK(info.frames == n);
    CHECK(info.width == 320);
    CHECK(info.height == 240);
    CHECK(info.pixel_format == "yuv420p");
    CHECK(info.fps == Approx(30));
    CHECK(info.duration_s == Approx(n / 30.0).margin(0.5 / 30));
    CHECK(info.codec == (std::string(ext) == ".mp4" ? "h264" : "vp9"));
    CHECK_FALSE(fs::exists(path + ".partial"));
  }
  CHECK(progress_calls == 2 * n);
  // A query clip: two panels, as long as the longer motion.
  const std::string sbs = (dir / "query.mp4").string();
  RenderClip(*model, {&m, &m2}, {"A", "B"}, sbs, o);
  const VideoInfo q = ProbeVideo(sbs);
  CHECK(q.width == 640);
  CHECK(q.height == 240);
  CHECK(q.frames == ClipFrameCount({&m2}, 30));
  CHECK(q.frames == 37);
  // A PNG still of a chosen frame, read back unchanged.
  const std::string png = (dir / "still.png").string();
  RenderClip(*model, {&m}, {""}, png, o, 15);
  const Image im = ReadPng(png);
  CHECK(im.width == 320);
  CHECK(im.height == 240);
  Renderer r(*model, 320, 240, 1, RenderPreset::kFast, "front");
  View v;
  v.q = m.JointsAt(15 / 30.0);
  CHECK(r.Render({v}).rgb == im.rgb);
}

TEST_CASE("Bad video requests fail clearly and leave no partial file") {
  unsetenv("DISPLAY");
  const auto model = LoadScene(test::ScenePath("carry"));
  const fs::path dir = test::TempDir("stylecost_video_bad_test");
  CHECK_THROWS_WITH(VideoWriter((dir / "a.avi").string(), 64, 64, 30, VideoQuality::kFast),
                    Catch::Contains("a.avi: unknown video type '.avi'"));
  CHECK_THROWS_WITH(VideoWriter((dir / "a.mp4").string(), 63, 64, 30, VideoQuality::kFast),
                    Catch::Contains("expected even sizes"));
  CHECK_THROWS_WITH(
      VideoWriter((dir / "nosuch" / "a.mp4").string(), 64, 64, 30, VideoQuality::kFast),
      Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(Renderer(*model, 64, 64, 1, RenderPreset::kFast, "nosuch"),
                    Catch::Contains("no camera named 'nosuch'") && Catch::Contains("front"));
  CHECK_THROWS_WITH(ProbeVideo((dir / "missing.mp4").string()), Catch::Contains("not found"));
  {
    // Abandoned before Finish (an error mid-render): nothing is left behind.
    VideoWriter w((dir / "abandoned.mp4").string(), 64, 64, 30, VideoQuality::kFast);
    Image black{64, 64, std::vector<uint8_t>(64 * 64 * 3, 0)};
    for (int i = 0; i < 5; ++i) w.Add(black);
    CHECK(fs::exists(dir / "abandoned.mp4.partial"));
  }
  CHECK_FALSE(fs::exists(dir / "abandoned.mp4"));
  CHECK_FALSE(fs::exists(dir / "abandoned.mp4.partial"));
  CHECK(fs::is_empty(dir));
}
