// gltf.cpp — glTF 2.0 rig loading and .glb writing through tinygltf (Debian's shared
// libtinygltf already contains the implementation and its stb dependency). The loader
// checks every index and byte range itself, because tinygltf leaves that to the caller.
#include "mien/rig/gltf.hpp"

#include "glb_bytes.hpp"
#include "gltf_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
#include "mien/tools/write_file.hpp"

#include "mien/tools/quoted.hpp"

namespace mien::rig {
namespace {

using Bytes = std::vector<std::uint8_t>;

using detail::fail;

Bytes read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RigError(path.string() + ": cannot open file");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw RigError(path.string() + ": not a regular file");
  if (std::filesystem::file_size(path, ec) > gltf_limits::kFileBytes)
    throw RigError(path.string() + ": larger than " + std::to_string(gltf_limits::kFileBytes) + " bytes");
  Bytes b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return b;
}

using detail::le32;

std::string node_name(const tinygltf::Model& m, int node) {
  const std::string& n = m.nodes[static_cast<std::size_t>(node)].name;
  return "node " + std::to_string(node) + (n.empty() ? std::string() : " " + mien::quoted(n));
}

// Extensions whose presence in extensionsRequired does not stop us reading geometry.
bool extension_supported(const std::string& e) {
  static const std::set<std::string> ok = {
      "KHR_mesh_quantization", "KHR_texture_transform", "KHR_materials_unlit",
      "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_specular",
      "KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_clearcoat",
      "KHR_materials_sheen", "KHR_materials_variants", "KHR_lights_punctual"};
  return ok.count(e) != 0;
}

// Refuses JSON nested deeper than gltf_limits::kJsonDepth: both JSON parsers recurse per
// level, so a deep document (a few hundred KB of '[') would overflow the stack. The scan
// is iterative and counts [ and { outside strings.
void check_json_depth(std::string_view s, const std::string& what) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > gltf_limits::kJsonDepth)
        fail(what, "the glTF JSON nests deeper than " + std::to_string(gltf_limits::kJsonDepth) +
                       " levels of [ and { (at byte " + std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// Reads the JSON part ourselves first so that refusals (required extensions) and
// malformed containers get a clear message before tinygltf sees the file.
void precheck(const Bytes& bytes, bool glb, const std::string& what) {
  std::string json_text;
  if (glb) {
    if (bytes.size() < 20) fail(what, "truncated .glb (" + std::to_string(bytes.size()) + " bytes, header needs 20)");
    const std::uint32_t length = le32(&bytes[8]);
    const std::uint32_t json_len = le32(&bytes[12]);
    if (le32(&bytes[4]) != 2) fail(what, "unsupported glTF binary version " + std::to_string(le32(&bytes[4])));
    if (length > bytes.size())
      fail(what, "truncated .glb: header says " + std::to_string(length) + " bytes, file has " +
                     std::to_string(bytes.size()));
    if (20ull + json_len > length) fail(what, "truncated .glb: JSON chunk runs past the end of the file");
    if (le32(&bytes[16]) != 0x4E4F534Au) fail(what, "malformed .glb: first chunk is not JSON");
    json_text.assign(reinterpret_cast<const char*>(&bytes[20]), json_len);
  } else {
    json_text.assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  check_json_depth(json_text, what);
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) fail(what, "the glTF JSON is malformed (truncated file?)");
  // Child indices as written: tinygltf reads them into an int, so 4294967296 would wrap to
  // 0 and be reported as "node 0 is its own child" (check_node_trees checks the rest).
  if (auto nodes = j.find("nodes"); nodes != j.end() && nodes->is_array())
    for (std::size_t i = 0; i < nodes->size(); ++i) {
      const auto& node = (*nodes)[i];
      if (!node.is_object()) continue;
      const auto children = node.find("children");
      if (children == node.end() || !children->is_array()) continue;
      for (const auto& c : *children) {
        if (!c.is_number_unsigned() || c.get<std::uint64_t>() >= nodes->size())  // (unsigned: not negative)
          fail(what, "node " + std::to_string(i) + ": child node index " +
                         (c.is_number() ? c.dump() : std::string("of type ") + c.type_name()) + " out of range (" +
                         std::to_string(nodes->size()) + " nodes)");
      }
    }
  if (auto it = j.find("extensionsRequired"); it != j.end() && it->is_array())
    for (const auto& e : *it)
      if (e.is_string() && !extension_supported(e.get<std::string>()))
        fail(what, "unsupported required extension " + mien::quoted(e.get<std::string>()) +
                       " (decode the file first, e.g. gltfpack/gltf-transform without it)");
}

// The folder tinygltf may read buffers and images from, through these callbacks (every
// file read tinygltf does goes through FsCallbacks). tinygltf joins each decoded URI to
// the base directory (and then tries it relative to the working directory, which is
// never allowed here); a URI must be relative, without "..", and resolve (symbolic links
// followed) inside the folder, to a regular file of at most gltf_limits::kFileBytes.
struct RigFolder {
  std::string base;                // the base directory as handed to tinygltf
  std::filesystem::path canonical; // the same, canonical
  std::string refused;             // the first refusal, reported by load_gltf
};

bool refuse_uri(RigFolder& f, const std::string& uri, const std::string& why) {
  if (f.refused.empty()) f.refused = "refused buffer/image URI " + mien::quoted(uri) + ": " + why;
  return false;
}

// True when tinygltf's `path` is a file inside the folder; records why not otherwise.
bool confined(const std::string& path, RigFolder& f) {
  namespace fs = std::filesystem;
  const std::string prefix = f.base.empty() || f.base.back() == '/' ? f.base : f.base + "/";
  if (path.compare(0, prefix.size(), prefix) != 0) return false;  // the working-directory fallback
  const std::string uri = path.substr(prefix.size());
  const fs::path u(uri);
  if (uri.empty())
    return refuse_uri(f, uri, "an empty URI (a buffer or image names its file relative to the rig's folder)");
  if (uri.front() == '/' || uri.front() == '\\' || u.has_root_name() || u.is_absolute())
    return refuse_uri(f, uri, "an absolute path (only paths relative to the rig's folder are read)");
  for (const auto& part : u)
    if (part == "..") return refuse_uri(f, uri, "\"..\" leaves the rig's folder " + f.canonical.string());
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::path(path), ec);
  if (ec) return refuse_uri(f, uri, "cannot resolve it (" + ec.message() + ")");
  const auto [r, _] = std::mismatch(f.canonical.begin(), f.canonical.end(), c.begin(), c.end());
  if (r != f.canonical.end())
    return refuse_uri(f, uri, "resolves to " + c.string() + ", outside the rig's folder " + f.canonical.string() +
                                  " (symbolic link?)");
  if (!fs::exists(c, ec)) return false;  // tinygltf reports the missing file by name
  if (!fs::is_regular_file(c, ec)) return refuse_uri(f, uri, "not a regular file");
  if (fs::file_size(c, ec) > gltf_limits::kFileBytes)
    return refuse_uri(f, uri, "larger than " + std::to_string(gltf_limits::kFileBytes) + " bytes");
  return true;
}

