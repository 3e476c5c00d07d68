// mien/rig/gltf.hpp — glTF 2.0 in and out for rigs (through tinygltf): load any
// .gltf/.glb with morph targets as a Rig (node transforms applied, sparse accessors
// expanded, names from mesh.extras.targetNames), and write a Rig as a .glb with sparse
// morph-target accessors and, optionally, morph-weight animations. Every fault in a file
// is a RigError naming the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "mien/rig/rig.hpp"

namespace mien::rig {

// What load_gltf refuses beyond, so that no file, however small, costs unbounded stack,
// time or memory (docs/rig.md, "What the loader refuses").
namespace gltf_limits {
inline constexpr int kJsonDepth = 64;                          // nesting of [ and { in the JSON
inline constexpr int kNodeDepth = 256;                         // levels of the node trees
inline constexpr std::size_t kVertices = std::size_t(1) << 22;   // of the whole rig
inline constexpr std::size_t kTriangles = std::size_t(1) << 23;  // of the whole rig
inline constexpr std::size_t kZeroFilledElements = std::size_t(1) << 24;  // accessors without a bufferView, in all
// Bytes the accessors decode to (as floats: components x 4 bytes an element), in all, each
// mesh instance and each use of a shared accessor counted: what reading the file costs in
// memory, however small its own bytes are (31 targets sharing one 2^22-vertex BYTE accessor
// are 16.8 MB of file and 1.5 GB decoded).
inline constexpr std::size_t kDecodedBytes = std::size_t(512) << 20;
inline constexpr std::uintmax_t kFileBytes = std::uintmax_t(1) << 30;     // the file and each file it names
}  // namespace gltf_limits

// Loads every triangle primitive of the default scene (or of all root nodes when the
// file has no scene) into one Rig in world space. Targets of different meshes are
// merged by name; unnamed targets are called "target<k>". Files whose
// extensionsRequired lists an extension mien cannot decode (e.g. EXT_meshopt_compression)
// are refused with "unsupported required extension". Buffer and image URIs are read only
// inside the file's folder (relative, no "..", no symbolic link out) or as data: URIs; the
// node hierarchy must be disjoint trees; the limits above hold. Never crashes on bad input.
Rig load_gltf(const std::filesystem::path& path);

// One glTF animation of the rig's morph-target weights: a LINEAR sampler whose keys are
// `times` (seconds, >= 0, strictly increasing) and whose values are `weights`, frame-major:
// frame f's weight of rig target t at f * rig.targets.size() + t (glTF 2.0 spec, 3.11
// "Animations": a "weights" channel's output holds input count x morph target count
// values, https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html#animations).
struct MorphAnimation {
  std::string name;
  std::vector<float> times;
  std::vector<float> weights;
};

// The .glb bytes of a rig: one mesh, one primitive with POSITION, NORMAL, COLOR_0 and
// one sparse morph target (POSITION and, where present, NORMAL deltas) per rig target,
// names in mesh.extras.targetNames, and one glTF animation per entry of `animations`, in
// order, each a "weights" channel on the mesh's node (none: the file has no "animations").
// Deterministic: the same rig and animations give the same bytes. Throws RigError (naming
// the animation) for animations on a rig without targets, empty, negative, non-finite or
// not strictly increasing times, a weights count other than times x targets, or
// non-finite weights.
std::vector<std::uint8_t> glb_bytes(const Rig& rig, std::span<const MorphAnimation> animations = {});

// Writes glb_bytes(rig, animations) to `path`; throws RigError when the file cannot be
// written.
void write_glb(const Rig& rig, const std::filesystem::path& path, std::span<const MorphAnimation> animations = {});

// Writes the bytes of a .glb to `path`; throws RigError when the file cannot be written.
void write_glb_bytes(std::span<const std::uint8_t> bytes, const std::filesystem::path& path);

// The user's file with animations added (glb_with_animations).
struct AnimatedFile {
  std::vector<std::uint8_t> glb;
  std::vector<std::string> meshes;  // the meshes animated, as messages name them ("mesh 2 \"head\"")
  std::size_t channels = 0;         // "weights" channels in each added animation (one per node)
};

// The glTF file at `path` (.gltf or .glb) kept whole as a .glb, with `animations`
// appended: every node, mesh, skin, material, texture, image, sampler, camera, scene,
// animation, extra and extension of the file is written back as tinygltf reads it, its
// buffers joined into the .glb's binary chunk (bufferView offsets moved accordingly) and
// its images from URIs or data: URIs moved into bufferViews of that chunk, unchanged.
// `rig` is load_gltf(path), and the animations' weights are over rig.targets (frame f's
// weight of target t at f * rig.targets.size() + t, as for glb_bytes). Each animation gets
// one LINEAR "weights" channel on every node whose mesh has a morph target named like a
// rig target that `driven` marks (driven.size() == rig.targets.size()); its values follow
// that mesh's own targets, by name, so meshes sharing target names (head, teeth, eyes) move
// together. Throws RigError for what load_gltf refuses, an image that cannot be read or
// whose type is not PNG, JPEG, KTX2 or WebP, no mesh to animate, a bad animation (as
// glb_bytes), or a result larger than gltf_limits::kFileBytes (checked before it is built).
AnimatedFile glb_with_animations(const std::filesystem::path& path, const Rig& rig, const std::vector<bool>& driven,
                                 std::span<const MorphAnimation> animations);

}  // namespace mien::rig
