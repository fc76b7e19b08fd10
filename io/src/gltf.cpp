// glTF 2.0 in and out through tinygltf. tinygltf parses the JSON, decodes data: URIs, reads external buffers
// and splits GLB chunks; it does not check accessors against their buffers, so every read here is bounds-checked
// first and a bad file gives an IoError naming the accessor or primitive.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "basin/error.hpp"
#include "io_internal.hpp"
#include "tiny_gltf_config.hpp"

namespace basin::detail {

namespace {

namespace gltf = basin_tinygltf;
using Kind = IoError::Kind;
using Mat4 = std::array<double, 16>;  // column-major, as glTF stores it

constexpr Mat4 kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[4 * k + row] * b[4 * col + k];
      c[4 * col + row] = s;
    }
  return c;
}

// A node's local transform: its matrix, or T * R * S.
Mat4 local_transform(const gltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
    return m;
  }
  Mat4 s = kIdentity, r = kIdentity, t = kIdentity;
  if (n.scale.size() == 3) s[0] = n.scale[0], s[5] = n.scale[1], s[10] = n.scale[2];
  if (n.rotation.size() == 4) {
    const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
    r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
         2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
         2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
         0,                       0,                       0,                       1};
  }
  if (n.translation.size() == 3) t[12] = n.translation[0], t[13] = n.translation[1], t[14] = n.translation[2];
  return multiply(t, multiply(r, s));
}

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
    default: return 0;
  }
}

// One component at `p` as a double; normalized integers map to [0, 1] or [-1, 1] as the spec says.
double read_component(const unsigned char* p, int type, bool normalized) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = get(int8_t{});
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? get(uint8_t{}) / 255.0 : get(uint8_t{});
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const double v = get(int16_t{});
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return normalized ? get(uint16_t{}) / 65535.0 : get(uint16_t{});
    case TINYGLTF_COMPONENT_TYPE_INT: return get(int32_t{});
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return get(uint32_t{});
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return get(float{});
    default: return get(double{});
  }
}

// The bytes of one accessor, checked against its buffer view and buffer.
struct AccessorView {
  const unsigned char* data = nullptr;  // null: no buffer view, every element is zero (spec 3.6.2.3)
  size_t stride = 0, count = 0;
  int component = 0;
  bool normalized = false;
  const unsigned char* element(size_t i) const { return data + i * stride; }
};

// Throws for the first extension that a file requires and basin does not read, naming it in one line; for a
// compressed file, with the way out.
void refuse_required_extensions(const std::string& path, const std::vector<std::string>& required) {
  for (const std::string& e : required) {
    if (e == "KHR_mesh_quantization" || e == "KHR_materials_emissive_strength") continue;
    const bool compression =
        e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression" || e == "KHR_meshopt_compression";
    throw IoError(Kind::kParse, path,
                  "glTF extension " + e + " is required and not supported" +
                      (compression ? " (decompress the file first, e.g. with glTF-Transform)" : ""));
  }
}

class Reader {
 public:
  Reader(const std::string& path, const gltf::Model& model) : path_(path), model_(model) {
    out_.polygon_start.push_back(0);
  }

  /// After run(): per material (-1: none), the channels its triangle primitives had.
  const std::map<int32_t, std::set<std::string>>& channels_of_material() const { return channels_of_material_; }

  RawPolygons run() {
    refuse_required_extensions(path_, model_.extensionsRequired);
    for (const std::string& e : model_.extensionsUsed) {
      // Materials, textures and images go to a glTF output as the file has them, with their extensions.
      if (!carried_with_materials(e)) ++out_.not_carried["glTF extension " + e + " (ignored)"];
    }
    read_materials();
    plan_attributes();
    instance_scene();
    // Every mesh a node instances is placed by its world transform and joined into the one mesh.
    count(
        "glTF nodes (their hierarchy and transforms: the meshes are joined into one, at their world "
        "positions; their names go with their faces)",
        model_.nodes.size() > 1 ? model_.nodes.size() : 0);
    for (size_t m = 0; m < model_.meshes.size(); ++m) {
      if (!instanced_[m]) {
        ++out_.not_carried["glTF meshes outside the default scene (loaded untransformed, not dropped)"];
        load_mesh(static_cast<int>(m), kIdentity, "");
      }
    }
    count("glTF animations", model_.animations.size());
    count("glTF skins (bind pose loaded, not skinned)", model_.skins.size());
    count("glTF cameras", model_.cameras.size());
    if (!any_material_) out_.polygon_material.clear();
    if (out_.names.empty()) out_.polygon_name.clear();
    if (out_.attributes.stride > 0) {
      // The defaults stand in while decimating, and an OBJ or PLY output writes them; a glTF output leaves
      // the channel out again where the material never had it.
      for (const Channel& c : kChannels) {
        const auto it = missing_.find(c.name);
        if (it == missing_.end()) continue;
        out_.defaults_given["glTF primitives without " + it->first + ", which others have: given " + c.fill +
                            "; a glTF output names " + it->first +
                            " only on the materials whose primitives had it"] += it->second;
      }
    } else {
      out_.attributes = {};
    }
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(Kind kind, const std::string& problem) const { throw IoError(kind, path_, problem); }

  void count(const std::string& what, size_t n) {
    if (n) out_.not_carried[what] += n;
  }

  void read_materials() {
    for (const gltf::Material& g : model_.materials) {
      MaterialInfo m;
      m.name = g.name;
      const auto& pbr = g.pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() == 4) std::copy(pbr.baseColorFactor.begin(), pbr.baseColorFactor.end(), m.base_color.begin());
      m.metallic = pbr.metallicFactor;
      m.roughness = pbr.roughnessFactor;
      m.double_sided = g.doubleSided;
      m.alpha_mode = g.alphaMode == "BLEND" ? AlphaMode::kBlend : g.alphaMode == "MASK" ? AlphaMode::kMask
                                                                                        : AlphaMode::kOpaque;
      m.alpha_cutoff = g.alphaCutoff;
      out_.materials.push_back(m);
    }
  }

  // The channels of the wedges: every attribute basin carries that some triangle primitive has, in a fixed
  // order.
  void plan_attributes() {
    std::map<std::string, bool> present;
    for (const gltf::Mesh& g : model_.meshes) {
      for (const gltf::Primitive& p : g.primitives) {
        for (const auto& [name, accessor] : p.attributes) present[name] = true;
      }
    }
    for (const Channel& c : kChannels) {
      if (!present.count(c.name)) continue;
      out_.attributes.add_channel(c.name, c.kind, c.width);
    }
  }

  struct Channel {
    const char* name;
    AttributeKind kind;
    int width;
    const char* fill;  // the default a primitive without it gets (read_wedges), in words
  };
  static constexpr Channel kChannels[] = {{"NORMAL", AttributeKind::kNormal, 3, "+z"},
                                          {"TEXCOORD_0", AttributeKind::kTexcoord, 2, "(0, 0)"},
                                          {"TEXCOORD_1", AttributeKind::kTexcoord, 2, "(0, 0)"},
                                          {"COLOR_0", AttributeKind::kColor, 4, "white"},
                                          {"TANGENT", AttributeKind::kTangent, 4, "+x"}};
  /// Extensions that live in materials, textures or images (KHR_materials_*, KHR_texture_*, EXT_texture_*),
  /// which a glTF output writes unchanged (GltfAssets); KHR_materials_variants maps primitives, not carried.
  static bool carried_with_materials(const std::string& e) {
    auto starts = [&](const char* p) { return e.rfind(p, 0) == 0; };
    return (starts("KHR_materials_") && e != "KHR_materials_variants") || starts("KHR_texture_") ||
           starts("EXT_texture_");
  }
  static bool carried(const std::string& name) {
    for (const Channel& c : kChannels) {
      if (name == c.name) return true;
    }
    return false;
  }