bool fs_exists(const std::string& path, void* user) { return confined(path, *static_cast<RigFolder*>(user)); }

std::string fs_expand(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  RigFolder& f = *static_cast<RigFolder*>(user);
  if (!confined(path, f)) {
    if (err) *err += f.refused.empty() ? "cannot read " + path : f.refused;
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (err) *err += "cannot open " + path;
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the loader writes no files";
  return false;
}

bool skip_images(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                 const unsigned char*, int, void*) {
  return true;  // the rig needs geometry only; textures are not decoded
}

// Keeps an image's encoded bytes as they are (no decoding) where the file does not hold
// them in a bufferView already (a URI or a data: URI), for writing them back.
bool keep_encoded_images(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                         const unsigned char* bytes, int size, void*) {
  if (image->bufferView < 0 && size > 0) image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

// Typed access to accessor data with full bounds checking: every byte range is checked
// before anything is allocated. The caller charges each accessor (charge) before it
// reads any of a primitive's, so the budgets hold before the memory is taken.
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& m, const std::string& what) : m_(m), what_(what) {}

  // Float components (normalised integers are mapped per the glTF rules) of an
  // accessor of `ncomp` components per element, sparse substitution applied.
  std::vector<float> floats(int index, int ncomp, const std::string& role) const {
    const tinygltf::Accessor& a = accessor(index, role);
    const int nc = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    if (nc != ncomp)
      fail(what_, role + ": accessor " + std::to_string(index) + " has " + std::to_string(nc) +
                      " components per element, expected " + std::to_string(ncomp));
    if (a.sparse.isSparse && (a.sparse.count < 1 || static_cast<std::size_t>(a.sparse.count) > a.count))
      fail(what_, role + ": sparse count " + std::to_string(a.sparse.count) + " out of range (count " +
                      std::to_string(a.count) + ")");
    const std::size_t sc = a.sparse.isSparse ? static_cast<std::size_t>(a.sparse.count) : 0;
    // ranges first, then budgets, then memory
    std::pair<const std::uint8_t*, std::size_t> data{nullptr, 0}, vals{nullptr, 0};
    if (a.bufferView >= 0) data = span_of(a.bufferView, a.byteOffset, a.count, nc, a.componentType, role);
    if (sc > 0) {
      check_index_type(a.sparse.indices.componentType, role + " sparse indices");
      (void)span_of(a.sparse.indices.bufferView, static_cast<std::size_t>(std::max(0, a.sparse.indices.byteOffset)),
                    sc, 1, a.sparse.indices.componentType, role + " sparse indices");
      vals = span_of(a.sparse.values.bufferView, static_cast<std::size_t>(std::max(0, a.sparse.values.byteOffset)),
                     sc, nc, a.componentType, role + " sparse values");
    }
    std::vector<float> out(a.count * static_cast<std::size_t>(nc), 0.0f);
    if (data.first)
      for (std::size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < nc; ++c)
          out[i * nc + c] = component(data.first + i * data.second, c, a.componentType, a.normalized);
    if (sc > 0) {
      const std::vector<std::uint32_t> idx = sparse_indices(a, sc, role);
      for (std::size_t s = 0; s < sc; ++s) {
        if (idx[s] >= a.count)
          fail(what_, role + ": sparse index " + std::to_string(idx[s]) + " out of range (count " +
                          std::to_string(a.count) + ")");
        for (int c = 0; c < nc; ++c)
          out[idx[s] * nc + c] = component(vals.first + s * vals.second, c, a.componentType, a.normalized);
      }
    }
    for (float f : out)
      if (!std::isfinite(f)) fail(what_, role + ": accessor " + std::to_string(index) + " holds NaN or infinity");
    return out;
  }

  std::vector<std::uint32_t> indices(int index, const std::string& role) const {
    const tinygltf::Accessor& a = accessor(index, role);
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(what_, role + ": index accessor is not SCALAR");
    check_index_type(a.componentType, role);
    std::pair<const std::uint8_t*, std::size_t> data{nullptr, 0};
    if (a.bufferView >= 0) data = span_of(a.bufferView, a.byteOffset, a.count, 1, a.componentType, role);
    std::vector<std::uint32_t> out(a.count);
    if (!data.first) return out;
    for (std::size_t i = 0; i < a.count; ++i) out[i] = uint_at(data.first + i * data.second, a.componentType);
    return out;
  }

  std::size_t count(int index, const std::string& role) const { return accessor(index, role).count; }

  // Checks that an accessor's own data lies inside its view, without reading it.
  void check_range(int index, const std::string& role) const {
    const tinygltf::Accessor& a = accessor(index, role);
    const int nc = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    if (a.bufferView >= 0 && nc > 0) (void)span_of(a.bufferView, a.byteOffset, a.count, nc, a.componentType, role);
  }

  // Charges an accessor's elements to the load's budgets (every read counts, so a mesh
  // instanced by many nodes, or one accessor shared by many targets, is charged each time).
  void charge(int index, const std::string& role) {
    namespace L = gltf_limits;
    const tinygltf::Accessor& a = accessor(index, role);
    if (a.bufferView < 0) {
      if (a.count > L::kZeroFilledElements - zero_filled_)
        fail(what_, role + ": accessor " + std::to_string(index) + " (no bufferView, " + std::to_string(a.count) +
                        " elements) exceeds the budget of " + std::to_string(L::kZeroFilledElements) +
                        " zero-filled accessor elements per file");
      zero_filled_ += a.count;
    }
    const int nc = std::max(1, tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
    // count <= 2^32 (tinygltf's size_t from JSON) and nc <= 16: no overflow in 64 bits
    const std::size_t bytes = a.count * static_cast<std::size_t>(nc) * sizeof(float);
    if (bytes > L::kDecodedBytes - decoded_)
      fail(what_, role + ": accessor " + std::to_string(index) + " (" + std::to_string(a.count) +
                      " elements) would take the data decoded from this file past its budget of " +
                      std::to_string(L::kDecodedBytes >> 20) +
                      " MiB (a mesh instanced or a target shared many times?)");
    decoded_ += bytes;
  }

 private:
  const tinygltf::Accessor& accessor(int index, const std::string& role) const {
    if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size())
      fail(what_, role + ": accessor index " + std::to_string(index) + " out of range (" +
                      std::to_string(m_.accessors.size()) + " accessors)");
    return m_.accessors[static_cast<std::size_t>(index)];
  }

  static int comp_size(int type) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
      case TINYGLTF_COMPONENT_TYPE_SHORT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
      default: return 0;
    }
  }

  // Start pointer and stride of `count` elements in a buffer view, all bytes checked.
  std::pair<const std::uint8_t*, std::size_t> span_of(int view, std::size_t offset, std::size_t count, int nc,
                                                      int ctype, const std::string& role) const {
    const int cs = comp_size(ctype);
    if (cs == 0) fail(what_, role + ": unsupported component type " + std::to_string(ctype));
    if (view < 0 || static_cast<std::size_t>(view) >= m_.bufferViews.size())
      fail(what_, role + ": bufferView " + std::to_string(view) + " out of range");
    const tinygltf::BufferView& bv = m_.bufferViews[static_cast<std::size_t>(view)];
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m_.buffers.size())
      fail(what_, role + ": buffer " + std::to_string(bv.buffer) + " missing");
    const tinygltf::Buffer& buf = m_.buffers[static_cast<std::size_t>(bv.buffer)];
    if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
      fail(what_, role + ": bufferView " + std::to_string(view) + " runs past the end of buffer " +
                      std::to_string(bv.buffer) + " (" + std::to_string(buf.data.size()) +
                      " bytes; missing or short buffer?)");
    const std::size_t elem = static_cast<std::size_t>(cs) * static_cast<std::size_t>(nc);
    const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
    // overflow-safe form of offset + (count - 1) * stride + elem > byteLength
    if (count > 0 && (offset > bv.byteLength || elem > bv.byteLength - offset ||
                      (count - 1) > (bv.byteLength - offset - elem) / stride))
      fail(what_, role + ": accessor data (" + std::to_string(count) + " elements) runs past the end of bufferView " +
                      std::to_string(view));
    return {buf.data.data() + bv.byteOffset + offset, stride};
  }

  static float component(const std::uint8_t* p, int c, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p + 4 * c, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const auto v = static_cast<std::int8_t>(p[c]);
        return normalized ? std::max(v / 127.0f, -1.0f) : float(v);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[c] / 255.0f : float(p[c]);
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t v;
        std::memcpy(&v, p + 2 * c, 2);
        return normalized ? std::max(v / 32767.0f, -1.0f) : float(v);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p + 2 * c, 2);
        return normalized ? v / 65535.0f : float(v);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v;
        std::memcpy(&v, p + 4 * c, 4);
        return float(v);
      }
      default: return 0.0f;
    }
  }

  void check_index_type(int type, const std::string& role) const {
    if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(what_, role + ": indices must be unsigned byte, short or int");
  }

  // The component type was checked by check_index_type.
  static std::uint32_t uint_at(const std::uint8_t* p, int type) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      default: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
    }
  }

  std::vector<std::uint32_t> sparse_indices(const tinygltf::Accessor& a, std::size_t sc,
                                            const std::string& role) const {
    const int t = a.sparse.indices.componentType;
    const auto [base, stride] = span_of(a.sparse.indices.bufferView,
                                        static_cast<std::size_t>(std::max(0, a.sparse.indices.byteOffset)),
                                        sc, 1, t, role + " sparse indices");
    std::vector<std::uint32_t> out(sc);
    for (std::size_t i = 0; i < sc; ++i) out[i] = uint_at(base + i * stride, t);
    return out;
  }

  const tinygltf::Model& m_;
  const std::string& what_;
  std::size_t zero_filled_ = 0, decoded_ = 0;
};

