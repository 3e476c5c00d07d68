// gltf_model.hpp — what gltf.cpp shares with gltf_append.cpp (internal to mien::rig):
// the checked tinygltf load, the animation checks of the writer, their error.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include <tiny_gltf.h>

#include "mien/rig/gltf.hpp"

namespace mien::rig::detail {

// Throws RigError "what: msg".
[[noreturn]] inline void fail(const std::string& what, const std::string& msg) { throw RigError(what + ": " + msg); }

// The file as tinygltf reads it, after every check load_gltf makes before it walks the
// scene (size, JSON depth, required extensions, URIs confined to the file's folder,
// disjoint node trees). `keep_images`: images given by a URI or a data: URI keep their
// encoded bytes in Image::image (as_is; nothing is decoded); otherwise no image is read.
tinygltf::Model load_model(const std::filesystem::path& path, bool keep_images);

// Throws RigError (naming `what` and the animation) unless `a` is a playable weights
// animation of `targets` targets (see glb_bytes).
void check_animation(const MorphAnimation& a, std::size_t targets, const std::string& what);

}  // namespace mien::rig::detail