  // Appends one wedge per vertex of the primitive (its attributes, transformed like its positions); returns
  // the first one's index.
  int64_t read_wedges(const gltf::Primitive& prim, const Mat4& m, size_t nv, const std::string& what) {
    CornerAttributes& a = out_.attributes;
    const int64_t first = static_cast<int64_t>(a.wedge_count());
    if (first + static_cast<int64_t>(nv) > std::numeric_limits<int32_t>::max()) fail(Kind::kParse, "more than 2^31 wedges");
    const size_t stride = static_cast<size_t>(a.stride);
    const size_t at = a.values.size();
    a.values.resize(at + nv * stride, 0.0f);
    // Normals go by the inverse transpose of the linear part (its cofactor matrix, up to scale), tangents by
    // the linear part itself; both are made unit length.
    const double* l = m.data();
    auto col = [&](int c, int r) { return l[4 * c + r]; };
    double cof[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        cof[r][c] = col(c1, r1) * col(c2, r2) - col(c2, r1) * col(c1, r2);
      }
    // The cofactor matrix is the inverse transpose times the determinant: a mirror's (negative) would turn
    // the normals inside out, the way its triangles are turned back (load_mesh sets mirrored_).
    if (mirrored_) {
      for (auto& row : cof)
        for (double& x : row) x = -x;
    }
    for (const AttributeChannel& ch : a.channels) {
      const auto it = prim.attributes.find(ch.name);
      float* row0 = a.values.data() + at + static_cast<size_t>(ch.offset);
      if (it == prim.attributes.end()) {
        ++missing_[ch.name];
        for (size_t i = 0; i < nv; ++i) {
          float* x = row0 + i * stride;
          if (ch.kind == AttributeKind::kNormal) x[2] = 1.0f;
          if (ch.kind == AttributeKind::kColor) x[0] = x[1] = x[2] = x[3] = 1.0f;
          if (ch.kind == AttributeKind::kTangent) x[0] = x[3] = 1.0f;
        }
        continue;
      }
      const std::string name = what + " " + ch.name;
      const AccessorView v = view_of(it->second, name);
      const gltf::Accessor& acc = model_.accessors[it->second];
      const std::string label = name + " (accessor " + std::to_string(it->second) + ")";
      if (v.count != nv) {
        fail(Kind::kParse, label + " has " + std::to_string(v.count) + " elements, POSITION has " + std::to_string(nv));
      }
      const int comps = gltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
      const bool type_ok = ch.kind == AttributeKind::kNormal    ? acc.type == TINYGLTF_TYPE_VEC3
                           : ch.kind == AttributeKind::kTexcoord ? acc.type == TINYGLTF_TYPE_VEC2
                           : ch.kind == AttributeKind::kColor
                               ? (acc.type == TINYGLTF_TYPE_VEC3 || acc.type == TINYGLTF_TYPE_VEC4)
                               : acc.type == TINYGLTF_TYPE_VEC4;
      if (!type_ok) fail(Kind::kParse, label + " has the wrong element type for " + ch.name);
      const size_t cs = component_size(v.component);
      for (size_t i = 0; i < nv; ++i) {
        double x[4] = {0, 0, 0, 1};
        if (v.data) {
          for (int k = 0; k < comps; ++k) x[k] = read_component(v.element(i) + k * cs, v.component, v.normalized);
        }
        for (int k = 0; k < comps; ++k) {
          if (!std::isfinite(x[k])) {
            fail(Kind::kBadCoordinates, label + " element " + std::to_string(i) + " is not a number or infinite");
          }
        }
        // Written as floats below: a transformed value beyond a float's range (normals and tangents are made
        // unit length first) would be infinite.
        if (ch.kind == AttributeKind::kNormal || ch.kind == AttributeKind::kTangent) {
          double y[3];
          for (int r = 0; r < 3; ++r) {
            y[r] = ch.kind == AttributeKind::kNormal ? cof[r][0] * x[0] + cof[r][1] * x[1] + cof[r][2] * x[2]
                                                      : col(0, r) * x[0] + col(1, r) * x[1] + col(2, r) * x[2];
          }
          const double len = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
          for (int r = 0; r < 3; ++r) x[r] = len > 0 ? y[r] / len : y[r];
        }
        float* out = row0 + i * stride;
        for (int k = 0; k < ch.width; ++k) {
          out[k] = static_cast<float>(x[k]);
          if (!std::isfinite(out[k])) {
            fail(Kind::kBadCoordinates, label + " element " + std::to_string(i) + " is beyond a float's range");
          }
        }
      }
    }
    return first;
  }

