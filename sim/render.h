// Off-screen rendering of the arm in its scene through OSMesa (software OpenGL): no display, no
// environment variables. One Renderer owns one OSMesa context and must be used on the thread
// that created it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/mujoco_model.h"

namespace stylecost {

// fast: for labeling (no multisampling, shadows, reflections, haze or skybox: ~5x cheaper on
// llvmpipe). study: MuJoCo's full quality (4x multisampling, shadows, reflections, skybox) for
// participant stimuli.
enum class RenderPreset { kFast, kStudy };
const char* ToString(RenderPreset p);
RenderPreset ParseRenderPreset(const std::string& s);  // throws InputError

// An RGB image, 8 bits per channel, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3
  const uint8_t* pixel(int x, int y) const { return rgb.data() + 3 * (y * width + x); }
};

// What to draw in one view (one panel of a frame).
struct View {
  Eigen::VectorXd q;                                   // joint configuration, rad
  const std::vector<Eigen::Vector3d>* path = nullptr;  // end-effector path overlay (world, m)
  std::string label;                                   // big letter in the top-left corner ("A")
};

class Renderer {
 public:
  // panel_width x height pixels per view; `panels` views side by side. camera: a camera name of
  // the model ("front", "side"); empty: MuJoCo's default free camera. Throws InputError for an
  // unknown camera or size, std::runtime_error when OSMesa or OpenGL fails.
  Renderer(const MujocoModel& model, int panel_width, int height, int panels, RenderPreset preset,
           const std::string& camera);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;  // panel_width * panels
  int height() const;
  RenderPreset preset() const;
  // Renders the views (one per panel) into `out` (resized as needed).
  void Render(const std::vector<View>& views, Image* out);
  Image Render(const std::vector<View>& views) {
    Image im;
    Render(views, &im);
    return im;
  }
  std::string gl_renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// PNG files (libpng), written atomically.
void WritePng(const std::string& path, const Image& im);
Image ReadPng(const std::string& path);  // throws InputError

}  // namespace stylecost
