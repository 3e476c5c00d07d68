// tests/fuzz/fuzz_gltf.cpp — libFuzzer target for the glTF rig loader: any bytes, as a
// .gltf or .glb (the loader tells them apart by the magic), either load as a
// self-consistent rig within the loader's limits or are refused with one RigError line.
// load_gltf reads from a path, so each input is written to a file in a per-process
// folder under the working directory (ctest runs it in the build tree).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "fuzz_check.hpp"
#include "mien/deformer.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/rig.hpp"

namespace {

namespace fs = std::filesystem;
using mien::fuzz::expect;
using mien::fuzz::expect_one_line;

const fs::path& input_path() {
  static const fs::path path = [] {
    const fs::path dir = fs::current_path() / ("fuzz-gltf-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / "input.gltf";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const fs::path& path = input_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) mien::fuzz::broken("could not write the input file");
  }
  mien::rig::Rig rig;
  try {
    rig = mien::rig::load_gltf(path);
  } catch (const mien::rig::RigError& e) {
    expect_one_line(e.what(), "load_gltf");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: load_gltf threw something other than RigError: %s\n", e.what());
    __builtin_trap();
  }
  try {
    mien::rig::check_rig(rig, "fuzz");
  } catch (const mien::rig::RigError& e) {
    std::fprintf(stderr, "fuzz: load_gltf returned an inconsistent rig: %s\n", e.what());
    __builtin_trap();
  }
  expect(rig.vertex_count() <= mien::rig::gltf_limits::kVertices, "a loaded rig is within the vertex limit");
  expect(rig.triangles.size() / 3 <= mien::rig::gltf_limits::kTriangles, "within the triangle limit");
  expect(rig.normals.size() == rig.vertex_count(), "one normal per vertex");
  const auto views = rig.views();
  expect(mien::validate_morph_targets(views, rig.vertex_count()).ok(), "a loaded rig's targets validate");
  return 0;
}
