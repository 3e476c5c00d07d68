// rig_test_util.hpp — helpers shared by the rig tests: dense deltas, landmark lookup
// on the default head by colour and position, temp dirs, GLB container surgery and
// writing (a .glb from JSON text of any nesting).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "mien/rig/rig.hpp"

namespace mien::rig::test {

inline std::vector<glm::vec3> dense_deltas(const Rig& rig, const MorphTarget& t) {
  std::vector<glm::vec3> d(rig.vertex_count(), glm::vec3(0));
  for (std::size_t i = 0; i < t.indices.size(); ++i) d[t.indices[i]] = t.position_deltas[i];
  return d;
}

inline const MorphTarget& target(const Rig& rig, const std::string& name) {
  const int k = rig.target_index(name);
  if (k < 0) throw RigError("test: no target " + name);
  return rig.targets[static_cast<std::size_t>(k)];
}

// Indices of vertices satisfying `pred(position, colour)`.
inline std::vector<std::uint32_t> select(const Rig& rig, const std::function<bool(glm::vec3, glm::vec3)>& pred) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < rig.vertex_count(); ++i)
    if (pred(rig.positions[i], rig.colors[i])) out.push_back(i);
  return out;
}

// Whether vertex i is skin: in the rig's part named "skin", or any vertex of a rig without
// parts. (The default head's mouth interior, gums and tongue have lip-like colours and sit
// near the lips and the nasolabial fold, so selections of skin landmarks exclude them.)
inline bool is_skin(const Rig& rig, std::uint32_t i) {
  if (rig.parts.empty()) return true;
  for (const auto& p : rig.parts)
    if (i >= p.first_vertex && i < p.first_vertex + p.vertex_count) return p.name == "skin";
  return false;
}

// select() over skin vertices only.
inline std::vector<std::uint32_t> select_skin(const Rig& rig, const std::function<bool(glm::vec3, glm::vec3)>& pred) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < rig.vertex_count(); ++i)
    if (is_skin(rig, i) && pred(rig.positions[i], rig.colors[i])) out.push_back(i);
  return out;
}

// Mean displacement of a vertex set under a target at weight 1.
inline glm::vec3 mean_motion(const Rig& rig, const std::string& name, const std::vector<std::uint32_t>& set) {
  const auto d = dense_deltas(rig, target(rig, name));
  glm::vec3 s(0);
  for (auto i : set) s += d[i];
  return set.empty() ? s : s / float(set.size());
}

// A fresh directory per test and process (ctest runs tests in parallel processes).
inline std::filesystem::path temp_dir(const std::string& name) {
  std::string id = name;
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
    id += std::string("_") + info->test_suite_name() + "_" + info->name();
  id += "_" + std::to_string(::getpid());
  auto p = std::filesystem::temp_directory_path() / ("mien_rig_test_" + id);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// Removes its directory when it goes out of scope.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name) : path(temp_dir(name)) {}
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path operator/(const std::string& leaf) const { return path / leaf; }
};

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

inline std::uint32_t le32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
inline void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

struct Glb {
  nlohmann::json json;
  std::vector<std::uint8_t> bin;
};

inline Glb split_glb(const std::vector<std::uint8_t>& b) {
  Glb g;
  const std::uint32_t jl = le32(&b[12]);
  g.json = nlohmann::json::parse(std::string(reinterpret_cast<const char*>(&b[20]), jl));
  const std::size_t off = 20 + jl;
  if (off + 8 <= b.size()) {
    const std::uint32_t bl = le32(&b[off]);
    g.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(off + 8), b.begin() + static_cast<std::ptrdiff_t>(off + 8 + bl));
  }
  return g;
}

// A .glb of JSON text as given (any nesting) and a binary chunk (none when empty).
inline std::vector<std::uint8_t> join_glb_text(std::string js, std::vector<std::uint8_t> bin) {
  while (js.size() % 4) js.push_back(' ');
  while (bin.size() % 4) bin.push_back(0);
  std::vector<std::uint8_t> out = {'g', 'l', 'T', 'F'};
  put32(out, 2);
  put32(out, static_cast<std::uint32_t>(12 + 8 + js.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put32(out, static_cast<std::uint32_t>(js.size()));
  put32(out, 0x4E4F534Au);
  out.insert(out.end(), js.begin(), js.end());
  if (!bin.empty()) {
    put32(out, static_cast<std::uint32_t>(bin.size()));
    put32(out, 0x004E4942u);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

inline std::vector<std::uint8_t> join_glb(const Glb& g) { return join_glb_text(g.json.dump(), g.bin); }

}  // namespace mien::rig::test
