// mien/rig/render.hpp — the software renderer: a rig posed by morph-target weights
// (through the runtime's CPU deformer) drawn with a z-buffer, smooth (per-pixel
// interpolated normal) shading and a camera that frames the face. No GPU, no window.
#pragma once

#include <optional>
#include <span>

#include <glm/vec3.hpp>

#include "mien/rig/image.hpp"
#include "mien/rig/rig.hpp"

namespace mien::rig {

struct Camera {
  glm::vec3 eye{0, 0, 1};
  glm::vec3 target{0, 0, 0};
  glm::vec3 up{0, 1, 0};
  float fov_y_deg = 20.0f;
};

struct RenderOptions {
  int width = 480;
  int height = 480;
  int supersample = 2;                        // NxN samples per pixel (1..4)
  glm::vec3 background{0.93f, 0.93f, 0.95f};  // RGB in [0,1]
  std::optional<Camera> camera;               // default: frame_face(rig)
  float yaw_deg = 0.0f;                       // turn the default camera about the face
};

// A camera in front of the rig (+z), looking at the centre of its bounding box and
// far enough for the head to fill the frame; tall rigs (neck, shoulders) are framed
// from the top so that the face, not the torso, fills it.
Camera frame_face(const Rig& rig, float yaw_deg = 0.0f);

// The rasteriser's work cap: the triangles' screen boxes may cover, in all, at most
// kMaxOverdraw times the frame's samples plus kSamplesPerTriangle per triangle; beyond it
// render and render_mesh throw RigError before drawing anything.
inline constexpr int kMaxOverdraw = 64;
inline constexpr int kSamplesPerTriangle = 16;

// Renders the rig with `weights` (one per target; empty = neutral).
Image render(const Rig& rig, std::span<const float> weights, const RenderOptions& options = {});

// Renders explicit vertex positions and normals over the rig's triangles and colours.
Image render_mesh(const Rig& rig, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                  const RenderOptions& options);

}  // namespace mien::rig