  // Every mesh instanced by the default scene's node trees, at the nodes' world transforms.
  void instance_scene() {
    instanced_.assign(model_.meshes.size(), 0);
    std::vector<int> roots;
    int scene = model_.defaultScene;
    if (scene < 0 && !model_.scenes.empty()) scene = 0;
    if (scene >= static_cast<int>(model_.scenes.size())) {
      fail(Kind::kParse, "default scene " + std::to_string(scene) + " does not exist");
    }
    if (scene >= 0) {
      roots = model_.scenes[scene].nodes;
    } else {
      // No scene: every node that is no other node's child is a root.
      std::vector<char> child(model_.nodes.size(), 0);
      for (const auto& n : model_.nodes)
        for (int c : n.children)
          if (c >= 0 && c < static_cast<int>(child.size())) child[c] = 1;
      for (size_t i = 0; i < child.size(); ++i)
        if (!child[i]) roots.push_back(static_cast<int>(i));
    }
    std::vector<char> visited(model_.nodes.size(), 0);
    std::vector<std::pair<int, Mat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, kIdentity);
    while (!stack.empty()) {
      const auto [node, parent] = stack.back();
      stack.pop_back();
      if (node < 0 || node >= static_cast<int>(model_.nodes.size())) {
        fail(Kind::kParse, "node " + std::to_string(node) + " does not exist");
      }
      if (visited[node]) fail(Kind::kParse, "node " + std::to_string(node) + " appears twice in the scene (nodes form trees)");
      visited[node] = 1;
      const gltf::Node& n = model_.nodes[node];
      const Mat4 world = multiply(parent, local_transform(n));
      if (n.mesh >= 0) {
        if (n.mesh >= static_cast<int>(model_.meshes.size())) {
          fail(Kind::kParse, "node " + std::to_string(node) + " uses mesh " + std::to_string(n.mesh) + ", which does not exist");
        }
        instanced_[n.mesh] = 1;
        load_mesh(n.mesh, world, n.name);
      }
      for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.emplace_back(*c, world);
    }
  }

  AccessorView view_of(int index, const std::string& what) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size())) {
      fail(Kind::kParse, what + ": accessor " + std::to_string(index) + " does not exist");
    }
    const gltf::Accessor& a = model_.accessors[index];
    const std::string name = what + ": accessor " + std::to_string(index);
    if (a.sparse.isSparse) fail(Kind::kParse, name + " is sparse, which basin does not read");
    AccessorView v;
    v.count = a.count;
    v.component = a.componentType;
    v.normalized = a.normalized;
    const int components = gltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    const size_t elem = components > 0 ? component_size(a.componentType) * static_cast<size_t>(components) : 0;
    if (elem == 0) fail(Kind::kParse, name + " has an unknown component type or element type");
    if (a.bufferView < 0) return v;  // all zeros
    if (a.bufferView >= static_cast<int>(model_.bufferViews.size())) {
      fail(Kind::kParse, name + ": buffer view " + std::to_string(a.bufferView) + " does not exist");
    }
    const gltf::BufferView& bv = model_.bufferViews[a.bufferView];
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model_.buffers.size())) {
      fail(Kind::kParse, name + ": buffer view " + std::to_string(a.bufferView) + " names buffer " +
                             std::to_string(bv.buffer) + ", which does not exist");
    }
    const size_t buffer_size = model_.buffers[bv.buffer].data.size();
    if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset) {
      fail(Kind::kParse, name + ": buffer view " + std::to_string(a.bufferView) + " (bytes " +
                             std::to_string(bv.byteOffset) + " + " + std::to_string(bv.byteLength) +
                             ") reaches past the end of buffer " + std::to_string(bv.buffer) + " (" +
                             std::to_string(buffer_size) + " bytes)");
    }
    v.stride = bv.byteStride ? bv.byteStride : elem;
    if (v.stride < elem) fail(Kind::kParse, name + ": byte stride " + std::to_string(v.stride) + " is shorter than an element");
    // The last element must end inside the view: offset + stride * (count - 1) + elem <= length.
    const bool fits = a.count == 0 || (a.byteOffset <= bv.byteLength && elem <= bv.byteLength - a.byteOffset &&
                                       (a.count - 1) <= (bv.byteLength - a.byteOffset - elem) / v.stride);
    if (!fits) {
      fail(Kind::kParse, name + ": " + std::to_string(a.count) + " elements from byte " + std::to_string(a.byteOffset) +
                             " do not fit in buffer view " + std::to_string(a.bufferView) + " (" +
                             std::to_string(bv.byteLength) + " bytes)");
    }
    v.data = model_.buffers[bv.buffer].data.data() + bv.byteOffset + a.byteOffset;
    return v;
  }

  // The vertices of one POSITION accessor under one transform, appended once and shared by every primitive
  // that uses the same pair. Returns the index of its first vertex.
  int64_t vertices_of(int accessor, const Mat4& m, int64_t instance, const std::string& what) {
    const auto known = placed_.find({accessor, instance});
    if (known != placed_.end()) return known->second;
    const AccessorView v = view_of(accessor, what + " POSITION");
    if (model_.accessors[accessor].type != TINYGLTF_TYPE_VEC3) fail(Kind::kParse, what + ": POSITION is not VEC3");
    if (v.component == TINYGLTF_COMPONENT_TYPE_INT || v.component == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      fail(Kind::kParse, what + ": POSITION has 32-bit integer components (float or, quantized, 8/16-bit needed)");
    }
    const int64_t base = static_cast<int64_t>(out_.positions.size() / 3);
    if (base + static_cast<int64_t>(v.count) > std::numeric_limits<int32_t>::max()) {
      fail(Kind::kParse, "more than 2^31 vertices");
    }
    const size_t cs = component_size(v.component);
    out_.positions.reserve(out_.positions.size() + 3 * v.count);
    for (size_t i = 0; i < v.count; ++i) {
      double p[3] = {0, 0, 0};
      if (v.data) {
        for (int k = 0; k < 3; ++k) p[k] = read_component(v.element(i) + k * cs, v.component, v.normalized);
      }
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        fail(Kind::kBadCoordinates, what + ": POSITION element " + std::to_string(i) + " has a NaN or infinite coordinate");
      }
      for (int r = 0; r < 3; ++r) out_.positions.push_back(m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
    }
    placed_[{accessor, instance}] = base;
    return base;
  }

  // The triangles of `mesh` placed by `m`, each named by the node that instances it (`node`) and the mesh.
  void load_mesh(int mesh, const Mat4& m, const std::string& node) {
    const int64_t instance = instances_++;
    // glTF: a node whose world transform mirrors (a negative determinant) winds its triangles clockwise, so
    // they are turned to face the way they did before the mirror.
    const double* l = m.data();
    auto at = [&](int c, int r) { return l[4 * c + r]; };
    const double det = at(0, 0) * (at(1, 1) * at(2, 2) - at(2, 1) * at(1, 2)) -
                       at(1, 0) * (at(0, 1) * at(2, 2) - at(2, 1) * at(0, 2)) +
                       at(2, 0) * (at(0, 1) * at(1, 2) - at(1, 1) * at(0, 2));
    mirrored_ = det < 0;
    const gltf::Mesh& g = model_.meshes[mesh];
    name_ = name_index(out_.names, {node, g.name});
    count("glTF morph target weights (ignored)", g.weights.empty() ? 0 : 1);
    for (size_t p = 0; p < g.primitives.size(); ++p) {
      const gltf::Primitive& prim = g.primitives[p];
      const std::string what = "mesh " + std::to_string(mesh) + " primitive " + std::to_string(p);
      switch (prim.mode) {
        case TINYGLTF_MODE_TRIANGLES:
        case TINYGLTF_MODE_TRIANGLE_STRIP:
        case TINYGLTF_MODE_TRIANGLE_FAN: break;
        case TINYGLTF_MODE_POINTS: ++out_.not_carried["glTF POINTS primitives"]; continue;
        case TINYGLTF_MODE_LINE:
        case TINYGLTF_MODE_LINE_LOOP:
        case TINYGLTF_MODE_LINE_STRIP: ++out_.not_carried["glTF line primitives (LINES, LINE_LOOP, LINE_STRIP)"]; continue;
        default: fail(Kind::kParse, what + ": unknown mode " + std::to_string(prim.mode));
      }
      const auto pos = prim.attributes.find("POSITION");
      if (pos == prim.attributes.end()) {
        ++out_.not_carried["glTF triangle primitives without POSITION"];
        continue;
      }
      for (const auto& [name, accessor] : prim.attributes) {
        if (name != "POSITION" && !carried(name)) ++out_.not_carried["glTF " + name + " attributes"];
      }
      count("glTF morph targets", prim.targets.size());
      if (prim.material >= static_cast<int>(model_.materials.size())) {
        fail(Kind::kParse, what + ": material " + std::to_string(prim.material) + " does not exist");
      }
      const int32_t material = prim.material >= 0 ? prim.material : -1;
      any_material_ |= material >= 0;
      std::set<std::string>& had = channels_of_material_[material];
      for (const auto& [name, accessor] : prim.attributes) {
        if (carried(name)) had.insert(name);
      }
      const int64_t base = vertices_of(pos->second, m, instance, what);
      const size_t nv = model_.accessors[pos->second].count;
      if (out_.attributes.stride > 0) wedge_shift_ = read_wedges(prim, m, nv, what) - base;
      // The primitive's vertex sequence: its indices, or 0..nv-1.
      std::vector<uint32_t> index;
      if (prim.indices >= 0) {
        const AccessorView iv = view_of(prim.indices, what + " indices");
        if (model_.accessors[prim.indices].type != TINYGLTF_TYPE_SCALAR ||
            (iv.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && iv.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
             iv.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
          fail(Kind::kParse, what + ": indices must be scalar unsigned bytes, shorts or ints");
        }
        index.resize(iv.count);
        for (size_t i = 0; i < iv.count; ++i) {
          const double x = iv.data ? read_component(iv.element(i), iv.component, false) : 0.0;
          if (x >= static_cast<double>(nv)) {
            fail(Kind::kBadIndex, what + ": index " + std::to_string(static_cast<uint64_t>(x)) + " (element " +
                                      std::to_string(i) + ") is out of range: POSITION has " + std::to_string(nv) +
                                      " vertices");
          }
          index[i] = static_cast<uint32_t>(x);
        }
      } else {
        index.resize(nv);
        for (size_t i = 0; i < nv; ++i) index[i] = static_cast<uint32_t>(i);
      }
      add_triangles(prim.mode, index, base, material, what);
    }
  }

  void add_triangle(int64_t a, int64_t b, int64_t c, int32_t material) {
    if (mirrored_) std::swap(b, c);
    out_.corners.insert(out_.corners.end(), {static_cast<int32_t>(a), static_cast<int32_t>(b), static_cast<int32_t>(c)});
    if (out_.attributes.stride > 0) {
      out_.attributes.corners.insert(out_.attributes.corners.end(),
                                     {static_cast<int32_t>(a + wedge_shift_), static_cast<int32_t>(b + wedge_shift_),
                                      static_cast<int32_t>(c + wedge_shift_)});
    }
    out_.polygon_start.push_back(static_cast<uint32_t>(out_.corners.size()));
    out_.polygon_material.push_back(material);
    out_.polygon_name.push_back(name_);
    ++out_.faces_read;
  }

  void add_triangles(int mode, const std::vector<uint32_t>& v, int64_t base, int32_t material, const std::string& what) {
    if (out_.corners.size() + 3 * v.size() > std::numeric_limits<uint32_t>::max()) fail(Kind::kParse, "too many triangles");
    const size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (n % 3 != 0) fail(Kind::kParse, what + ": TRIANGLES with " + std::to_string(n) + " vertices, not a multiple of 3");
      for (size_t i = 0; i + 2 < n; i += 3) add_triangle(base + v[i], base + v[i + 1], base + v[i + 2], material);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // Every other triangle of a strip turns the other way; swapping its last two corners keeps one orientation.
      for (size_t i = 0; i + 2 < n; ++i) {
        if (i % 2 == 0) add_triangle(base + v[i], base + v[i + 1], base + v[i + 2], material);
        else add_triangle(base + v[i], base + v[i + 2], base + v[i + 1], material);
      }
    } else {
      for (size_t i = 1; i + 1 < n; ++i) add_triangle(base + v[0], base + v[i], base + v[i + 1], material);
    }
  }

  const std::string& path_;
  const gltf::Model& model_;
  RawPolygons out_;
  std::vector<char> instanced_;
  std::map<std::pair<int, int64_t>, int64_t> placed_;  // (POSITION accessor, instance) -> its first vertex
  int64_t instances_ = 0;
  bool any_material_ = false;
  int32_t name_ = -1;                    // the current mesh's names (node, mesh) in out_.names
  int64_t wedge_shift_ = 0;              // the current primitive's wedge index minus its vertex index
  bool mirrored_ = false;                // the current mesh's transform mirrors: its triangles are turned
  std::map<std::string, size_t> missing_;  // channel -> primitives without it
  std::map<int32_t, std::set<std::string>> channels_of_material_;
};

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(Kind::kUnreadable, path, "cannot be opened for reading");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(Kind::kUnreadable, path, "read error");
  return bytes;
}