// glTF's node hierarchy is a set of disjoint strict trees: every node has at most one
// parent and no node is its own ancestor. Checked over all nodes in O(nodes + children)
// before any walk, so a file cannot make the walk revisit (a DAG: 2^depth paths) or loop.
void check_node_trees(const tinygltf::Model& m, const std::string& what) {
  const std::size_t n = m.nodes.size();
  std::vector<int> parent(n, -1);
  for (std::size_t p = 0; p < n; ++p)
    for (int c : m.nodes[p].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n)
        fail(what, node_name(m, static_cast<int>(p)) + ": child node index " + std::to_string(c) + " out of range");
      const auto ci = static_cast<std::size_t>(c);
      if (ci == p) fail(what, node_name(m, c) + " is its own child; glTF nodes form disjoint trees");
      if (parent[ci] == static_cast<int>(p))
        fail(what, node_name(m, c) + " is listed twice among the children of node " + std::to_string(p) +
                       "; glTF nodes form disjoint trees");
      if (parent[ci] >= 0)
        fail(what, node_name(m, c) + " has two parents (" + std::to_string(parent[ci]) + " and " + std::to_string(p) +
                       "); glTF nodes form disjoint trees");
      parent[ci] = static_cast<int>(p);
    }
  // with one parent each, a cycle is a parent chain that comes back: 0 unseen, 1 on the
  // chain being followed, 2 known to end at a root
  std::vector<char> state(n, 0);
  std::vector<std::size_t> chain;
  for (std::size_t i = 0; i < n; ++i) {
    chain.clear();
    std::size_t k = i;
    while (state[k] == 0) {
      state[k] = 1;
      chain.push_back(k);
      if (parent[k] < 0) break;
      k = static_cast<std::size_t>(parent[k]);
    }
    if (state[k] == 1 && parent[k] >= 0)
      fail(what, node_name(m, static_cast<int>(k)) + " is its own ancestor (a cycle of parents); glTF nodes form " +
                     "disjoint trees");
    for (std::size_t c : chain) state[c] = 2;
  }
}

