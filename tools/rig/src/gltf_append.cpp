// gltf_append.cpp — a user's glTF file kept whole with morph-weight animations added
// (glb_with_animations): the file is read with tinygltf (through the loader's checked
// load_model), its buffers are joined into one binary chunk and its images moved into
// it, and the animations are appended as new accessors, bufferViews and animations;
// nothing of the file is rebuilt.
#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>

#include "gltf_model.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/tools/quoted.hpp"

namespace mien::rig {
namespace {

using detail::fail;

std::size_t pad4(std::size_t n) { return (n + 3) / 4 * 4; }

// The image types glTF 2.0 and its ratified texture extensions name (core: PNG, JPEG;
// KHR_texture_basisu: KTX2; EXT_texture_webp: WebP), told by their signatures.
std::string sniff_mime(const std::vector<unsigned char>& b) {
  auto starts = [&](std::initializer_list<unsigned char> sig, std::size_t at = 0) {
    if (b.size() < at + sig.size()) return false;
    return std::equal(sig.begin(), sig.end(), b.begin() + static_cast<std::ptrdiff_t>(at));
  };
  if (starts({0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A})) return "image/png";
  if (starts({0xFF, 0xD8, 0xFF})) return "image/jpeg";
  if (starts({0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB})) return "image/ktx2";
  if (starts({'R', 'I', 'F', 'F'}) && starts({'W', 'E', 'B', 'P'}, 8)) return "image/webp";
  return {};
}

std::string mesh_label(const tinygltf::Model& m, std::size_t i) {
  const std::string& n = m.meshes[i].name;
  return "mesh " + std::to_string(i) + (n.empty() ? std::string() : " " + mien::quoted(n));
}

// A mesh's target names as load_gltf names them: mesh.extras.targetNames, "target<k>"
// where a name is missing or not a string.
std::vector<std::string> target_names(const tinygltf::Mesh& mesh) {
  const std::size_t n = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
  std::vector<std::string> names(n);
  const bool listed = mesh.extras.Has("targetNames") && mesh.extras.Get("targetNames").IsArray();
  for (std::size_t k = 0; k < n; ++k) {
    const bool named = listed && k < mesh.extras.Get("targetNames").ArrayLen() &&
                       mesh.extras.Get("targetNames").Get(static_cast<int>(k)).IsString();
    names[k] = named ? mesh.extras.Get("targetNames").Get(static_cast<int>(k)).Get<std::string>()
                     : "target" + std::to_string(k);
  }
  return names;
}

bool no_image_writer(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) {
  return false;  // every image is in a bufferView: nothing to write beside the .glb
}

}  // namespace

AnimatedFile glb_with_animations(const std::filesystem::path& path, const Rig& rig, const std::vector<bool>& driven,
                                 std::span<const MorphAnimation> animations) {
  const std::string what = path.string();
  const std::size_t T = rig.targets.size();
  if (driven.size() != T)
    fail(what, std::to_string(driven.size()) + " driven flags for " + std::to_string(T) + " targets");
  for (const auto& a : animations) detail::check_animation(a, T, what);
  tinygltf::Model m = detail::load_model(path, true);

  // Which meshes move: those with a driven target; each of their targets' rig index.
  std::vector<std::vector<int>> slots(m.meshes.size());
  std::vector<char> moves(m.meshes.size(), 0);
  for (std::size_t i = 0; i < m.meshes.size(); ++i) {
    for (const std::string& n : target_names(m.meshes[i])) {
      const int t = rig.target_index(n);
      slots[i].push_back(t);
      if (t >= 0 && driven[static_cast<std::size_t>(t)]) moves[i] = 1;
    }
  }
  std::vector<std::pair<int, int>> nodes;  // (node, mesh) to animate, in node order
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const int mesh = m.nodes[n].mesh;
    if (mesh >= 0 && static_cast<std::size_t>(mesh) < m.meshes.size() && moves[static_cast<std::size_t>(mesh)])
      nodes.emplace_back(static_cast<int>(n), mesh);
  }
  if (nodes.empty()) fail(what, "no mesh of the file has a morph target the animations drive");
  std::vector<int> used;  // meshes animated, each once
  for (const auto& [n, mesh] : nodes)
    if (std::find(used.begin(), used.end(), mesh) == used.end()) used.push_back(mesh);

  // The size of the result, before anything is built: the file's buffers and images
  // (each padded), the added times and weights (each padded), the JSON's share left out.
  std::uintmax_t total = 0;
  for (const auto& b : m.buffers) total += pad4(b.data.size());
  for (const auto& im : m.images) total += pad4(im.image.size());
  for (const auto& a : animations) {
    total += pad4(a.times.size() * sizeof(float));
    for (int mesh : used) total += a.times.size() * slots[static_cast<std::size_t>(mesh)].size() * sizeof(float);
  }
  if (total > gltf_limits::kFileBytes)
    fail(what, "the file with its animations would take more than " + std::to_string(gltf_limits::kFileBytes) +
                   " bytes (" + std::to_string(total) + ")");