uint32_t le32(const unsigned char* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}

[[noreturn]] void fail_glb(const std::string& path, const std::string& problem) {
  throw IoError(Kind::kParse, path, problem);
}

// The GLB container (12-byte header, a JSON chunk, an optional BIN chunk), checked before tinygltf reads it.
void check_glb(const std::string& path, const std::vector<unsigned char>& b) {
  if (b.size() < 20) fail_glb(path, "truncated GLB: " + std::to_string(b.size()) + " bytes, shorter than its headers");
  if (le32(&b[4]) != 2) fail_glb(path, "GLB version " + std::to_string(le32(&b[4])) + ", only 2 is read");
  const uint64_t length = le32(&b[8]);
  if (length > b.size()) {
    fail_glb(path, "truncated GLB: header declares " + std::to_string(length) + " bytes, file has " + std::to_string(b.size()));
  }
  const uint64_t json_end = 20ull + le32(&b[12]);
  if (le32(&b[16]) != 0x4E4F534Au || json_end > length) fail_glb(path, "GLB's first chunk is not a complete JSON chunk");
  if (json_end + 8 <= length) {
    const uint64_t bin_end = json_end + 8 + le32(&b[json_end]);
    if (bin_end > length) {
      fail_glb(path, "truncated GLB: BIN chunk declares " + std::to_string(le32(&b[json_end])) + " bytes past the end");
    }
  }
}

}  // namespace

}  // namespace basin::detail

namespace basin {
// What a glTF output carries over from its input unchanged.
struct GltfAssets {
  std::vector<basin_tinygltf::Material> materials;
  std::vector<basin_tinygltf::Texture> textures;
  std::vector<basin_tinygltf::Sampler> samplers;
  std::vector<basin_tinygltf::Image> images;
  /// Per image: its encoded bytes (PNG, JPEG, ...), embedded in the output; empty where the file was not
  /// found (the output keeps the image's URI).
  std::vector<std::vector<unsigned char>> image_bytes;
  /// Per image: why its bytes are not embedded ("" where they are): an output leaves out the image and the
  /// texture references to it.
  std::vector<std::string> refused;
  /// Per image: the file its URI names where that is outside the asset's folder ("" otherwise).
  std::vector<std::string> outside;
  std::vector<std::string> extensions_used, extensions_required;
  std::string copyright;  ///< the file's asset.copyright, written again
  /// Per material (-1: faces without one), the attribute channels that the file's triangle primitives of that
  /// material had: the output primitive of a material writes those alone. A material not listed writes every
  /// channel.
  std::map<int32_t, std::set<std::string>> channels_of_material;
};
/// The base colour texture of each material of a glTF's assets (empty where there is none).
std::vector<EncodedImage> gltf_base_color_textures(const GltfAssets& a) {
  std::vector<EncodedImage> out(a.materials.size());
  for (size_t m = 0; m < a.materials.size(); ++m) {
    const int t = a.materials[m].pbrMetallicRoughness.baseColorTexture.index;
    if (t < 0 || t >= static_cast<int>(a.textures.size())) continue;
    const int i = a.textures[static_cast<size_t>(t)].source;
    if (i < 0 || i >= static_cast<int>(a.images.size())) continue;
    if (!a.refused[static_cast<size_t>(i)].empty()) continue;  // not a PNG or JPEG: named by not_written
    out[m].source = "glTF image " + std::to_string(i);
    out[m].mime = a.images[static_cast<size_t>(i)].mimeType;
    out[m].bytes = a.image_bytes[static_cast<size_t>(i)];
  }
  return out;
}

std::vector<std::string> gltf_image_warnings(const GltfAssets& a) {
  std::vector<std::string> out;
  for (size_t i = 0; i < a.images.size(); ++i) {
    const std::string what = "glTF image " + std::to_string(i) + " (" + a.images[i].uri.substr(0, 200) + ")";
    if (!a.outside[i].empty()) {
      out.push_back(what + " is outside the asset's folder, at " + a.outside[i] + ": read all the same");
    }
    if (!a.refused[i].empty()) out.push_back(what + " not written, nor the texture references to it: " + a.refused[i]);
  }
  return out;
}

std::vector<std::string> gltf_material_losses_in_obj(const GltfAssets& a) {
  std::map<std::string, size_t> count;  // what -> materials
  for (const basin_tinygltf::Material& m : a.materials) {
    const auto& base = m.pbrMetallicRoughness.baseColorTexture;
    if (m.normalTexture.index >= 0) ++count["normal textures"];
    if (m.occlusionTexture.index >= 0) ++count["occlusion textures"];
    if (m.emissiveTexture.index >= 0) ++count["emissive textures"];
    if (m.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0) ++count["metallic-roughness textures"];
    if (base.index >= 0 && base.texCoord != 0) {
      ++count["base colour textures on TEXCOORD_" + std::to_string(base.texCoord) +
              " (OBJ has one set of texture coordinates)"];
    }
    if (base.index >= 0 && base.index < static_cast<int>(a.textures.size())) {
      const int i = a.textures[static_cast<size_t>(base.index)].source;
      const bool known = i >= 0 && i < static_cast<int>(a.images.size());
      const std::string mime = known ? a.images[static_cast<size_t>(i)].mimeType : "";
      if (!known && !a.textures[static_cast<size_t>(base.index)].extensions.empty()) {
        ++count["base colour textures in an extension's image format (WebP, KTX2)"];
      } else if (known && !a.image_bytes[static_cast<size_t>(i)].empty() && mime != "image/png" &&
                 mime != "image/jpeg") {
        ++count["base colour textures in " + (mime.empty() ? std::string("an unknown format") : mime)];
      }
    }
    bool emissive = false;
    for (double e : m.emissiveFactor) emissive = emissive || e != 0;
    if (emissive) ++count["emissive colours"];
    for (const auto& [name, value] : m.extensions) ++count["material extensions (" + name + ")"];
  }
  std::vector<std::string> out;
  for (const auto& [what, n] : count) {
    out.push_back(what + " (" + std::to_string(n) + (n == 1 ? " material)" : " materials)"));
  }
  for (const std::string& e : a.extensions_used) {
    if (e == "KHR_texture_transform") out.push_back("texture transforms (KHR_texture_transform)");
  }
  return out;
}

}  // namespace basin

