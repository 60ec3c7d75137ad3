// World::RenderRgb: MuJoCo 2.2.2's OpenGL renderer, offscreen, in a headless EGL
// context (no window, no X server; on the CPU through Mesa's llvmpipe).
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "ssg/sim/render.h"
#include "ssg/sim/world.h"

namespace ssg::sim {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr int kMaxImageSide = 8192;

std::string EglErrorText() {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "EGL error 0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

bool HasExtension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = extensions; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == extensions || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// The process's EGL display, context and a 1 x 1 pbuffer (MuJoCo renders into its own
// framebuffer object; the pbuffer only makes the context current everywhere, also
// where surfaceless contexts are not supported). Created once, kept until exit:
// tearing EGL down from static destructors races the driver's own.
struct EglState {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
  std::string error;  // why there is none, when display is EGL_NO_DISPLAY
};

// Headless first: Mesa's surfaceless platform, then every EGL device, then whatever
// the default display is (which may need $DISPLAY).
std::vector<EGLDisplay> CandidateDisplays() {
  std::vector<EGLDisplay> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr) {
    if (HasExtension(client, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY) out.push_back(d);
    }
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (query_devices != nullptr && HasExtension(client, "EGL_EXT_platform_device")) {
      EGLDeviceEXT devices[8];
      EGLint count = 0;
      if (query_devices(8, devices, &count) == EGL_TRUE) {
        for (EGLint i = 0; i < count; ++i) {
          EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (d != EGL_NO_DISPLAY) out.push_back(d);
        }
      }
    }
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY) out.push_back(d);
  return out;
}

// Initialises `display` and creates a desktop OpenGL context on it (MuJoCo 2.2.2's
// renderer is fixed-function OpenGL, not GLES). Returns an empty string or the reason.
std::string TryDisplay(EGLDisplay display, EglState* state) {
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) return "eglInitialize: " + EglErrorText();
  const EGLint config_attributes[] = {EGL_RED_SIZE,        8,
                                      EGL_GREEN_SIZE,      8,
                                      EGL_BLUE_SIZE,       8,
                                      EGL_ALPHA_SIZE,      8,
                                      EGL_DEPTH_SIZE,      24,
                                      EGL_STENCIL_SIZE,    8,
                                      EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER,
                                      EGL_SURFACE_TYPE,    EGL_PBUFFER_BIT,
                                      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                      EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &configs) != EGL_TRUE || configs < 1) {
    eglTerminate(display);
    return "no RGBA8 + depth 24 + stencil 8 OpenGL pbuffer configuration";
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    eglTerminate(display);
    return "eglBindAPI(EGL_OPENGL_API): " + EglErrorText();
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    const std::string why = "eglCreateContext: " + EglErrorText();
    eglTerminate(display);
    return why;
  }
  const EGLint pbuffer_attributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
  EGLSurface surface = eglCreatePbufferSurface(display, config, pbuffer_attributes);
  // Without a pbuffer a surfaceless context still works where EGL_KHR_surfaceless_context is.
  if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE) {
    const std::string why = "eglMakeCurrent: " + EglErrorText();
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    eglDestroyContext(display, context);
    eglTerminate(display);
    return why;
  }
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  state->display = display;
  state->context = context;
  state->surface = surface;
  return "";
}

EglState& Egl() {
  static EglState* const state = [] {
    auto* s = new EglState;
    std::string reasons;
    for (EGLDisplay d : CandidateDisplays()) {
      const std::string why = TryDisplay(d, s);
      if (why.empty()) return s;
      reasons += (reasons.empty() ? "" : "; ") + why;
    }
    s->error = reasons.empty() ? "no EGL display at all" : reasons;
    return s;
  }();
  return *state;
}

std::mutex& RenderMutex() {
  static std::mutex* const mu = new std::mutex;
  return *mu;
}

// What a model's render context is made from: its whole buffer (every array), its
// visual and statistics settings, its sizes, and the image size (the offscreen buffer
// is made exactly that size). Content, not the model's address: a world destroyed and
// another built at the same address must not find the first one's meshes and sizes.
struct RenderKey {
  uint64_t hash = 0;
  int nbuffer = -1, ngeom = -1, nbody = -1, nmesh = -1, ntex = -1, nhfield = -1, nskin = -1;
  int width = 0, height = 0;
  bool operator==(const RenderKey& o) const {
    return hash == o.hash && nbuffer == o.nbuffer && ngeom == o.ngeom && nbody == o.nbody &&
           nmesh == o.nmesh && ntex == o.ntex && nhfield == o.nhfield && nskin == o.nskin &&
           width == o.width && height == o.height;
  }
};

// FNV-1a over 64-bit words (then the tail bytes): ~0.1 ms for the cell's model.
uint64_t Hash(const void* bytes, size_t n, uint64_t h) {
  constexpr uint64_t kPrime = 0x100000001b3ULL;
  const auto* p = static_cast<const unsigned char*>(bytes);
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * kPrime;
  }
  for (; i < n; ++i) h = (h ^ p[i]) * kPrime;
  return h;
}

RenderKey KeyOf(const mjModel* m, int width, int height) {
  RenderKey k;
  k.hash = Hash(m->buffer, static_cast<size_t>(m->nbuffer), 0xcbf29ce484222325ULL);
  k.hash = Hash(&m->vis, sizeof(m->vis), k.hash);
  k.hash = Hash(&m->stat, sizeof(m->stat), k.hash);
  k.nbuffer = m->nbuffer;
  k.ngeom = m->ngeom;
  k.nbody = m->nbody;
  k.nmesh = m->nmesh;
  k.ntex = m->ntex;
  k.nhfield = m->nhfield;
  k.nskin = m->nskin;
  k.width = width;
  k.height = height;
  return k;
}

