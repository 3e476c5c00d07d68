// gen/main.cpp — mien-rig-gen: writes the default FACS head as a .glb (the build runs
// it to put default_head.glb in the build tree) — `mien-rig-gen out.glb`.
#include <cstdio>
#include <exception>

#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mien-rig-gen OUT.glb\n");
    return 2;
  }
  try {
    mien::rig::write_glb(mien::rig::default_rig(), argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mien-rig-gen: %s\n", e.what());
    return 1;
  }
  return 0;
}