glm::mat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(n.matrix[static_cast<std::size_t>(i)]);
    return m;
  }
  glm::mat4 t(1.0f), r(1.0f), s(1.0f);
  if (n.translation.size() == 3)
    t[3] = glm::vec4(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]), 1.0f);
  if (n.rotation.size() == 4) {
    const glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
    r = glm::mat4_cast(glm::normalize(q));
  }
  if (n.scale.size() == 3) {
    s[0][0] = float(n.scale[0]);
    s[1][1] = float(n.scale[1]);
    s[2][2] = float(n.scale[2]);
  }
  return t * r * s;
}

struct Loader {
  const tinygltf::Model& m;
  const std::string& what;
  AccessorReader rd{m, what};
  Rig rig;
  std::map<std::string, std::size_t> target_by_name;
  bool any_normal_deltas = false;

  std::vector<char> visited = std::vector<char>(m.nodes.size(), 0);

  // Walks one tree (check_node_trees has made sure the nodes form disjoint trees, so
  // each node is visited at most once however the scene lists its roots).
  void visit(int node, const glm::mat4& parent, int depth) {
    if (node < 0 || static_cast<std::size_t>(node) >= m.nodes.size())
      fail(what, "node index " + std::to_string(node) + " out of range");
    if (depth > gltf_limits::kNodeDepth)
      fail(what, "node hierarchy deeper than " + std::to_string(gltf_limits::kNodeDepth) + " levels");
    char& seen = visited[static_cast<std::size_t>(node)];
    if (seen)
      fail(what, node_name(m, node) + " is reached twice from the scene (listed twice in scene.nodes, or " +
                     "also under another root); glTF nodes form disjoint trees");
    seen = 1;
    const tinygltf::Node& n = m.nodes[static_cast<std::size_t>(node)];
    const glm::mat4 world = parent * local_matrix(n);
    if (n.mesh >= 0) add_mesh(n.mesh, world);
    for (int c : n.children) visit(c, world, depth + 1);
  }

  glm::vec3 base_color(int material) const {
    if (material < 0 || static_cast<std::size_t>(material) >= m.materials.size()) return kUncolouredSkin;
    const auto& f = m.materials[static_cast<std::size_t>(material)].pbrMetallicRoughness.baseColorFactor;
    if (f.size() < 3) return kUncolouredSkin;
    const glm::vec3 c{float(f[0]), float(f[1]), float(f[2])};
    return white_factor(c) ? kUncolouredSkin : glm::clamp(c, 0.0f, 1.0f);
  }