namespace basin::detail {

namespace {

// The JSON of a .gltf, or a .glb's JSON chunk (check_glb has checked its bounds), parsed without throwing: a
// discarded value where it is not JSON.
nlohmann::json json_of(const std::vector<unsigned char>& bytes, bool binary) {
  size_t begin = 0, end = bytes.size();
  if (binary) {
    begin = 20;
    end = 20 + static_cast<size_t>(le32(&bytes[12]));
  }
  return nlohmann::json::parse(bytes.begin() + static_cast<std::ptrdiff_t>(begin),
                               bytes.begin() + static_cast<std::ptrdiff_t>(end), nullptr, false);
}

// The extensions that the JSON of a file tinygltf could not parse requires, as far as they can be read. A
// compressed primitive's accessors have no buffer view, which tinygltf refuses ("accessor[0] invalid
// bufferView") before a reader could look at extensionsRequired.
std::vector<std::string> required_extensions_of(const std::vector<unsigned char>& bytes, bool binary) {
  const nlohmann::json j = json_of(bytes, binary);
  std::vector<std::string> out;
  if (!j.is_object() || !j.contains("extensionsRequired") || !j["extensionsRequired"].is_array()) return out;
  for (const nlohmann::json& e : j["extensionsRequired"]) {
    if (e.is_string()) out.push_back(e.get<std::string>());
  }
  return out;
}

// The asset.version of a file tinygltf could not parse, as far as it can be read: "1.0" where there is no
// asset but the meshes are an object keyed by name, as glTF 1.0 has them.
std::string version_of(const std::vector<unsigned char>& bytes, bool binary) {
  const nlohmann::json j = json_of(bytes, binary);
  if (!j.is_object()) return "";
  if (j.contains("asset") && j["asset"].is_object() && j["asset"].contains("version") &&
      j["asset"]["version"].is_string()) {
    return j["asset"]["version"].get<std::string>();
  }
  if (j.contains("meshes") && j["meshes"].is_object()) return "1.0";
  return "";
}

// Only glTF 2.x is read: a 1.0 file (shaders and techniques instead of materials, dictionaries instead of
// arrays) is refused as such, not as a malformed or empty one.
void refuse_version(const std::string& path, const std::string& version) {
  if (version.empty() || version.rfind("2.", 0) == 0 || version == "2") return;
  throw IoError(IoError::Kind::kUnknownFormat, path,
                "is glTF " + version.substr(0, 16) + ": only glTF 2.0 is read (convert it to 2.0 first)");
}

// An image's MIME type from its first bytes (the file's own word, when it has one, wins).
std::string sniff_mime(const std::vector<unsigned char>& b, const std::string& given) {
  if (!given.empty()) return given;
  if (b.size() >= 8 && std::memcmp(b.data(), "\x89PNG", 4) == 0) return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
  if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    return "image/webp";
  return "application/octet-stream";
}

// The path that a URI reference names, relative to the asset: percent-escapes decoded (`my%20image.png` is
// "my image.png"; a '+' stays a '+', as in any path) and '\' read as a separator, as Windows exporters write
// it. Empty for a URI with a scheme (http:, file:, ...) or an absolute path: an asset's files lie beside it.
std::string relative_path_of_uri(const std::string& uri) {
  auto hex = [](char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
  };
  std::string path;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      path += static_cast<char>(16 * hex(uri[i + 1]) + hex(uri[i + 2]));
      i += 2;
    } else {
      path += uri[i];
    }
  }
  path = forward_slashes(path);
  const size_t colon = uri.find(':');
  if (path.empty() || path[0] == '/' || (colon != std::string::npos && colon < uri.find('/'))) return "";
  return path;
}

// A buffer whose URI names a folder, or a file that is not there: tinygltf's own words for them were
// "std::bad_alloc" (it sized a folder as a file) and "File not found" (naming no file). Said here first,
// naming the buffer and the file.
void check_buffer_files(const std::string& path, const std::vector<unsigned char>& bytes, bool binary,
                        const std::string& dir) {
  const nlohmann::json j = json_of(bytes, binary);
  if (!j.is_object() || !j.contains("buffers") || !j["buffers"].is_array()) return;
  size_t index = 0;
  for (const nlohmann::json& b : j["buffers"]) {
    const size_t i = index++;
    if (!b.is_object() || !b.contains("uri") || !b["uri"].is_string()) continue;
    const std::string uri = b["uri"].get<std::string>();
    const std::string relative = relative_path_of_uri(uri);
    if (relative.empty()) continue;  // data: URIs, and what tinygltf refuses itself
    const std::filesystem::path file = std::filesystem::path(dir) / relative;
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) {
      throw IoError(IoError::Kind::kParse, path, "buffer " + std::to_string(i) + ": " + uri + " is a folder, not a file");
    }
    if (!std::filesystem::exists(file, ec)) {
      throw IoError(IoError::Kind::kParse, path, "buffer " + std::to_string(i) + ": " + file.string() + " not found");
    }
  }
}

// The bytes of the external image `uri` of image `index`, read from `dir`; empty (and a line in
// `missing_files` naming the file) where it cannot be.
std::vector<unsigned char> read_external_image(const std::string& dir, const std::string& uri, size_t index,
                                               std::vector<std::string>& missing_files,
                                               std::vector<std::string>& files_read) {
  const std::string what = "glTF image " + std::to_string(index);
  const std::string keeps = " (the output refers to it by its URI, " + uri + ")";
  const std::string relative = relative_path_of_uri(uri);
  if (relative.empty()) {
    missing_files.push_back(what + ": " + uri + " is not a relative path, not read" + keeps);
    return {};
  }
  const std::filesystem::path file = std::filesystem::path(dir) / relative;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    missing_files.push_back(what + ": file " + file.string() + " not found" + keeps);
    return {};
  }
  std::vector<unsigned char> bytes;
  try {
    bytes = read_bytes(file.string());
  } catch (const IoError&) {
    missing_files.push_back(what + ": file " + file.string() + " cannot be read" + keeps);
    return {};
  }
  if (bytes.empty()) missing_files.push_back(what + ": file " + file.string() + " is empty" + keeps);
  files_read.push_back(file.string());
  return bytes;
}