  // One buffer: the file's buffers one after another, each at a 4-byte boundary (every
  // accessor's own alignment is at most 4 and is kept), then the images, then the animations.
  tinygltf::Buffer bin;
  bin.name = m.buffers.empty() ? std::string() : m.buffers[0].name;
  bin.extras = m.buffers.empty() ? tinygltf::Value() : m.buffers[0].extras;
  bin.data.reserve(static_cast<std::size_t>(total));
  std::vector<std::size_t> start(m.buffers.size());
  for (std::size_t i = 0; i < m.buffers.size(); ++i) {
    bin.data.resize(pad4(bin.data.size()), 0);
    start[i] = bin.data.size();
    bin.data.insert(bin.data.end(), m.buffers[i].data.begin(), m.buffers[i].data.end());
    m.buffers[i].data = {};
  }
  for (auto& bv : m.bufferViews) {
    // load_model's checks and tinygltf's own keep bv.buffer in range
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= start.size())
      fail(what, "bufferView names buffer " + std::to_string(bv.buffer) + ", which does not exist");
    bv.byteOffset += start[static_cast<std::size_t>(bv.buffer)];
    bv.buffer = 0;
  }
  auto view = [&](const void* data, std::size_t bytes) {
    bin.data.resize(pad4(bin.data.size()), 0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = bin.data.size();
    bv.byteLength = bytes;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin.data.insert(bin.data.end(), p, p + bytes);
    m.bufferViews.push_back(bv);
    return static_cast<int>(m.bufferViews.size() - 1);
  };
  for (std::size_t i = 0; i < m.images.size(); ++i) {
    tinygltf::Image& im = m.images[i];
    if (im.bufferView >= 0) continue;
    const std::string label = "image " + std::to_string(i) + (im.uri.empty() ? std::string() : " " + mien::quoted(im.uri));
    if (im.image.empty()) fail(what, label + ": cannot read it (missing file?), so it cannot be kept");
    if (im.mimeType.empty()) im.mimeType = sniff_mime(im.image);
    if (im.mimeType.empty()) fail(what, label + ": not a PNG, JPEG, KTX2 or WebP image");
    im.bufferView = view(im.image.data(), im.image.size());
    im.uri.clear();
    im.image = {};
  }
  m.buffers.clear();
  m.buffers.push_back(std::move(bin));
  tinygltf::Buffer& buf = m.buffers[0];

  auto accessor = [&](const std::vector<float>& v, bool bounds) {
    tinygltf::Accessor a;
    buf.data.resize(pad4(buf.data.size()), 0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = buf.data.size();
    bv.byteLength = v.size() * sizeof(float);
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    buf.data.insert(buf.data.end(), p, p + bv.byteLength);
    m.bufferViews.push_back(bv);
    a.bufferView = static_cast<int>(m.bufferViews.size() - 1);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = v.size();
    if (bounds) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      a.minValues = {*lo};
      a.maxValues = {*hi};
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
  };

  std::vector<float> out;
  for (const auto& a : animations) {
    const std::size_t F = a.times.size();
    tinygltf::Animation anim;
    anim.name = a.name;
    const int input = accessor(a.times, true);
    std::vector<int> output(m.meshes.size(), -1);
    for (int mesh : used) {
      const std::vector<int>& s = slots[static_cast<std::size_t>(mesh)];
      out.assign(F * s.size(), 0.0f);
      for (std::size_t f = 0; f < F; ++f)
        for (std::size_t k = 0; k < s.size(); ++k)
          if (s[k] >= 0) out[f * s.size() + k] = a.weights[f * T + static_cast<std::size_t>(s[k])];
      output[static_cast<std::size_t>(mesh)] = accessor(out, false);
    }
    for (const auto& [node, mesh] : nodes) {
      tinygltf::AnimationSampler sampler;
      sampler.input = input;
      sampler.output = output[static_cast<std::size_t>(mesh)];
      sampler.interpolation = "LINEAR";
      anim.samplers.push_back(sampler);
      tinygltf::AnimationChannel channel;
      channel.sampler = static_cast<int>(anim.samplers.size() - 1);
      channel.target_node = node;
      channel.target_path = "weights";
      anim.channels.push_back(channel);
    }
    m.animations.push_back(std::move(anim));
  }
  buf.data.resize(pad4(buf.data.size()), 0);
  buf.uri.clear();

  std::ostringstream os;
  tinygltf::TinyGLTF gltf;
  gltf.SetImageWriter(no_image_writer, nullptr);
  if (!gltf.WriteGltfSceneToStream(&m, os, false, true)) fail(what, "tinygltf could not write the .glb");
  AnimatedFile r;
  const std::string s = os.str();
  r.glb.assign(s.begin(), s.end());
  for (int mesh : used) r.meshes.push_back(mesh_label(m, static_cast<std::size_t>(mesh)));
  r.channels = nodes.size();
  return r;
}

}  // namespace mien::rig