  void add_mesh(int mesh_index, const glm::mat4& world) {
    if (static_cast<std::size_t>(mesh_index) >= m.meshes.size())
      fail(what, "mesh index " + std::to_string(mesh_index) + " out of range");
    const tinygltf::Mesh& mesh = m.meshes[static_cast<std::size_t>(mesh_index)];
    const std::string mname =
        mesh.name.empty() ? "mesh " + std::to_string(mesh_index) : "mesh " + mien::quoted(mesh.name);
    std::vector<std::string> names;
    if (mesh.extras.Has("targetNames")) {
      const auto& tn = mesh.extras.Get("targetNames");
      if (tn.IsArray())
        for (std::size_t i = 0; i < tn.ArrayLen(); ++i)
          names.push_back(tn.Get(static_cast<int>(i)).IsString() ? tn.Get(static_cast<int>(i)).Get<std::string>()
                                                                 : "target" + std::to_string(i));
    }
    std::size_t ntargets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
      if (mesh.primitives[p].targets.size() != ntargets)
        fail(what, mname + ": primitive " + std::to_string(p) + " has " +
                       std::to_string(mesh.primitives[p].targets.size()) + " morph targets, primitive 0 has " +
                       std::to_string(ntargets) + " (target count mismatch)");
    if (!names.empty() && names.size() != ntargets)
      fail(what, mname + ": extras.targetNames lists " + std::to_string(names.size()) + " names for " +
                     std::to_string(ntargets) + " morph targets (target count mismatch)");
    if (!mesh.weights.empty() && mesh.weights.size() != ntargets)
      fail(what, mname + ": " + std::to_string(mesh.weights.size()) + " default weights for " +
                     std::to_string(ntargets) + " morph targets (target count mismatch)");
    for (std::size_t k = names.size(); k < ntargets; ++k) names.push_back("target" + std::to_string(k));

    std::vector<std::size_t> slot(ntargets);
    for (std::size_t k = 0; k < ntargets; ++k) {
      auto [it, inserted] = target_by_name.emplace(names[k], rig.targets.size());
      if (inserted) {
        rig.targets.push_back(MorphTarget{names[k], {}, {}, {}});
      }
      slot[k] = it->second;
    }

    const glm::mat3 lin(world);
    const glm::mat3 nmat = glm::inverseTranspose(lin);
    const bool flip = glm::determinant(lin) < 0.0f;
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      const std::string pname = mname + " primitive " + std::to_string(p);
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN)
        continue;  // points and lines are no part of a face
      auto pit = prim.attributes.find("POSITION");
      if (pit == prim.attributes.end()) fail(what, pname + ": no POSITION attribute");
      const std::size_t nv = rd.count(pit->second, pname + " POSITION");
      rd.check_range(pit->second, pname + " POSITION");
      if (nv > gltf_limits::kVertices - rig.positions.size())
        fail(what, pname + ": POSITION has " + std::to_string(nv) + " vertices; the rig would exceed " +
                       std::to_string(gltf_limits::kVertices) + " vertices");
      // every other vertex attribute must match POSITION; checked before it is read
      auto same_count = [&](int acc, const std::string& role) {
        if (rd.count(acc, role) != nv)
          fail(what, role + ": " + std::to_string(rd.count(acc, role)) + " elements for " + std::to_string(nv) +
                         " vertices (counts differ from POSITION)");
      };
      if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end())
        same_count(it->second, pname + " NORMAL");
      if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end())
        same_count(it->second, pname + " COLOR_0");
      for (std::size_t k = 0; k < ntargets; ++k)
        for (const auto& [attr, acc] : prim.targets[k])
          if (attr == "POSITION" || attr == "NORMAL")
            same_count(acc, pname + " target " + std::to_string(k) + " (" + mien::quoted(names[k]) + ") " + attr);
      const std::size_t nidx = prim.indices >= 0 ? rd.count(prim.indices, pname + " indices") : nv;
      const std::size_t ntris = mode == TINYGLTF_MODE_TRIANGLES ? nidx / 3 : (nidx >= 2 ? nidx - 2 : 0);
      if (ntris > gltf_limits::kTriangles - rig.triangles.size() / 3)
        fail(what, pname + ": " + std::to_string(ntris) + " triangles; the rig would exceed " +
                       std::to_string(gltf_limits::kTriangles) + " triangles");
      // charge everything this primitive reads before reading any of it
      rd.charge(pit->second, pname + " POSITION");
      for (const char* attr : {"NORMAL", "COLOR_0"})
        if (auto it = prim.attributes.find(attr); it != prim.attributes.end())
          rd.charge(it->second, pname + " " + attr);
      for (std::size_t k = 0; k < ntargets; ++k)
        for (const auto& [attr, acc] : prim.targets[k])
          if (attr == "POSITION" || attr == "NORMAL")
            rd.charge(acc, pname + " target " + std::to_string(k) + " " + attr);
      if (prim.indices >= 0) rd.charge(prim.indices, pname + " indices");
      const std::vector<float> pos = rd.floats(pit->second, 3, pname + " POSITION");
      const std::uint32_t first = static_cast<std::uint32_t>(rig.positions.size());

      std::vector<std::uint32_t> idx;
      if (prim.indices >= 0) idx = rd.indices(prim.indices, pname + " indices");
      else {
        idx.resize(nv);
        for (std::size_t i = 0; i < nv; ++i) idx[i] = static_cast<std::uint32_t>(i);
      }
      for (auto i : idx)
        if (i >= nv)
          fail(what, pname + ": vertex index " + std::to_string(i) + " out of range (" + std::to_string(nv) +
                         " vertices)");
      std::vector<std::uint32_t> tris;
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        tris.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(idx.size() / 3 * 3));
      } else {
        for (std::size_t i = 2; i < idx.size(); ++i) {
          if (mode == TINYGLTF_MODE_TRIANGLE_FAN) tris.insert(tris.end(), {idx[0], idx[i - 1], idx[i]});
          else if (i % 2 == 0) tris.insert(tris.end(), {idx[i - 2], idx[i - 1], idx[i]});
          else tris.insert(tris.end(), {idx[i - 1], idx[i - 2], idx[i]});
        }
      }
      for (std::size_t t = 0; t < tris.size(); t += 3) {
        if (flip) std::swap(tris[t + 1], tris[t + 2]);
        for (int c = 0; c < 3; ++c) rig.triangles.push_back(first + tris[t + static_cast<std::size_t>(c)]);
      }

      std::vector<glm::vec3> wp(nv);
      for (std::size_t i = 0; i < nv; ++i)
        wp[i] = glm::vec3(world * glm::vec4(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1.0f));
      std::vector<glm::vec3> wn, wn_src;  // world normals; normals as stored
      if (auto nit = prim.attributes.find("NORMAL"); nit != prim.attributes.end()) {
        const std::vector<float> nrm = rd.floats(nit->second, 3, pname + " NORMAL");
        if (nrm.size() != pos.size()) fail(what, pname + ": NORMAL and POSITION counts differ");
        wn.resize(nv);
        wn_src.resize(nv);
        for (std::size_t i = 0; i < nv; ++i) {
          wn_src[i] = glm::vec3(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
          const glm::vec3 v = nmat * wn_src[i];
          const float l = glm::length(v);
          wn[i] = l > 1e-20f ? v / l : glm::vec3(0, 0, 1);
        }
      } else {
        std::vector<std::uint32_t> local(tris.begin(), tris.end());
        wn = smooth_normals(wp, local);
      }
      glm::vec3 col = base_color(prim.material);
      std::vector<glm::vec3> wc(nv, col);
      if (auto cit = prim.attributes.find("COLOR_0"); cit != prim.attributes.end()) {
        (void)rd.count(cit->second, pname + " COLOR_0");  // index checked before use
        const auto& ca = m.accessors[static_cast<std::size_t>(cit->second)];
        const int nc = ca.type == TINYGLTF_TYPE_VEC4 ? 4 : 3;
        const std::vector<float> c = rd.floats(cit->second, nc, pname + " COLOR_0");
        if (c.size() / static_cast<std::size_t>(nc) != nv) fail(what, pname + ": COLOR_0 and POSITION counts differ");
        const bool white_material = prim.material < 0 || base_color(prim.material) == kUncolouredSkin;
        for (std::size_t i = 0; i < nv; ++i) {
          const glm::vec3 v(c[nc * i], c[nc * i + 1], c[nc * i + 2]);
          wc[i] = glm::clamp(white_material ? v : v * col, 0.0f, 1.0f);
        }
      }
      rig.positions.insert(rig.positions.end(), wp.begin(), wp.end());
      rig.normals.insert(rig.normals.end(), wn.begin(), wn.end());
      rig.colors.insert(rig.colors.end(), wc.begin(), wc.end());

      for (std::size_t k = 0; k < ntargets; ++k) {
        const auto& tgt = prim.targets[k];
        const std::string tname = pname + " target " + std::to_string(k) + " (" + mien::quoted(names[k]) + ")";
        std::vector<float> dp(pos.size(), 0.0f), dn;
        if (auto it = tgt.find("POSITION"); it != tgt.end()) {
          dp = rd.floats(it->second, 3, tname + " POSITION");
          if (dp.size() != pos.size())
            fail(what, tname + ": " + std::to_string(dp.size() / 3) + " position deltas for " + std::to_string(nv) +
                           " vertices");
        }
        if (auto it = tgt.find("NORMAL"); it != tgt.end()) {
          dn = rd.floats(it->second, 3, tname + " NORMAL");
          if (dn.size() != pos.size())
            fail(what, tname + ": " + std::to_string(dn.size() / 3) + " normal deltas for " + std::to_string(nv) +
                           " vertices");
          any_normal_deltas = true;
        }
        MorphTarget& mt = rig.targets[slot[k]];
        for (std::size_t i = 0; i < nv; ++i) {
          const glm::vec3 d(dp[3 * i], dp[3 * i + 1], dp[3 * i + 2]);
          const glm::vec3 e = dn.empty() ? glm::vec3(0.0f) : glm::vec3(dn[3 * i], dn[3 * i + 1], dn[3 * i + 2]);
          if (d == glm::vec3(0.0f) && e == glm::vec3(0.0f)) continue;
          mt.indices.push_back(first + static_cast<std::uint32_t>(i));
          mt.position_deltas.push_back(lin * d);
          // normals transform with the inverse transpose and are renormalised, so a
          // normal delta becomes the change of the transformed unit normal
          if (e == glm::vec3(0.0f) || wn_src.empty()) {
            mt.normal_deltas.push_back(glm::vec3(0.0f));
          } else {
            const glm::vec3 n0 = nmat * wn_src[i];
            const glm::vec3 n1 = nmat * (wn_src[i] + e);
            const float l0 = glm::length(n0), l1 = glm::length(n1);
            mt.normal_deltas.push_back(l0 > 1e-20f && l1 > 1e-20f ? n1 / l1 - n0 / l0 : glm::vec3(0.0f));
          }
        }
      }
    }
  }
};

}  // namespace