std::shared_ptr<const GltfAssets> assets_of(const gltf::Model& model, const std::string& dir,
                                            std::map<int, std::vector<unsigned char>>& loaded,
                                            RawPolygons& raw,
                                            const std::map<int32_t, std::set<std::string>>& channels) {
  if (model.materials.empty() && model.images.empty() && model.textures.empty()) return nullptr;
  auto a = std::make_shared<GltfAssets>();
  a->channels_of_material = channels;
  a->copyright = model.asset.copyright;
  a->materials = model.materials;
  a->textures = model.textures;
  a->samplers = model.samplers;
  a->images = model.images;
  a->image_bytes.resize(model.images.size());
  a->refused.resize(model.images.size());
  a->outside.resize(model.images.size());
  const auto used = [&model](const char* e) {
    return std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), e) != model.extensionsUsed.end();
  };
  for (size_t i = 0; i < a->images.size(); ++i) {
    // A URI up and out of the asset's folder ("../textures/x.png" is common in the wild) is read, but said.
    const std::string relative = a->images[i].bufferView < 0 ? relative_path_of_uri(a->images[i].uri) : "";
    const std::filesystem::path rel = std::filesystem::path(relative).lexically_normal();
    if (!relative.empty() && !rel.empty() && *rel.begin() == "..") {
      a->outside[i] = (std::filesystem::path(dir) / relative).lexically_normal().string();
    }
    // A buffer view's or a data: URI's bytes came through the image loader; a file is read here.
    auto it = loaded.find(static_cast<int>(i));
    if (it != loaded.end()) {
      a->image_bytes[i] = std::move(it->second);
    } else if (a->images[i].bufferView < 0 && !a->images[i].uri.empty()) {
      a->image_bytes[i] = read_external_image(dir, a->images[i].uri, i, raw.missing_files, raw.files_read);
    }
    if (a->image_bytes[i].empty()) continue;
    // By the bytes, not the name or the file's word: glTF holds PNG and JPEG (WebP and KTX2 by extension).
    const std::string kind = sniff_mime(a->image_bytes[i], "");
    const std::vector<unsigned char>& b = a->image_bytes[i];
    const bool ktx2 = b.size() >= 12 && std::memcmp(b.data(), "\xABKTX 20\xBB\r\n\x1A\n", 12) == 0;
    if (kind == "image/png" || kind == "image/jpeg" || (kind == "image/webp" && used("EXT_texture_webp"))) {
      a->images[i].mimeType = kind;
    } else if (ktx2 && used("KHR_texture_basisu")) {
      a->images[i].mimeType = "image/ktx2";
    } else {
      a->refused[i] = "its bytes are not a PNG or JPEG image, which glTF holds";
      a->image_bytes[i].clear();
    }
  }
  // A reference to nothing (a material's texture, a texture's image or sampler beyond the file's) is left out,
  // so that the output is valid glTF: readers refuse such a file, or read past the array.
  size_t dangling = 0;
  auto check = [&dangling](int& index, size_t count) {
    if (index >= 0 && static_cast<size_t>(index) >= count) {
      index = -1;
      ++dangling;
    }
  };
  for (basin_tinygltf::Material& m : a->materials) {
    const size_t n = a->textures.size();
    check(m.pbrMetallicRoughness.baseColorTexture.index, n);
    check(m.pbrMetallicRoughness.metallicRoughnessTexture.index, n);
    check(m.normalTexture.index, n);
    check(m.occlusionTexture.index, n);
    check(m.emissiveTexture.index, n);
  }
  for (basin_tinygltf::Texture& t : a->textures) {
    check(t.source, a->images.size());
    check(t.sampler, a->samplers.size());
  }
  if (dangling) {
    raw.not_carried["glTF references to a texture, image or sampler that the file does not have"] +=
        dangling;
  }
  for (const std::string& e : model.extensionsUsed) {
    if (e != "KHR_mesh_quantization") a->extensions_used.push_back(e);
  }
  for (const std::string& e : model.extensionsRequired) {
    if (e != "KHR_mesh_quantization") a->extensions_required.push_back(e);
  }
  return a;
}

}  // namespace

std::vector<std::string> gltf_files_beside(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) return out;  // a .glb holds its own
  const nlohmann::json j = json_of(bytes, false);
  for (const char* list : {"buffers", "images"}) {
    if (!j.is_object() || !j.contains(list) || !j[list].is_array()) continue;
    for (const nlohmann::json& e : j[list]) {
      if (!e.is_object() || !e.contains("uri") || !e["uri"].is_string()) continue;
      const std::string uri = e["uri"].get<std::string>();
      if (uri.rfind("data:", 0) != 0) out.push_back(uri);
    }
  }
  return out;
}

RawPolygons read_gltf(const std::string& path, bool binary) {
  const std::vector<unsigned char> bytes = read_bytes(path);
  // The content decides, not the extension: a .gltf holding GLB bytes (or the reverse) still reads.
  binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (binary) check_glb(path, bytes);
  gltf::TinyGLTF loader;
  // Images are not decoded: their encoded bytes are kept for the output. Those in buffer views and data: URIs
  // come through this loader; external files are read by assets_of.
  std::map<int, std::vector<unsigned char>> image_bytes;
  loader.SetImageLoader(
      [](gltf::Image*, const int index, std::string*, std::string*, int, int, const unsigned char* data, int size,
         void* user) {
        auto& store = *static_cast<std::map<int, std::vector<unsigned char>>*>(user);
        if (data && size > 0) store[index].assign(data, data + size);
        return true;
      },
      &image_bytes);
  gltf::Model model;
  std::string err, warn;
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  check_buffer_files(path, bytes, binary, dir);
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), dir)
                : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                             static_cast<unsigned>(bytes.size()), dir);
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) {
    refuse_required_extensions(path, required_extensions_of(bytes, binary));
    refuse_version(path, version_of(bytes, binary));
    const std::string first = err.substr(0, err.find('\n'));
    throw IoError(Kind::kParse, path, "cannot be parsed as glTF: " + (first.empty() ? std::string("malformed") : first));
  }
  refuse_version(path, model.asset.version);
  Reader reader(path, model);
  RawPolygons raw = reader.run();
  for (const gltf::Buffer& b : model.buffers) {  // tinygltf read the external ones
    const std::string relative = b.uri.empty() ? "" : relative_path_of_uri(b.uri);
    if (!relative.empty()) raw.files_read.push_back((std::filesystem::path(dir) / relative).string());
  }
  raw.gltf_assets = assets_of(model, dir, image_bytes, raw, reader.channels_of_material());
  return raw;
}

