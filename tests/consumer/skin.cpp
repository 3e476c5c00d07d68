// tests/consumer/skin.cpp — a game that deforms its own mesh on the CPU: the runtime's
// Expresser and RigMap give target weights, mien::deformer applies them to one vertex per
// target; prints how far the AU4 (brow lowerer) vertex moved after a second of anger.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "mien/deformer.hpp"
#include "mien/mien.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::uint64_t> aligned(raw.size() / 8 + 1);
  std::copy(raw.begin(), raw.end(), reinterpret_cast<char*>(aligned.data()));
  const auto bank = mien::Bank::open(aligned.data(), raw.size());
  if (!bank) {
    std::fprintf(stderr, "%s: %s\n", argv[1], bank.error().message);
    return 1;
  }
  const std::string_view names[] = {"AU4", "AU12"};
  const auto map = mien::RigMap::build(bank.value(), names);
  if (!map) {
    std::fprintf(stderr, "rig map: %s\n", map.error().message);
    return 1;
  }
  // Two vertices; target t moves vertex t up by one unit.
  const std::vector<glm::vec3> base = {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f)};
  const std::uint32_t idx[2] = {0, 1};
  const glm::vec3 up[1] = {glm::vec3(0.0f, 1.0f, 0.0f)};
  const mien::MorphTargetView targets[2] = {{{&idx[0], 1}, up, {}}, {{&idx[1], 1}, up, {}}};
  if (const mien::Status s = mien::validate_morph_targets(targets, base.size()); !s) {
    std::fprintf(stderr, "targets: %s\n", s.error().message);
    return 1;
  }
  auto face = mien::Expresser::create(bank.value()).value();
  face.express(mien::Emotion::Anger, 0.9f);
  for (int f = 0; f < 60; ++f) face.update(1.0f / 60.0f);
  float weights[2] = {};
  map->apply(face.weights(), weights);
  std::vector<glm::vec3> out(base.size());
  if (const mien::Status s = mien::deform({base, {}, targets, weights, out, {}}); !s) {
    std::fprintf(stderr, "deform: %s\n", s.error().message);
    return 1;
  }
  std::printf("skin: AU4 vertex up %.2f, AU12 vertex up %.2f\n", double(out[0].y), double(out[1].y));
  return 0;
}