tinygltf::Model detail::load_model(const std::filesystem::path& path, bool keep_images) {
  const std::string what = path.string();
  const Bytes bytes = read_all(path);
  if (bytes.empty()) fail(what, "empty file");
  const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const std::string ext = path.extension().string();
  if (!glb && (ext == ".glb" || ext == ".GLB")) fail(what, "not a binary glTF file (bad magic)");
  precheck(bytes, glb, what);

  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(keep_images ? keep_encoded_images : skip_images, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::string base_dir = path.has_parent_path() ? path.parent_path().string() : ".";
  RigFolder folder{base_dir, {}, {}};
  {
    std::error_code ec;
    folder.canonical = std::filesystem::weakly_canonical(base_dir, ec);
    if (ec) fail(what, "cannot resolve the rig's folder (" + ec.message() + ")");
  }
  gltf.SetFsCallbacks(tinygltf::FsCallbacks{fs_exists, fs_expand, fs_read, fs_write, &folder});
  const bool ok = glb ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                  static_cast<unsigned int>(bytes.size()), base_dir)
                      : gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                 static_cast<unsigned int>(bytes.size()), base_dir);
  if (!folder.refused.empty()) fail(what, folder.refused);  // even where tinygltf only warned (images)
  if (!ok) {
    // tinygltf's message quotes the file's own text (a URI, a name), control bytes and
    // all: one printable line of it, cut at 200 characters (fuzz_gltf found a carriage
    // return inside a data URI quoted back whole)
    std::string e = err.empty() ? warn : err;
    std::replace(e.begin(), e.end(), '\n', ' ');
    while (!e.empty() && e.back() == ' ') e.pop_back();
    fail(what, "glTF load failed: tinygltf says " + (e.empty() ? std::string("nothing") : mien::quoted(e, 200)));
  }
  check_node_trees(model, what);
  return model;
}