namespace {

// sRGB byte to linear (glTF colour factors are linear).
double srgb_to_linear(uint8_t c) {
  const double s = c / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

// A name as glTF's JSON must hold it, UTF-8: an OBJ's usemtl names are bytes in whatever encoding its
// exporter used (Latin-1 in older ones), so where the bytes are not valid UTF-8 each is read as Latin-1.
std::string utf8_name(const std::string& s) {
  size_t i = 0;
  bool valid = true;
  while (i < s.size() && valid) {
    const auto c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) valid = false;
    for (size_t k = 1; valid && k < n; ++k) valid = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
    i += n;
  }
  if (valid) return s;
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

template <typename T>
void append(std::vector<unsigned char>& buf, T v) {
  const size_t at = buf.size();
  buf.resize(at + sizeof v);
  std::memcpy(buf.data() + at, &v, sizeof v);
}

}  // namespace

std::string gltf_bytes(const Mesh& mesh, const std::string& path, bool binary, const SaveOptions& options) {
  // Per face: its label, from face_labels, else the index of its colour among the distinct face colours.
  std::vector<int32_t> label(mesh.n_faces(), -1);
  const bool labelled = options.face_labels != nullptr;
  if (labelled) {
    if (options.face_labels->size() != mesh.n_faces()) {
      throw OptionError("face label count " + std::to_string(options.face_labels->size()) + " does not match " +
                        std::to_string(mesh.n_faces()) + " faces");
    }
    label = *options.face_labels;
  } else if (options.face_colors) {
    std::vector<Rgb> seen;
    for (size_t f = 0; f < label.size(); ++f) {
      const Rgb& c = (*options.face_colors)[f];
      const auto it = std::find(seen.begin(), seen.end(), c);
      label[f] = static_cast<int32_t>(it - seen.begin());
      if (it == seen.end()) seen.push_back(c);
    }
  }
  gltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "basin";
  gltf::Buffer buffer;
  std::vector<unsigned char>& bin = buffer.data;

  // One POSITION accessor for all primitives, so shared vertices stay shared. With attributes a vertex is a
  // distinct (position, wedge) pair, numbered in the order the faces first use it.
  const CornerAttributes* attr = options.attributes && !options.attributes->empty() ? options.attributes : nullptr;
  if (attr && attr->corners.size() != 3 * mesh.n_faces()) {
    throw OptionError("attributes: " + std::to_string(attr->corners.size()) + " corner wedges for " +
                      std::to_string(mesh.n_faces()) + " faces");
  }
  std::vector<int64_t> number(mesh.n_vertices(), -1);
  std::vector<int64_t> corner_number;   // with attributes: per face corner, its output vertex
  std::vector<int32_t> vertex_of, wedge_of;  // with attributes: per output vertex
  size_t nv = 0;
  std::vector<double> lo(3, std::numeric_limits<double>::max()), hi(3, -std::numeric_limits<double>::max());
  auto put_position = [&](const Vec3& p) {
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(p[k]);
      append(bin, x);
      lo[k] = std::min(lo[k], static_cast<double>(x));
      hi[k] = std::max(hi[k], static_cast<double>(x));
    }
  };
  if (attr) {
    std::unordered_map<uint64_t, int64_t> pair_number;
    corner_number.resize(3 * mesh.n_faces());
    for (auto f : mesh.faces()) {
      int k = 0;
      for (auto v : mesh.fv_range(f)) {
        const int32_t w = attr->corners[3 * f.idx() + k];
        if (w < 0 || static_cast<size_t>(w) >= attr->wedge_count()) {
          throw OptionError("attributes: wedge " + std::to_string(w) + " out of range");
        }
        const uint64_t key = (static_cast<uint64_t>(v.idx()) << 32) | static_cast<uint32_t>(w);
        const auto it = pair_number.emplace(key, static_cast<int64_t>(nv));
        if (it.second) {
          ++nv;
          vertex_of.push_back(v.idx());
          wedge_of.push_back(w);
          put_position(mesh.point(v));
        }
        corner_number[3 * f.idx() + k++] = it.first->second;
      }
    }
  } else {
    for (auto v : mesh.vertices()) {
      number[v.idx()] = static_cast<int64_t>(nv++);
      put_position(mesh.point(v));
    }
  }
  if (nv == 0) lo.assign(3, 0), hi.assign(3, 0);
  {
    gltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = 0;
    view.byteLength = bin.size();
    view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    model.bufferViews.push_back(view);
    gltf::Accessor a;
    a.bufferView = 0;
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = nv;
    a.type = TINYGLTF_TYPE_VEC3;
    a.minValues = lo;
    a.maxValues = hi;
    model.accessors.push_back(a);
  }
  // Per face: the index of its part's names (SaveOptions::names), -1 for none; a part is a node and its mesh.
  std::vector<int32_t> part(mesh.n_faces(), -1);
  if (options.face_names && options.names && options.face_names->size() == mesh.n_faces()) {
    for (size_t f = 0; f < part.size(); ++f) {
      const int32_t n = (*options.face_names)[f];
      if (n >= 0 && static_cast<size_t>(n) < options.names->size()) part[f] = n;
    }
  }
  // The faces of each (part, label), in face order; parts ascending, then labels.
  using Key = std::pair<int32_t, int32_t>;
  std::vector<std::pair<Key, std::vector<uint32_t>>> groups;
  {
    std::vector<Key> distinct;
    for (size_t f = 0; f < label.size(); ++f) distinct.emplace_back(part[f], label[f]);
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    for (const Key& k : distinct) groups.push_back({k, {}});
    for (auto f : mesh.faces()) {
      const Key key{part[f.idx()], label[f.idx()]};
      auto& g = std::lower_bound(groups.begin(), groups.end(), key, [](const auto& a, const Key& b) {
                  return a.first < b;
                })->second;
      if (attr) {
        for (int k = 0; k < 3; ++k) g.push_back(static_cast<uint32_t>(corner_number[3 * f.idx() + k]));
      } else {
        for (auto v : mesh.fv_range(f)) g.push_back(static_cast<uint32_t>(number[v.idx()]));
      }
    }
  }
  // The input's materials, textures and images, when given: the labels are its material indices.
  const GltfAssets* assets = options.gltf_assets;
  // Whether the primitive of label `l` writes channel `name`: with the input's assets, where the input's
  // primitives of that material had it; every channel where nothing is known.
  auto writes = [assets](int32_t l, const std::string& name) {
    if (!assets) return true;
    const auto it = assets->channels_of_material.find(l >= 0 ? l : -1);
    return it == assets->channels_of_material.end() || it->second.count(name) > 0;
  };

  // One accessor per attribute channel that some primitive writes, in the same vertex order.
  std::vector<std::pair<std::string, int>> channel_accessors;
  if (attr) {
    for (const AttributeChannel& ch : attr->channels) {
      const auto used = [&](const auto& g) { return writes(g.first.second, ch.name); };
      if (std::none_of(groups.begin(), groups.end(), used)) continue;
      while (bin.size() % 4) bin.push_back(0);
      const int width = ch.kind == AttributeKind::kColor ? 4 : ch.width;
      gltf::BufferView view;
      view.buffer = 0;
      view.byteOffset = bin.size();
      for (size_t i = 0; i < nv; ++i) {
        const float* x = attr->wedge(wedge_of[i]) + ch.offset;
        for (int k = 0; k < width; ++k) append(bin, k < ch.width ? x[k] : 1.0f);
      }
      view.byteLength = bin.size() - view.byteOffset;
      view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
      model.bufferViews.push_back(view);
      gltf::Accessor a;
      a.bufferView = static_cast<int>(model.bufferViews.size() - 1);
      a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
      a.count = nv;
      a.type = width == 2 ? TINYGLTF_TYPE_VEC2 : width == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
      model.accessors.push_back(a);
      channel_accessors.emplace_back(ch.name, static_cast<int>(model.accessors.size() - 1));
    }
  }

