#pragma once
// The byte format of the segment-then-decimate fuzz target, shared with its seed generator and with the
// regression tests that replay what it found (tests/fuzz_regression_test.cpp).
//
//   byte 0   bits 0-2 height kind (mod 5), bits 3-4 graph kind (mod 3), bits 5-6 boundary policy (mod 3),
//            bit 7 coordinates as float32 (else int8 / 8)
//   byte 1   bit 0 endpoint placement, bit 1 curvature-weighted cost, bit 2 volume saliency, bit 3 free
//            borders, bit 4 vertex labels (else face labels), bit 5 parts mode (automatic count), bits 6-7
//            smoothing passes
//   byte 2   kept face ratio (b + 1) / 256
//   byte 3   bits 0-3 region count (0: threshold), bits 4-7 threshold b / 16 * 0.2
//   byte 4   bits 0-6 vertex count 3 + b mod 30, bit 7 coordinates times 1e200 (products of them overflow)
//   then     3 coordinates per vertex (1 byte each, or 4 with bit 7 of byte 0)
//   then     3 vertex indices (mod the vertex count) per triangle, up to 96 triangles
#include <cstdint>
#include <cstring>
#include <vector>

#include "basin/decimate.hpp"
#include "basin/mesh.hpp"
#include "basin/segment.hpp"

namespace basin::fuzz {

struct MeshInput {
  MeshArrays arrays;
  SegmentOptions segment;
  bool parts = false;
  DecimateOptions decimate;
  bool vertex_labels = false;
};

/// Decodes an input; false when it is too short to hold the header and the vertices.
inline bool decode_mesh_input(const uint8_t* data, size_t size, MeshInput& in) {
  if (size < 5) return false;
  const uint8_t b0 = data[0], b1 = data[1], b2 = data[2], b3 = data[3];
  const size_t nv = 3 + (data[4] & 127) % 30;
  const double scale = (data[4] & 128) ? 1e200 : 1.0;
  const bool floats = (b0 & 0x80) != 0;
  const size_t coord_bytes = floats ? 4 : 1;
  size_t p = 5;
  if (size < p + 3 * nv * coord_bytes) return false;
  in = MeshInput{};
  in.segment.height = static_cast<HeightKind>((b0 & 7) % 5);
  in.segment.graph = static_cast<GraphKind>(((b0 >> 3) & 3) % 3);
  in.segment.saliency = (b1 & 4) ? Saliency::kVolume : Saliency::kDepth;
  in.segment.smooth = (b1 >> 6) & 3;
  in.segment.regions = b3 & 15;
  in.segment.threshold = (b3 >> 4) / 16.0 * 0.2;
  in.parts = (b1 & 32) != 0;
  in.decimate.policy = static_cast<BoundaryPolicy>(((b0 >> 5) & 3) % 3);
  in.decimate.placement = (b1 & 1) ? Placement::kEndpoint : Placement::kOptimal;
  in.decimate.cost = (b1 & 2) ? CostKind::kCurvatureWeighted : CostKind::kQuadric;
  in.decimate.keep_borders = (b1 & 8) == 0;
  in.decimate.ratio = (b2 + 1) / 256.0;
  in.vertex_labels = (b1 & 16) != 0;
  in.arrays.positions.resize(3 * nv);
  for (size_t i = 0; i < 3 * nv; ++i, p += coord_bytes) {
    if (floats) {
      float f;
      std::memcpy(&f, data + p, 4);
      in.arrays.positions[i] = f * scale;
    } else {
      in.arrays.positions[i] = static_cast<int8_t>(data[p]) / 8.0 * scale;
    }
  }
  for (size_t f = 0; f < 96 && p + 3 <= size; ++f, p += 3) {
    for (int k = 0; k < 3; ++k) in.arrays.triangles.push_back(static_cast<int32_t>(data[p + k] % nv));
  }
  return true;
}

/// Encodes a small mesh (at most 33 vertices, coordinates as float32) with the given header bytes; the
/// inverse of decode_mesh_input for seeds.
inline std::vector<uint8_t> encode_mesh_input(const MeshArrays& a, uint8_t b0, uint8_t b1, uint8_t b2, uint8_t b3) {
  std::vector<uint8_t> out = {static_cast<uint8_t>(b0 | 0x80), b1, b2, b3,
                              static_cast<uint8_t>(a.vertex_count() - 3)};
  for (double x : a.positions) {
    const float f = static_cast<float>(x);
    uint8_t bytes[4];
    std::memcpy(bytes, &f, 4);
    out.insert(out.end(), bytes, bytes + 4);
  }
  for (size_t i = 0; i < a.triangles.size() && i < 3 * 96; ++i) out.push_back(static_cast<uint8_t>(a.triangles[i]));
  return out;
}

}  // namespace basin::fuzz