Rig load_gltf(const std::filesystem::path& path) {
  const std::string what = path.string();
  const tinygltf::Model model = detail::load_model(path, false);
  Loader ld{model, what, AccessorReader{model, what}, {}, {}, false};
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && static_cast<std::size_t>(model.defaultScene) < model.scenes.size()
                      ? model.defaultScene
                      : 0;
    roots = model.scenes[static_cast<std::size_t>(s)].nodes;
  } else {
    std::vector<char> child(model.nodes.size(), 0);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && static_cast<std::size_t>(c) < child.size()) child[static_cast<std::size_t>(c)] = 1;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  for (int r : roots) ld.visit(r, glm::mat4(1.0f), 0);
  if (ld.rig.positions.empty()) fail(what, "no triangle mesh in the scene");
  if (!ld.any_normal_deltas)
    for (auto& t : ld.rig.targets) t.normal_deltas.clear();
  ld.rig.name = path.filename().string();
  check_rig(ld.rig, what);
  return std::move(ld.rig);
}

namespace {

struct GlbBuilder {
  tinygltf::Model m;
  tinygltf::Buffer buf;

  int view(const void* data, std::size_t bytes, int target) {
    while (buf.data.size() % 4) buf.data.push_back(0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = buf.data.size();
    bv.byteLength = bytes;
    bv.target = target;
    const auto* p = static_cast<const std::uint8_t*>(data);
    buf.data.insert(buf.data.end(), p, p + bytes);
    m.bufferViews.push_back(bv);
    return static_cast<int>(m.bufferViews.size() - 1);
  }

  int vec3_accessor(const std::vector<glm::vec3>& v, bool minmax, int target = TINYGLTF_TARGET_ARRAY_BUFFER) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(glm::vec3), target);
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = v.size();
    if (minmax) set_minmax(a, v, false);
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
  }

  static void set_minmax(tinygltf::Accessor& a, const std::vector<glm::vec3>& v, bool include_zero) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    if (include_zero) lo = hi = glm::vec3(0.0f);
    for (const auto& p : v) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    a.minValues = {lo.x, lo.y, lo.z};
    a.maxValues = {hi.x, hi.y, hi.z};
  }

  // A morph-target accessor with only the moved vertices stored (glTF sparse accessor).
  int sparse_accessor(std::size_t count, int indices_view, std::size_t nidx, const std::vector<glm::vec3>& values,
                      bool minmax) {
    tinygltf::Accessor a;
    a.bufferView = -1;
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = count;
    if (minmax) set_minmax(a, values, nidx < count);
    if (nidx > 0) {
      a.sparse.isSparse = true;
      a.sparse.count = static_cast<int>(nidx);
      a.sparse.indices.bufferView = indices_view;
      a.sparse.indices.byteOffset = 0;
      a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      a.sparse.values.bufferView = view(values.data(), values.size() * sizeof(glm::vec3), 0);
      a.sparse.values.byteOffset = 0;
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
  }

  // A SCALAR float accessor (animation sampler input or output: no bufferView target);
  // `minmax` for the input, where glTF requires the bounds.
  int scalar_accessor(const std::vector<float>& v, bool minmax) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(float), 0);
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = v.size();
    if (minmax) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      a.minValues = {*lo};
      a.maxValues = {*hi};
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
  }
};

}  // namespace

// Throws RigError unless `a` is a playable weights animation of a rig with `targets` targets.
void detail::check_animation(const MorphAnimation& a, std::size_t targets, const std::string& what) {
  const std::string name = what + ": animation " + mien::quoted(a.name);
  if (targets == 0) fail(name, "the rig has no morph targets to animate");
  if (a.times.empty()) fail(name, "no keyframe times");
  for (std::size_t i = 0; i < a.times.size(); ++i) {
    if (!std::isfinite(a.times[i]) || a.times[i] < 0.0f)
      fail(name, "keyframe time " + std::to_string(i) + " is negative or not finite");
    if (i > 0 && !(a.times[i] > a.times[i - 1]))
      fail(name, "keyframe times do not strictly increase at " + std::to_string(i));
  }
  if (a.weights.size() != a.times.size() * targets)
    fail(name, std::to_string(a.weights.size()) + " weights for " + std::to_string(a.times.size()) + " times x " +
                   std::to_string(targets) + " targets");
  for (float w : a.weights)
    if (!std::isfinite(w)) fail(name, "a weight is NaN or infinite");
}