  const bool small = nv <= 65535;
  std::vector<std::pair<int32_t, gltf::Mesh>> out_meshes;  // per part (ascending), its mesh
  for (const auto& [key, corners] : groups) {
    const int32_t l = key.second;
    if (corners.empty()) continue;
    while (bin.size() % 4) bin.push_back(0);
    gltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bin.size();
    for (uint32_t c : corners) small ? append(bin, static_cast<uint16_t>(c)) : append(bin, c);
    view.byteLength = bin.size() - view.byteOffset;
    view.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    model.bufferViews.push_back(view);
    gltf::Accessor a;
    a.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    a.byteOffset = 0;
    a.componentType = small ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = corners.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    model.accessors.push_back(a);
    gltf::Primitive prim;
    prim.attributes["POSITION"] = 0;
    for (const auto& [name, accessor] : channel_accessors) {
      if (writes(l, name)) prim.attributes[name] = accessor;
    }
    prim.indices = static_cast<int>(model.accessors.size() - 1);
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = l >= 0 ? l : -1;
    if (out_meshes.empty() || out_meshes.back().first != key.first) out_meshes.push_back({key.first, {}});
    out_meshes.back().second.primitives.push_back(prim);
  }
  if (out_meshes.empty()) out_meshes.push_back({-1, {}});
  while (bin.size() % 4) bin.push_back(0);

  // The input's materials, textures and images as they were, the images' bytes embedded.
  if (assets) {
    model.materials = assets->materials;
    model.textures = assets->textures;
    model.samplers = assets->samplers;
    model.extensionsUsed = assets->extensions_used;
    model.asset.copyright = assets->copyright;
    model.extensionsRequired = assets->extensions_required;
    std::vector<int> image_index(assets->images.size(), -1);  // in the output; -1: left out
    for (size_t i = 0; i < assets->images.size(); ++i) {
      if (!assets->refused[i].empty()) continue;
      gltf::Image image = assets->images[i];
      const std::vector<unsigned char>& bytes = assets->image_bytes[i];
      if (!bytes.empty()) {
        while (bin.size() % 4) bin.push_back(0);
        gltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = bin.size();
        bin.insert(bin.end(), bytes.begin(), bytes.end());
        view.byteLength = bytes.size();
        model.bufferViews.push_back(view);
        image.bufferView = static_cast<int>(model.bufferViews.size() - 1);
        image.uri.clear();
      } else {
        image.bufferView = -1;
      }
      model.images.push_back(std::move(image));
      image_index[i] = static_cast<int>(model.images.size() - 1);
    }
    // A texture of an image left out has no source (glTF allows it), and no material refers to it.
    std::vector<bool> sourceless(model.textures.size(), false);
    for (size_t t = 0; t < model.textures.size(); ++t) {
      int& source = model.textures[t].source;
      if (source < 0) continue;
      sourceless[t] = image_index[static_cast<size_t>(source)] < 0;
      source = image_index[static_cast<size_t>(source)];
      // Kept so that later indices hold; named, since tinygltf writes an empty texture as null.
      if (sourceless[t] && model.textures[t].name.empty()) model.textures[t].name = "image left out (not PNG or JPEG)";
    }
    auto unref = [&sourceless](int& index) {
      if (index >= 0 && static_cast<size_t>(index) < sourceless.size() && sourceless[static_cast<size_t>(index)])
        index = -1;
    };
    for (gltf::Material& m : model.materials) {
      unref(m.pbrMetallicRoughness.baseColorTexture.index);
      unref(m.pbrMetallicRoughness.metallicRoughnessTexture.index);
      unref(m.normalTexture.index);
      unref(m.occlusionTexture.index);
      unref(m.emissiveTexture.index);
    }
    while (bin.size() % 4) bin.push_back(0);
  }
  // Materials 0..max label: carried over where given, generic otherwise (coloured like the faces).
  std::map<std::string, int> embedded;  // a base colour texture's source -> its texture index
  const int32_t max_label = label.empty() ? -1 : *std::max_element(label.begin(), label.end());
  for (int32_t l = assets ? static_cast<int32_t>(model.materials.size()) : 0; l <= max_label; ++l) {
    gltf::Material g;
    MaterialInfo m;
    if (options.materials && l < static_cast<int32_t>(options.materials->size())) {
      m = (*options.materials)[l];
    } else {
      m.name = "region-" + std::to_string(l);
      m.metallic = 0.0;
      m.roughness = 0.8;
      m.base_color = {0.8, 0.8, 0.8, 1.0};
      if (options.face_colors) {
        for (auto f : mesh.faces()) {
          if (label[f.idx()] != l) continue;
          const Rgb& c = (*options.face_colors)[f.idx()];
          m.base_color = {srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]), 1.0};
          break;
        }
      }
    }
    g.name = utf8_name(m.name);
    g.pbrMetallicRoughness.baseColorFactor.assign(m.base_color.begin(), m.base_color.end());
    g.pbrMetallicRoughness.metallicFactor = m.metallic;
    g.pbrMetallicRoughness.roughnessFactor = m.roughness;
    g.doubleSided = m.double_sided;
    if (m.alpha_mode == AlphaMode::kBlend) g.alphaMode = "BLEND";
    if (m.alpha_mode == AlphaMode::kMask) {
      g.alphaMode = "MASK";
      g.alphaCutoff = m.alpha_cutoff;
    }
    // A base colour texture the input held otherwise (an OBJ library's map_Kd): embedded as an image.
    const EncodedImage* texture =
        options.base_color_textures && l >= 0 && static_cast<size_t>(l) < options.base_color_textures->size()
            ? &(*options.base_color_textures)[static_cast<size_t>(l)]
            : nullptr;
    // glTF's core images are PNG and JPEG: others (TGA, BMP) are left out; so is a texture the faces have no
    // texture coordinates to sample (an OBJ whose library names a map_Kd and whose faces have no vt): the
    // glTF validator refuses a material whose texture its primitive cannot read.
    const bool sampled = attr && attr->channel("TEXCOORD_0");
    const bool embeddable = !assets && texture && !texture->bytes.empty() && sampled &&
                            (texture->mime == "image/png" || texture->mime == "image/jpeg");
    if (embeddable && embedded.count(texture->source)) {
      g.pbrMetallicRoughness.baseColorTexture.index = embedded.at(texture->source);  // one image, several materials
    } else if (embeddable) {
      while (bin.size() % 4) bin.push_back(0);
      gltf::BufferView view;
      view.buffer = 0;
      view.byteOffset = bin.size();
      bin.insert(bin.end(), texture->bytes.begin(), texture->bytes.end());
      view.byteLength = texture->bytes.size();
      model.bufferViews.push_back(view);
      gltf::Image image;
      image.bufferView = static_cast<int>(model.bufferViews.size() - 1);
      image.mimeType = texture->mime;
      image.name = utf8_name(std::filesystem::path(texture->source).filename().string());
      model.images.push_back(std::move(image));
      gltf::Texture t;
      t.source = static_cast<int>(model.images.size() - 1);
      model.textures.push_back(t);
      g.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(model.textures.size() - 1);
      embedded[texture->source] = g.pbrMetallicRoughness.baseColorTexture.index;
    }
    model.materials.push_back(g);
  }
  while (bin.size() % 4) bin.push_back(0);
  // A node per part, named as its object, instancing the part's mesh, named as its group; without names, one.
  gltf::Scene scene;
  for (auto& [p, m] : out_meshes) {
    gltf::Node node;
    if (p >= 0) {
      node.name = utf8_name((*options.names)[static_cast<size_t>(p)].object);
      m.name = utf8_name((*options.names)[static_cast<size_t>(p)].group);
    }
    node.mesh = static_cast<int>(model.meshes.size());
    model.meshes.push_back(std::move(m));
    scene.nodes.push_back(static_cast<int>(model.nodes.size()));
    model.nodes.push_back(std::move(node));
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  model.buffers.push_back(std::move(buffer));

  std::ostringstream text;
  gltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, text, /*prettyPrint=*/!binary, binary)) {
    throw IoError(Kind::kWrite, path, "cannot be serialised as glTF");
  }
  return text.str();
}

}  // namespace basin::detail
