#include "sim/video.h"

#include "core/file_util.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "core/error.h"

namespace fs = std::filesystem;

namespace stylecost {
namespace {

std::string AvError(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = "";
  av_strerror(err, buf, sizeof buf);
  return buf;
}

// A refused write (disk full, read-only, quota) is the environment, not a defect: exit 2 with
// the file and the reason, as for any other file that cannot be written.
void Check(int err, const std::string& what) {
  if (err >= 0) return;
  for (const int e : {ENOSPC, EIO, EACCES, EROFS, EDQUOT, EFBIG, EPERM})
    if (err == AVERROR(e)) throw InputError(what + ": " + AvError(err));
  throw std::runtime_error("FFmpeg: " + what + ": " + AvError(err));
}

std::string Extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e;
}

}  // namespace

struct VideoWriter::Impl {
  std::string path, tmp;
  int w = 0, h = 0;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* st = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* yuv = nullptr;
  AVPacket* pkt = nullptr;
  bool io_open = false, finished = false;
  int64_t next_pts = 0;
  int frames = 0;
  double encode_s = 0;
  // Worker.
  std::thread worker;
  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::vector<uint8_t>> queue;
  std::vector<std::vector<uint8_t>> spare;  // recycled frame buffers
  bool closing = false;
  std::exception_ptr error;
  static constexpr size_t kQueue = 6;

