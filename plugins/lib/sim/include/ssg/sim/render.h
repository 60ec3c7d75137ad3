#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

struct mjModel_;
struct mjData_;

namespace ssg::sim {

/// What World::RenderRgb does, on any MuJoCo model and data: an RGB image from a free
/// camera at `eye` looking at `target` (world frame, z up), rendered offscreen with
/// MuJoCo's OpenGL renderer in a headless EGL context (Mesa's surfaceless platform, or
/// an EGL device, or the default display; on the CPU through llvmpipe when there is no
/// GPU). Returns width*height*3 bytes, rows top to bottom. One EGL context serves the
/// process (created on first use, guarded by a mutex). MuJoCo's render context (~40-70
/// ms to make on llvmpipe, more than a 640 x 480 frame) is kept from one call to the
/// next and made again only when the model's content (every array, its visual
/// settings) or the image size differs from the previous call's: alternating between
/// two models or two sizes pays it every time. Throws SimError when no EGL display or
/// OpenGL context can be had, or when the size or the camera is invalid.
std::vector<uint8_t> RenderModelRgb(const mjModel_* model, mjData_* data, int width, int height,
                                    const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// Frees the render context kept by RenderModelRgb (and World::RenderRgb) now rather
/// than at exit; the next call makes it again. Thread-safe; a no-op when there is none.
void FreeRenderCache();

}  // namespace ssg::sim
