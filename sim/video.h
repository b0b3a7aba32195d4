// Video files with FFmpeg's libraries: H.264 in MP4 (yuv420p, +faststart: plays in browsers)
// and VP9 in WebM. The container follows the file extension. Frames are encoded on a worker
// thread so that rendering (the caller) and encoding use both cores. Output is written to a
// temporary file beside the target and renamed when Finish() succeeds: a failed or abandoned
// encode leaves no file behind.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/executor.h"
#include "sim/render.h"

namespace stylecost {

enum class VideoQuality {
  kFast,   // x264 veryfast crf 23 / VP9 realtime cpu-used 8: labeling clips
  kStudy,  // x264 medium crf 18 / VP9 good cpu-used 2: participant stimuli
};

class VideoWriter {
 public:
  // Throws InputError for an extension other than .mp4 or .webm, odd or bad sizes, a directory
  // that cannot be written; std::runtime_error when FFmpeg fails.
  VideoWriter(const std::string& path, int width, int height, double fps, VideoQuality quality);
  ~VideoWriter();  // without Finish(): stops the worker and deletes the temporary file
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void Add(const Image& frame);  // copies the frame; blocks while the queue is full
  void Finish();                 // flushes, writes the trailer, renames onto `path`
  int frames() const;
  double encode_time_s() const;  // worker time spent converting and encoding

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct VideoInfo {
  std::string container, codec, pixel_format;
  int width = 0, height = 0;
  int frames = 0;         // decoded frames
  double fps = 0;         // stream average frame rate
  double duration_s = 0;  // last frame's end (pts + frame duration), s
};
// Opens and decodes every frame. Throws InputError when the file is missing or does not decode.
VideoInfo ProbeVideo(const std::string& path);

// A clip: each motion in its own panel (one panel, or two side by side for a query), the
// panels labelled, frames at t = i / fps until the longest motion ends.
struct ClipOptions {
  int width = 640, height = 480;  // per panel
  double fps = 30;
  std::string camera = "front";
  RenderPreset preset = RenderPreset::kFast;
  bool overlay_path = false;                          // draw the end-effector path
  std::function<void(int done, int total)> progress;  // called after each frame
};
struct ClipStats {
  int frames = 0, width = 0, height = 0;
  double wall_s = 0, render_s = 0, encode_s = 0;  // encode: on the worker, overlapped
  double setup_s = 0;  // OSMesa context, MuJoCo's GL context, encoder (part of wall_s)
  double fps() const { return frames / wall_s; }
  std::string gl_renderer;
};
int ClipFrameCount(const std::vector<const TrackedMotion*>& motions, double fps);
// Writes an .mp4, .webm or (one frame, `still_frame`) .png. Creates a renderer for the clip
// (~0.2 s on llvmpipe: it compiles its shaders per OpenGL context).
ClipStats RenderClip(const MujocoModel& model, const std::vector<const TrackedMotion*>& motions,
                     const std::vector<std::string>& labels, const std::string& path,
                     const ClipOptions& options, int still_frame = -1);
// The same with a renderer kept across clips (its size, panel count, camera and preset are
// used, not the options'): what a labeling server rendering many queries does.
ClipStats RenderClip(Renderer* renderer, const std::vector<const TrackedMotion*>& motions,
                     const std::vector<std::string>& labels, const std::string& path,
                     const ClipOptions& options, int still_frame = -1);

}  // namespace stylecost