  ~Impl() {
    StopWorker();
    if (io_open) avio_closep(&fmt->pb);
    if (fmt) avformat_free_context(fmt);
    if (enc) avcodec_free_context(&enc);
    if (sws) sws_freeContext(sws);
    if (yuv) av_frame_free(&yuv);
    if (pkt) av_packet_free(&pkt);
    if (!finished && !tmp.empty()) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
  }
  void StopWorker() {
    {
      std::lock_guard<std::mutex> l(mu);
      closing = true;
    }
    cv.notify_all();
    if (worker.joinable()) worker.join();
  }
  void Drain() {
    for (;;) {
      const int r = avcodec_receive_packet(enc, pkt);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      Check(r, "encoding");
      av_packet_rescale_ts(pkt, enc->time_base, st->time_base);
      pkt->stream_index = st->index;
      Check(av_interleaved_write_frame(fmt, pkt), "writing " + tmp);
    }
  }
  void Encode(const std::vector<uint8_t>& rgb) {
    const auto t0 = std::chrono::steady_clock::now();
    Check(av_frame_make_writable(yuv), "frame");
    const uint8_t* src[1] = {rgb.data()};
    const int stride[1] = {3 * w};
    sws_scale(sws, src, stride, 0, h, yuv->data, yuv->linesize);
    yuv->pts = next_pts++;
    Check(avcodec_send_frame(enc, yuv), "encoding");
    Drain();
    encode_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  void Run() {
    for (;;) {
      std::vector<uint8_t> f;
      {
        std::unique_lock<std::mutex> l(mu);
        cv.wait(l, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;  // closing and nothing left
        f = std::move(queue.front());
        queue.pop_front();
      }
      cv.notify_all();
      try {
        if (!error) Encode(f);
      } catch (...) {
        std::lock_guard<std::mutex> l(mu);
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> l(mu);
      spare.push_back(std::move(f));
    }
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps,
                         VideoQuality quality)
    : impl_(new Impl) {
  Impl& v = *impl_;
  const std::string ext = Extension(path);
  const bool mp4 = ext == ".mp4";
  if (!mp4 && ext != ".webm")
    throw InputError(path + ": unknown video type '" + ext + "' (expected .mp4 or .webm)");
  if (width < 16 || height < 16 || width % 2 || height % 2)
    throw InputError(path + ": video size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected even sizes of at least 16 pixels");
  if (!(fps > 0 && fps <= 240)) throw InputError(path + ": fps: expected 0 < fps <= 240");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !IsDirectory(parent))
    throw InputError(path + ": directory " + parent.string() + " does not exist");
  v.path = path;
  v.tmp = path + ".partial";
  v.w = width;
  v.h = height;
  av_log_set_level(AV_LOG_ERROR);
  Check(avformat_alloc_output_context2(&v.fmt, nullptr, mp4 ? "mp4" : "webm", v.tmp.c_str()),
        "container");
  const char* codec_name = mp4 ? "libx264" : "libvpx-vp9";
  const AVCodec* codec = avcodec_find_encoder_by_name(codec_name);
  if (!codec) throw std::runtime_error(std::string("FFmpeg: no encoder ") + codec_name);
  v.enc = avcodec_alloc_context3(codec);
  const AVRational fr = av_d2q(fps, 100000);
  v.enc->width = width;
  v.enc->height = height;
  v.enc->time_base = av_inv_q(fr);
  v.enc->framerate = fr;
  v.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  v.enc->gop_size = std::max(1, static_cast<int>(std::lround(2 * fps)));
  v.enc->color_range = AVCOL_RANGE_MPEG;
  // One encoder thread: the renderer has the other core.
  v.enc->thread_count = 1;
  if (v.fmt->oformat->flags & AVFMT_GLOBALHEADER) v.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* o = nullptr;
  const bool fast = quality == VideoQuality::kFast;
  if (mp4) {
    av_dict_set(&o, "preset", fast ? "veryfast" : "medium", 0);
    av_dict_set(&o, "crf", fast ? "23" : "18", 0);
  } else {
    av_dict_set(&o, "deadline", fast ? "realtime" : "good", 0);
    av_dict_set(&o, "cpu-used", fast ? "8" : "2", 0);
    av_dict_set(&o, "row-mt", "1", 0);
    av_dict_set(&o, "crf", fast ? "34" : "24", 0);
    av_dict_set(&o, "b", "0", 0);
  }
  const int r = avcodec_open2(v.enc, codec, &o);
  av_dict_free(&o);
  Check(r, std::string("opening ") + codec_name);
  v.st = avformat_new_stream(v.fmt, nullptr);
  Check(avcodec_parameters_from_context(v.st->codecpar, v.enc), "stream parameters");
  v.st->time_base = v.enc->time_base;
  v.st->avg_frame_rate = fr;
  const int io = avio_open(&v.fmt->pb, v.tmp.c_str(), AVIO_FLAG_WRITE);
  if (io < 0) throw InputError(path + ": cannot write: " + AvError(io));
  v.io_open = true;
  AVDictionary* mux = nullptr;
  if (mp4) av_dict_set(&mux, "movflags", "+faststart", 0);
  const int hr = avformat_write_header(v.fmt, &mux);
  av_dict_free(&mux);
  Check(hr, "writing the header of " + v.tmp);
  v.sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                         SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!v.sws) throw std::runtime_error("FFmpeg: no RGB to YUV converter");
  v.yuv = av_frame_alloc();
  v.yuv->format = AV_PIX_FMT_YUV420P;
  v.yuv->width = width;
  v.yuv->height = height;
  Check(av_frame_get_buffer(v.yuv, 0), "frame buffer");
  v.pkt = av_packet_alloc();
  v.worker = std::thread([&v] { v.Run(); });
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::Add(const Image& frame) {
  Impl& v = *impl_;
  if (v.finished) throw std::logic_error("VideoWriter::Add after Finish");
  if (frame.width != v.w || frame.height != v.h)
    throw std::invalid_argument("VideoWriter::Add: frame size differs from the video's");
  std::unique_lock<std::mutex> l(v.mu);
  if (v.error) std::rethrow_exception(v.error);
  v.cv.wait(l, [&] { return v.queue.size() < Impl::kQueue; });
  std::vector<uint8_t> buf;
  if (!v.spare.empty()) {
    buf = std::move(v.spare.back());
    v.spare.pop_back();
  }
  buf.assign(frame.rgb.begin(), frame.rgb.end());
  v.queue.push_back(std::move(buf));
  v.frames++;
  l.unlock();
  v.cv.notify_all();
}

void VideoWriter::Finish() {
  Impl& v = *impl_;
  v.StopWorker();
  if (v.error) std::rethrow_exception(v.error);
  Check(avcodec_send_frame(v.enc, nullptr), "flushing");
  v.Drain();
  Check(av_write_trailer(v.fmt), "writing the trailer of " + v.tmp);
  avio_closep(&v.fmt->pb);
  v.io_open = false;
  std::error_code ec;
  fs::rename(v.tmp, v.path, ec);
  if (ec) throw InputError(v.path + ": cannot rename the finished video: " + ec.message());
  v.finished = true;
}

int VideoWriter::frames() const { return impl_->frames; }
double VideoWriter::encode_time_s() const { return impl_->encode_s; }

VideoInfo ProbeVideo(const std::string& path) {
  if (!PathExists(path)) throw InputError(path + ": video file not found");
  av_log_set_level(AV_LOG_ERROR);
  AVFormatContext* fmt = nullptr;
  int r = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (r < 0) throw InputError(path + ": not a video FFmpeg can open: " + AvError(r));
  struct Closer {
    AVFormatContext** f;
    AVCodecContext* dec = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* pkt = nullptr;
    ~Closer() {
      if (frame) av_frame_free(&frame);
      if (pkt) av_packet_free(&pkt);
      if (dec) avcodec_free_context(&dec);
      avformat_close_input(f);
    }
  } closer{&fmt};
  r = avformat_find_stream_info(fmt, nullptr);
  if (r < 0) throw InputError(path + ": no stream information: " + AvError(r));
  const AVCodec* codec = nullptr;
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (si < 0 || !codec) throw InputError(path + ": no decodable video stream");
  AVStream* st = fmt->streams[si];
  closer.dec = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(closer.dec, st->codecpar);
  r = avcodec_open2(closer.dec, codec, nullptr);
  if (r < 0) throw InputError(path + ": cannot open decoder: " + AvError(r));
  VideoInfo info;
  info.container = fmt->iformat->name;
  info.codec = codec->name;
  info.width = st->codecpar->width;
  info.height = st->codecpar->height;
  info.fps = av_q2d(st->avg_frame_rate);
  closer.frame = av_frame_alloc();
  closer.pkt = av_packet_alloc();
  int64_t last_pts = AV_NOPTS_VALUE;
  auto receive = [&] {
    for (;;) {
      const int rr = avcodec_receive_frame(closer.dec, closer.frame);
      if (rr == AVERROR(EAGAIN) || rr == AVERROR_EOF) return;
      if (rr < 0) throw InputError(path + ": decoding failed: " + AvError(rr));
      info.frames++;
      const char* pf = av_get_pix_fmt_name(static_cast<AVPixelFormat>(closer.frame->format));
      info.pixel_format = pf ? pf : "?";
      const int64_t pts = closer.frame->best_effort_timestamp;
      if (pts != AV_NOPTS_VALUE && (last_pts == AV_NOPTS_VALUE || pts > last_pts)) last_pts = pts;
    }
  };
  while (av_read_frame(fmt, closer.pkt) >= 0) {
    if (closer.pkt->stream_index == si) {
      r = avcodec_send_packet(closer.dec, closer.pkt);
      if (r < 0 && r != AVERROR(EAGAIN)) {
        av_packet_unref(closer.pkt);
        throw InputError(path + ": decoding failed: " + AvError(r));
      }
      receive();
    }
    av_packet_unref(closer.pkt);
  }
  avcodec_send_packet(closer.dec, nullptr);
  receive();
  if (last_pts != AV_NOPTS_VALUE && info.fps > 0)
    info.duration_s =
        last_pts * av_q2d(st->time_base) -
        (st->start_time != AV_NOPTS_VALUE ? st->start_time * av_q2d(st->time_base) : 0) +
        1 / info.fps;
  return info;
}

int ClipFrameCount(const std::vector<const TrackedMotion*>& motions, double fps) {
  double end = 0;
  for (const TrackedMotion* m : motions) end = std::max(end, m->time[m->num_steps() - 1]);
  return static_cast<int>(std::floor(end * fps + 1e-9)) + 1;
}

ClipStats RenderClip(const MujocoModel& model, const std::vector<const TrackedMotion*>& motions,
                     const std::vector<std::string>& labels, const std::string& path,
                     const ClipOptions& o, int still_frame) {
  const auto t0 = std::chrono::steady_clock::now();
  if (motions.empty() || motions.size() > 4 || labels.size() != motions.size())
    throw std::invalid_argument("RenderClip: 1 to 4 motions, one label each");
  Renderer renderer(model, o.width, o.height, static_cast<int>(motions.size()), o.preset, o.camera);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ClipStats s = RenderClip(&renderer, motions, labels, path, o, still_frame);
  s.setup_s += setup;
  s.wall_s += setup;
  return s;
}

ClipStats RenderClip(Renderer* renderer, const std::vector<const TrackedMotion*>& motions,
                     const std::vector<std::string>& labels, const std::string& path,
                     const ClipOptions& o, int still_frame) {
  const auto t0 = std::chrono::steady_clock::now();
  if (motions.empty() || labels.size() != motions.size())
    throw std::invalid_argument("RenderClip: one label per motion");
  if (!(o.fps > 0)) throw InputError("fps: expected a positive number");
  const bool png = Extension(path) == ".png";
  const int n = ClipFrameCount(motions, o.fps);
  if (png && (still_frame < 0 || still_frame >= n))
    throw InputError("--frame: " + std::to_string(still_frame) + " is outside the clip's " +
                     std::to_string(n) + " frames");
  // End-effector paths for the overlay.
  std::vector<std::vector<Eigen::Vector3d>> paths(motions.size());
  if (o.overlay_path)
    for (size_t i = 0; i < motions.size(); ++i)
      for (const EeState& e : motions[i]->ee) paths[i].push_back(e.position);
  ClipStats s;
  s.width = renderer->width();
  s.height = renderer->height();
  s.gl_renderer = renderer->gl_renderer();
  std::unique_ptr<VideoWriter> video;
  if (!png)
    video = std::make_unique<VideoWriter>(
        path, s.width, s.height, o.fps,
        renderer->preset() == RenderPreset::kFast ? VideoQuality::kFast : VideoQuality::kStudy);
  s.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<View> views(motions.size());
  Image frame;
  for (int i = png ? still_frame : 0; i < (png ? still_frame + 1 : n); ++i) {
    const double t = i / o.fps;
    for (size_t k = 0; k < motions.size(); ++k) {
      views[k].q = motions[k]->JointsAt(t);
      views[k].label = labels[k];
      views[k].path = o.overlay_path ? &paths[k] : nullptr;
    }
    const auto r0 = std::chrono::steady_clock::now();
    renderer->Render(views, &frame);
    s.render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    if (png) {
      WritePng(path, frame);
    } else {
      video->Add(frame);
    }
    s.frames++;
    if (o.progress) o.progress(s.frames, png ? 1 : n);
  }
  if (video) {
    video->Finish();
    s.encode_s = video->encode_time_s();
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace stylecost
