// mien/rig/brows.hpp — brows for rigs that have none that show: ARKit-style rigs such as
// ICT-FaceKit and Face Cap carry brow targets (browInnerUp, browDown_L/R,
// browOuterUp_L/R) but, loaded without their textures, a brow-less uniform skin, so brow
// actions (anger's lowered brows, sadness's raised inner brows) are invisible. As
// find_eyes() does for eyes, find_brows() locates each brow from the deltas of the rig's
// own brow targets, and add_brows() darkens the vertex colours of a strip along it; colours
// ride with the vertices, so the painted brows follow every brow target in the renderer
// (and in any viewer that shows vertex colours). glb_with_brows() paints the same strips
// into the rig file's own .glb as COLOR_0, keeping its materials, for the studio page.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "mien/rig/rig.hpp"

namespace mien::rig {

struct Brow {
  std::string side;                  // "left" / "right": the subject's side (ARKit's Left / Right)
  std::vector<glm::vec3> line;       // the brow's centre line, inner end first (rig space, neutral)
  std::vector<float> half_height;    // half its height at each point (thicker at the head)
  std::vector<std::uint32_t> vertices;  // the vertices painted, ascending
  std::vector<float> weights;        // how much of the brow colour each gets (0..1]
  std::vector<std::string> targets;  // the rig's brow targets it was found from
};

struct BrowPlacement {
  std::vector<Brow> brows;           // empty: nothing to paint
  std::string source;                // "from the brow targets", or why none
  glm::vec3 colour{0.16f, 0.10f, 0.07f};  // dark brown, mixed into the skin colour by weight
};

// Where a rig's brows are. For each side, the vertices that the side's browDown (ARKit
// names in either spelling; without it, the side's browOuterUp and browInnerUp) moves by
// at least half its largest motion form the brow region; in ten slices from the
// inner to the outer end, the motion-weighted mean of the region gives the brow's centre
// line, 0.16 x its length tall at the head tapering to 0.09 at the tail. Returns none when
// the rig has no brow targets, when they move nothing, or when the skin over the brow
// region is not one uniform colour (the rig has brows of its own: mien's default head has
// painted brows and no ARKit brow targets).
BrowPlacement find_brows(const Rig& rig);

// Mixes the brow colour into the colours of each brow's vertices by their weights.
void add_brows(Rig& rig, const BrowPlacement& brows);

// The .glb `glb` (the file `rig` was loaded from by load_gltf, unpainted) with the brows
// painted in: each primitive that holds brow vertices gets a COLOR_0 (float RGB), which
// viewers multiply with the primitive's own material (glTF 2.0, 3.9.2: COLOR_0 "acts as an
// additional linear multiplier to base color", i.e. to the base colour factor and texture).
// It is its own colours where the primitive had them; where it had none, the loader's
// colours (load_gltf's skin tone) if its material gives no colour either (no base colour
// texture and a white or no base colour factor: glTF's default), so the studio shows the
// rig in the colours the renderer shows it, else 1 (the material's colour and texture as
// they were); and at each brow vertex that colour mixed towards brows.colour / the
// material's base colour factor by the vertex's weight, as add_brows() mixes it into the
// renderer's colours. (load_gltf reads COLOR_0 under a white base colour as the colour
// itself, so with the skin-tone factor (0.80, 0.64, 0.55) or a white factor with a texture
// the file loads back otherwise than viewers show it: docs/rig.md.) Nothing else in the file changes (nodes, materials, textures, targets,
// animations; the new data is appended to the binary chunk). Returns `glb` unchanged when
// there are no brows, when it is not a .glb whose first buffer is its binary chunk, or
// when its triangle primitives, in the loader's order (the scene's node trees depth first,
// each mesh's primitives in order), do not hold the rig's vertex count; a primitive whose
// own COLOR_0 has alpha (VEC4) is left unpainted.
std::vector<std::uint8_t> glb_with_brows(std::span<const std::uint8_t> glb, const Rig& rig, const BrowPlacement& brows);

}  // namespace mien::rig
