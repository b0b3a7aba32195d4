#include "sim/render.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>
#include <png.h>

#include <cstring>
#include <stdexcept>

#include "core/error.h"
#include "core/file_util.h"

namespace stylecost {

const char* ToString(RenderPreset p) { return p == RenderPreset::kFast ? "fast" : "study"; }

RenderPreset ParseRenderPreset(const std::string& s) {
  if (s == "fast") return RenderPreset::kFast;
  if (s == "study") return RenderPreset::kStudy;
  throw InputError("preset: unknown '" + s + "' (expected fast or study)");
}

struct Renderer::Impl {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's default framebuffer (unused: we draw into
                                         // MuJoCo's offscreen framebuffer)
  mjModel* m = nullptr;  // a copy with the offscreen size and multisampling of the preset
  mjData* d = nullptr;
  mjvScene scn;
  mjrContext con;
  mjvCamera cam;
  mjvOption opt;
  int panel_w = 0, h = 0, panels = 1;
  RenderPreset preset = RenderPreset::kFast;
  std::vector<unsigned char> flipped;
  bool scene_made = false, context_made = false;

  ~Impl() {
    if (context_made) {
      OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, 1, 1);
      mjr_freeContext(&con);
    }
    if (scene_made) mjv_freeScene(&scn);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
    if (gl) OSMesaDestroyContext(gl);
  }
  void MakeCurrent() {
    if (!OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }
};

Renderer::Renderer(const MujocoModel& model, int panel_width, int height, int panels,
                   RenderPreset preset, const std::string& camera)
    : impl_(new Impl) {
  Impl& r = *impl_;
  if (panel_width < 16 || height < 16 || panel_width > 4096 || height > 4096 || panels < 1 ||
      panels > 4)
    throw InputError("render size " + std::to_string(panel_width) + "x" + std::to_string(height) +
                     ": expected 16..4096 pixels per side and 1..4 panels");
  r.panel_w = panel_width;
  r.preset = preset;
  r.h = height;
  r.panels = panels;
  InstallMujocoHandlers();
  r.m = mj_copyModel(nullptr, model.model());
  r.m->vis.global.offwidth = panel_width * panels;
  r.m->vis.global.offheight = height;
  r.m->vis.quality.offsamples = preset == RenderPreset::kFast ? 0 : 4;
  // No shadows in fast: a token shadow map (MuJoCo allocates and clears it regardless).
  if (preset == RenderPreset::kFast) r.m->vis.quality.shadowsize = 64;
  r.d = mj_makeData(r.m);

  mjv_defaultCamera(&r.cam);
  if (!camera.empty()) {
    const int id = mj_name2id(r.m, mjOBJ_CAMERA, camera.c_str());
    if (id < 0) {
      std::string names;
      for (int c = 0; c < r.m->ncam; ++c)
        names += (names.empty() ? "" : ", ") + MjName(r.m, mjOBJ_CAMERA, c);
      throw InputError(model.path() + ": no camera named '" + camera + "' (it has: " + names + ")");
    }
    r.cam.type = mjCAMERA_FIXED;
    r.cam.fixedcamid = id;
  }
  mjv_defaultOption(&r.opt);

  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.gl) throw std::runtime_error("OSMesaCreateContextExt failed (is libosmesa6 installed?)");
  r.gl_buffer.assign(4, 0);
  r.MakeCurrent();
  mjv_defaultScene(&r.scn);
  mjv_makeScene(r.m, &r.scn, 4000);
  r.scene_made = true;
  r.scn.flags[mjRND_SHADOW] = preset == RenderPreset::kStudy;
  r.scn.flags[mjRND_REFLECTION] = preset == RenderPreset::kStudy;
  r.scn.flags[mjRND_HAZE] = preset == RenderPreset::kStudy;
  // The skybox fills the background: ~20% of a fast frame on llvmpipe. Fast clips have a plain
  // background.
  r.scn.flags[mjRND_SKYBOX] = preset == RenderPreset::kStudy;
  mjr_defaultContext(&r.con);
  mjr_makeContext(r.m, &r.con, mjFONTSCALE_200);
  r.context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  if (r.con.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("OpenGL: the offscreen framebuffer is not available");
}

Renderer::~Renderer() = default;

int Renderer::width() const { return impl_->panel_w * impl_->panels; }
int Renderer::height() const { return impl_->h; }
RenderPreset Renderer::preset() const { return impl_->preset; }

std::string Renderer::gl_renderer() const {
  impl_->MakeCurrent();
  const GLubyte* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

void Renderer::Render(const std::vector<View>& views, Image* out) {
  Impl& r = *impl_;
  if (static_cast<int>(views.size()) != r.panels)
    throw std::invalid_argument("Renderer::Render: expected one view per panel");
  r.MakeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  const int nq = r.m->nq;
  for (int p = 0; p < r.panels; ++p) {
    const View& v = views[p];
    if (v.q.size() != nq) throw std::invalid_argument("Renderer::Render: wrong joint count");
    for (int i = 0; i < nq; ++i) r.d->qpos[i] = v.q[i];
    mj_kinematics(r.m, r.d);
    mj_comPos(r.m, r.d);
    mj_camlight(r.m, r.d);  // cameras that track a body
    mjv_updateScene(r.m, r.d, &r.opt, nullptr, &r.cam, mjCAT_ALL, &r.scn);
    if (v.path && v.path->size() >= 2) {
      const float rgba[4] = {1.0f, 0.55f, 0.1f, 0.9f};
      const auto& P = *v.path;
      // At most ~100 segments: skip samples evenly.
      const size_t stride = std::max<size_t>(1, P.size() / 100);
      for (size_t k = 0; k + stride < P.size() && r.scn.ngeom < r.scn.maxgeom; k += stride) {
        mjvGeom* g = r.scn.geoms + r.scn.ngeom++;
        mjv_initGeom(g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
        const Eigen::Vector3d& a = P[k];
        const Eigen::Vector3d& b = P[std::min(k + stride, P.size() - 1)];
        mjv_makeConnector(g, mjGEOM_LINE, 3, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
        g->category = mjCAT_DECOR;
      }
    }
    const mjrRect viewport = {p * r.panel_w, 0, r.panel_w, r.h};
    mjr_render(viewport, &r.scn, &r.con);
    if (!v.label.empty())
      mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, viewport, v.label.c_str(), nullptr, &r.con);
  }
  const int W = width(), H = r.h;
  r.flipped.resize(static_cast<size_t>(W) * H * 3);
  mjr_readPixels(r.flipped.data(), nullptr, {0, 0, W, H}, &r.con);
  out->width = W;
  out->height = H;
  out->rgb.resize(r.flipped.size());
  const size_t row = static_cast<size_t>(W) * 3;
  for (int y = 0; y < H; ++y)  // OpenGL rows are bottom-up
    std::memcpy(out->rgb.data() + y * row, r.flipped.data() + (H - 1 - y) * row, row);
}

void WritePng(const std::string& path, const Image& im) {
  png_image p;
  std::memset(&p, 0, sizeof p);
  p.version = PNG_IMAGE_VERSION;
  p.width = im.width;
  p.height = im.height;
  p.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&p, nullptr, &size, 0, im.rgb.data(), 0, nullptr))
    throw InputError(path + ": PNG encoding failed: " + p.message);
  std::string buf(size, '\0');
  if (!png_image_write_to_memory(&p, buf.data(), &size, 0, im.rgb.data(), 0, nullptr))
    throw InputError(path + ": PNG encoding failed: " + p.message);
  buf.resize(size);
  WriteFileAtomic(path, buf);
}

Image ReadPng(const std::string& path) {
  png_image p;
  std::memset(&p, 0, sizeof p);
  p.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&p, path.c_str()))
    throw InputError(path + ": not a readable PNG: " + p.message);
  p.format = PNG_FORMAT_RGB;
  Image im;
  im.width = p.width;
  im.height = p.height;
  im.rgb.resize(PNG_IMAGE_SIZE(p));
  if (!png_image_finish_read(&p, nullptr, im.rgb.data(), 0, nullptr)) {
    png_image_free(&p);
    throw InputError(path + ": PNG decoding failed: " + p.message);
  }
  return im;
}

}  // namespace stylecost