// Scene, render context and the model copy they are made from, kept from one call to
// the next while the model and the image size stay the same (making the context costs
// ~40-70 ms on llvmpipe, more than drawing a frame): rebuilt when either changes. Like
// the EGL context it lives until exit (its GL objects belong to that context, which is
// never torn down); FreeRenderCache() releases it earlier. Guarded by RenderMutex().
struct MujocoRenderState {
  RenderKey key;
  mjModel* model_copy = nullptr;
  mjvScene scene;
  mjrContext context;
  bool scene_made = false;
  bool context_made = false;
  // The EGL context must be current.
  void Free() {
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (model_copy != nullptr) mj_deleteModel(model_copy);
    context_made = scene_made = false;
    model_copy = nullptr;
    key = RenderKey{};
  }
};

MujocoRenderState& RenderCache() {
  static MujocoRenderState* const cache = new MujocoRenderState;
  return *cache;
}

// Makes `r` the render state of `model` at width x height, reusing it when it already is.
void Prepare(const mjModel* model, int width, int height, MujocoRenderState* r) {
  const RenderKey key = KeyOf(model, width, height);
  if (r->model_copy != nullptr && r->key == key) return;
  r->Free();
  // A copy whose offscreen buffer is exactly the image: the render context allocates
  // that buffer (and its multisampled twin), so a model's larger default (the world's
  // is 1920 x 1080) would cost time on every frame.
  r->model_copy = mj_copyModel(nullptr, model);
  r->model_copy->vis.global.offwidth = width;
  r->model_copy->vis.global.offheight = height;
  const mjModel* m = r->model_copy;
  mjv_defaultScene(&r->scene);
  mjv_makeScene(m, &r->scene, 10000);
  r->scene_made = true;
  mjr_defaultContext(&r->context);
  mjr_makeContext(m, &r->context, mjFONTSCALE_100);
  r->context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r->context);
  if (r->context.currentBuffer != mjFB_OFFSCREEN) {
    r->Free();
    throw SimError("RenderRgb: MuJoCo has no offscreen framebuffer in this OpenGL context");
  }
  r->key = key;
}

}  // namespace

std::vector<uint8_t> RenderModelRgb(const mjModel_* model, mjData_* data, int width, int height,
                                    const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  if (model == nullptr || data == nullptr) throw SimError("RenderRgb: no model or data to render");
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide) {
    throw SimError("RenderRgb: image size " + std::to_string(width) + " x " +
                   std::to_string(height) + " px is not in [1, " + std::to_string(kMaxImageSide) +
                   "]");
  }
  const Eigen::Vector3d forward = target - eye;
  const double distance = forward.norm();
  if (!eye.allFinite() || !target.allFinite() || !(distance > 1e-6)) {
    throw SimError("RenderRgb: the camera needs finite eye and target points at least 1 um apart");
  }

  std::lock_guard<std::mutex> lock(RenderMutex());
  EglState& egl = Egl();
  if (egl.display == EGL_NO_DISPLAY) {
    throw SimError("RenderRgb: no EGL display for offscreen rendering (" + egl.error +
                   "); install libegl-mesa0 and libgl1-mesa-dri (scripts/setup-deps.sh)");
  }
  if (eglMakeCurrent(egl.display, egl.surface, egl.surface, egl.context) != EGL_TRUE) {
    throw SimError("RenderRgb: cannot make the EGL context current: " + EglErrorText());
  }
  struct ReleaseCurrent {
    EGLDisplay display;
    ~ReleaseCurrent() { eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }
  } release{egl.display};

  MujocoRenderState& r = RenderCache();
  Prepare(model, width, height, &r);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  const mjModel* m = r.model_copy;

  // MuJoCo's free camera sits at lookat - distance * (cos el cos az, cos el sin az, sin el).
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) camera.lookat[i] = target[i];
  camera.distance = distance;
  camera.azimuth = std::atan2(forward.y(), forward.x()) * kRadToDeg;
  // Straight up or down the view's up vector is undefined.
  camera.elevation = std::clamp(
      std::atan2(forward.z(), std::hypot(forward.x(), forward.y())) * kRadToDeg, -89.9, 89.9);
  mjvOption option;
  mjv_defaultOption(&option);
  mjv_updateScene(m, data, &option, nullptr, &camera, mjCAT_ALL, &r.scene);

  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &r.scene, &r.context);
  std::vector<uint8_t> bottom_up(static_cast<size_t>(width) * height * 3);
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &r.context);
  // OpenGL's rows run bottom to top.
  std::vector<uint8_t> rgb(bottom_up.size());
  const size_t row = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::memcpy(rgb.data() + static_cast<size_t>(y) * row,
                bottom_up.data() + static_cast<size_t>(height - 1 - y) * row, row);
  }
  return rgb;
}

void FreeRenderCache() {
  std::lock_guard<std::mutex> lock(RenderMutex());
  MujocoRenderState& r = RenderCache();
  if (r.model_copy == nullptr) return;
  EglState& egl = Egl();
  // Its GL objects are freed in their own context.
  if (eglMakeCurrent(egl.display, egl.surface, egl.surface, egl.context) != EGL_TRUE) return;
  r.Free();
  eglMakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

std::vector<uint8_t> World::RenderRgb(int width, int height, const Eigen::Vector3d& eye,
                                      const Eigen::Vector3d& target) const {
  return RenderModelRgb(raw_model(), raw_data(), width, height, eye, target);
}

}  // namespace ssg::sim
