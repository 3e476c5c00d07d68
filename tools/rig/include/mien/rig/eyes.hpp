// mien/rig/eyes.hpp — eyeballs for rigs that have none that show: ARKit-style rigs such as
// ICT-FaceKit and Face Cap come with untextured (here skin-coloured) or no eyeballs, so
// their eyes read as holes. find_eyes() places one eyeball per eye socket — from a
// per-rig sidecar `<rig stem>.eyes.json` when there is one, else from the eye-region
// geometry — and add_eyeballs() appends the eyeballs (sclera, iris, pupil) to the Rig and
// makes its eyeLook targets turn them. The renderer then draws them like any other mesh;
// the studio gets the same placement as JSON (eyes_json) and draws spheres in three.js.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "mien/rig/rig.hpp"

namespace mien::rig {

// One eye-look target of a rig and the rotation it gives an eyeball at weight 1:
// yaw turns the front of the eye towards +x (degrees), pitch towards +y.
struct EyeLook {
  std::string target;  // the rig's target name (e.g. "eyeLookOut_L")
  float yaw_deg = 0.0f;
  float pitch_deg = 0.0f;
};

struct Eyeball {
  std::string side;                 // "left" / "right": the subject's side (ARKit's Left / Right)
  glm::vec3 centre{0.0f};           // rig (world) space
  float radius = 0.0f;
  glm::vec3 forward{0.0f, 0.0f, 1.0f};  // where the eye looks at rest (+z, the face's front)
  std::vector<EyeLook> look;        // the eyeLook targets that turn this eye
  // Vertices of the rig's own untextured eye parts (eyeball, cornea, occlusion shell)
  // that lie in this eyeball: add_eyeballs pulls them inside it so they cannot show
  // through (the studio page does the same to its copy of the mesh).
  std::vector<std::uint32_t> covered;
};

struct EyePlacement {
  std::vector<Eyeball> eyes;   // empty: nothing to add
  std::string source;          // how it was found: "sidecar <file>", "fitted to the rig's
                               // untextured eyeball", "from the lids", or why none
  float iris_deg = 23.0f;      // angular radius of the iris seen from the eye's centre
  float pupil_deg = 8.5f;      // angular radius of the pupil
};

// Eye-look rotations at weight 1 (ARKit eyeLookIn/Out, eyeLookUp/Down).
inline constexpr float kEyeLookYawDeg = 25.0f;
inline constexpr float kEyeLookPitchDeg = 20.0f;

// Where a rig's eyeballs go. Order: `sidecar` if given (throws RigError when it cannot be
// read), else `<rig_path stem>.eyes.json` beside rig_path if it exists, else detection:
// each side's eyeBlink target (ARKit names, either spelling) marks the lids; a static,
// near-spherical, single-coloured part of the mesh behind them is the rig's own
// untextured eyeball (the new eyeball covers it), otherwise the eyeball is sized from the
// lid opening. Returns no eyes when the rig has no eyeBlink targets or its eyeballs are
// already coloured (e.g. mien's default head).
//
// Sidecar format: {"eyes": [{"side": "left", "centre": [x, y, z], "radius": r}, ...],
//                  "iris_deg": 23, "pupil_deg": 8.5}   ("eyes": [] turns them off).
EyePlacement find_eyes(const Rig& rig, const std::filesystem::path& rig_path = {},
                       const std::filesystem::path& sidecar = {});

// Appends the eyeballs to `rig` (vertices, normals, colours, triangles), pulls the covered
// vertices inside them, and, for every
// EyeLook, the eyeball's rotation as linear deltas to that target (positions, and normals
// where the target stores normal deltas). Exact at weights 0 and 1 like the default head's
// eye turns.
void add_eyeballs(Rig& rig, const EyePlacement& eyes);

// The placement as JSON for the studio page:
// {"source": ..., "iris_deg": ..., "pupil_deg": ..., "eyes": [{"side", "centre": [3],
//  "radius", "forward": [3], "look": [{"target", "yaw_deg", "pitch_deg"}], "covered": [...]}],
//  "vertex_count": n}   (covered indices are into the rig's vertices, i.e. glTF order)
std::string eyes_json(const EyePlacement& eyes, std::size_t vertex_count = 0);

}  // namespace mien::rig