std::vector<std::uint8_t> glb_bytes(const Rig& rig, std::span<const MorphAnimation> animations) {
  check_rig(rig, rig.name);
  for (const auto& a : animations) detail::check_animation(a, rig.targets.size(), rig.name);
  GlbBuilder b;
  b.m.asset.version = "2.0";
  b.m.asset.generator = "mien rig toolkit";
  // One primitive per part (the whole mesh as "skin" when the rig has no parts), each
  // with its own vertex range, indices relative to it, sparse targets over it and its
  // material; all primitives carry every target, as glTF requires.
  std::vector<RigPart> parts = rig.parts;
  if (parts.empty())
    parts.push_back(RigPart{"skin", 0, static_cast<std::uint32_t>(rig.positions.size()), 0,
                            static_cast<std::uint32_t>(rig.triangles.size()), glm::vec3(1.0f), 0.6f});
  tinygltf::Mesh mesh;
  mesh.name = rig.name;
  std::vector<tinygltf::Value> names;
  for (const auto& t : rig.targets) {
    names.emplace_back(t.name);
    mesh.weights.push_back(0.0);
  }
  for (std::size_t pi = 0; pi < parts.size(); ++pi) {
    const RigPart& part = parts[pi];
    const std::uint32_t v0 = part.first_vertex, v1 = part.first_vertex + part.vertex_count;
    auto slice = [&](const std::vector<glm::vec3>& v) {
      return std::vector<glm::vec3>(v.begin() + v0, v.begin() + v1);
    };
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = static_cast<int>(pi);
    prim.attributes["POSITION"] = b.vec3_accessor(slice(rig.positions), true);
    prim.attributes["NORMAL"] = b.vec3_accessor(slice(rig.normals), false);
    prim.attributes["COLOR_0"] = b.vec3_accessor(slice(rig.colors), false);
    {
      std::vector<std::uint32_t> idx(rig.triangles.begin() + part.first_index,
                                     rig.triangles.begin() + part.first_index + part.index_count);
      for (auto& i : idx) i -= v0;
      tinygltf::Accessor a;
      a.bufferView = b.view(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      a.byteOffset = 0;
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      a.type = TINYGLTF_TYPE_SCALAR;
      a.count = idx.size();
      b.m.accessors.push_back(a);
      prim.indices = static_cast<int>(b.m.accessors.size() - 1);
    }
    for (const auto& t : rig.targets) {
      // the target's entries inside this part (indices ascend)
      const auto lo = std::lower_bound(t.indices.begin(), t.indices.end(), v0);
      const auto hi = std::lower_bound(lo, t.indices.end(), v1);
      const auto k0 = static_cast<std::size_t>(lo - t.indices.begin()), k1 = static_cast<std::size_t>(hi - t.indices.begin());
      std::vector<std::uint32_t> local(lo, hi);
      for (auto& i : local) i -= v0;
      std::map<std::string, int> attrs;
      const int iv = local.empty() ? -1 : b.view(local.data(), local.size() * 4, 0);
      const std::vector<glm::vec3> dp(t.position_deltas.begin() + static_cast<std::ptrdiff_t>(k0),
                                      t.position_deltas.begin() + static_cast<std::ptrdiff_t>(k1));
      attrs["POSITION"] = b.sparse_accessor(part.vertex_count, iv, local.size(), dp, true);
      if (!t.normal_deltas.empty()) {
        const std::vector<glm::vec3> dn(t.normal_deltas.begin() + static_cast<std::ptrdiff_t>(k0),
                                        t.normal_deltas.begin() + static_cast<std::ptrdiff_t>(k1));
        attrs["NORMAL"] = b.sparse_accessor(part.vertex_count, iv, local.size(), dn, false);
      }
      prim.targets.push_back(attrs);
    }
    mesh.primitives.push_back(prim);

    tinygltf::Material mat;
    mat.name = part.name;
    mat.pbrMetallicRoughness.baseColorFactor = {part.base_color.r, part.base_color.g, part.base_color.b, 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = part.roughness;
    b.m.materials.push_back(mat);
  }
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(names);
  mesh.extras = tinygltf::Value(extras);
  b.m.meshes.push_back(mesh);

  tinygltf::Node node;
  node.name = rig.name;
  node.mesh = 0;
  b.m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.name = "mien";
  scene.nodes = {0};
  b.m.scenes.push_back(scene);
  b.m.defaultScene = 0;
  for (const auto& a : animations) {
    tinygltf::AnimationSampler sampler;
    sampler.input = b.scalar_accessor(a.times, true);
    sampler.output = b.scalar_accessor(a.weights, false);
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    tinygltf::Animation anim;
    anim.name = a.name;
    anim.samplers.push_back(sampler);
    anim.channels.push_back(channel);
    b.m.animations.push_back(anim);
  }
  b.buf.name = "geometry";
  while (b.buf.data.size() % 4) b.buf.data.push_back(0);
  b.m.buffers.push_back(b.buf);

  std::ostringstream os;
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToStream(&b.m, os, false, true)) throw RigError(rig.name + ": tinygltf could not write the .glb");
  const std::string s = os.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

void write_glb(const Rig& rig, const std::filesystem::path& path, std::span<const MorphAnimation> animations) {
  write_glb_bytes(glb_bytes(rig, animations), path);
}

void write_glb_bytes(std::span<const std::uint8_t> bytes, const std::filesystem::path& path) {
  try {
    write_file_atomic(path, bytes.data(), bytes.size());  // mien/tools/write_file.hpp
  } catch (const FileWriteError& e) {
    throw RigError(e.what());
  }
}

}  // namespace mien::rig
