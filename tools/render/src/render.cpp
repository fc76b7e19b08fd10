// Software z-buffer renderer: orthographic projection, edge-function rasterisation at pixel centres, depth
// kept as the distance towards the eye (larger is nearer), lines depth-tested with a small tolerance so that
// curves lying on the surface show and the ones behind it do not.
#include "basin/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "basin/error.hpp"

namespace basin {

namespace {

constexpr double kMargin = 0.05;  // of the image on each side

struct Camera {
  Vec3 dir;    // from the target towards the eye (unit)
  Vec3 right;  // screen +x
  Vec3 up;     // screen -y (image rows go down)
  double scale = 1, cu = 0, cv = 0;
  int width = 0, height = 0;
  double depth_extent = 1;  // size of the framed points along dir (for the line depth tolerance)

  // Screen position (x right, y down, pixels) and depth of a point.
  Vec3 project(const Vec3& p) const {
    return Vec3(0.5 * width + (OpenMesh::dot(p, right) - cu) * scale,
                0.5 * height - (OpenMesh::dot(p, up) - cv) * scale, OpenMesh::dot(p, dir));
  }
};

// `points` are what the view must hold: the framed box's corners, or the mesh's vertices for a tight fit.
Camera make_camera(View view, bool y_up, const std::vector<Vec3>& points, int width, int height) {
  Vec3 d(1, -1, 1), up_hint(0, 0, 1);
  switch (view) {
    case View::kIso:
      break;
    case View::kFront:
      d = Vec3(0, -1, 0);
      break;
    case View::kBack:
      d = Vec3(0, 1, 0);
      break;
    case View::kLeft:
      d = Vec3(-1, 0, 0);
      break;
    case View::kRight:
      d = Vec3(1, 0, 0);
      break;
    case View::kTop:
      d = Vec3(0, 0, 1), up_hint = Vec3(0, 1, 0);
      break;
    case View::kBottom:
      d = Vec3(0, 0, -1), up_hint = Vec3(0, 1, 0);
      break;
  }
  if (y_up) {  // the z-up frame's directions in a y-up one: up +z -> +y, front -y -> +z
    d = Vec3(d[0], d[2], -d[1]);
    up_hint = Vec3(up_hint[0], up_hint[2], -up_hint[1]);
  }
  Camera c;
  c.dir = d.normalized();
  c.right = OpenMesh::cross(up_hint, c.dir).normalized();
  c.up = OpenMesh::cross(c.dir, c.right);
  c.width = width;
  c.height = height;
  // The points' extent along right and up, scaled to fit inside the margins.
  double ulo = INFINITY, uhi = -INFINITY, vlo = INFINITY, vhi = -INFINITY, slo = INFINITY, shi = -INFINITY;
  for (const Vec3& p : points) {
    const double u = OpenMesh::dot(p, c.right), v = OpenMesh::dot(p, c.up), s = OpenMesh::dot(p, c.dir);
    ulo = std::min(ulo, u), uhi = std::max(uhi, u), vlo = std::min(vlo, v), vhi = std::max(vhi, v);
    slo = std::min(slo, s), shi = std::max(shi, s);
  }
  c.cu = 0.5 * (ulo + uhi);
  c.cv = 0.5 * (vlo + vhi);
  const double sx = (uhi - ulo) > 0 ? width * (1 - 2 * kMargin) / (uhi - ulo) : INFINITY;
  const double sy = (vhi - vlo) > 0 ? height * (1 - 2 * kMargin) / (vhi - vlo) : INFINITY;
  c.scale = std::min(sx, sy);
  if (!std::isfinite(c.scale)) c.scale = 1;  // a single point: any scale frames it
  c.depth_extent = std::max({shi - slo, uhi - ulo, vhi - vlo});
  if (!(c.depth_extent > 0)) c.depth_extent = 1;
  return c;
}

Vec3 face_cross(const Mesh& mesh, Mesh::FaceHandle f) {
  auto h = mesh.halfedge_handle(f);
  const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
  const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  return OpenMesh::cross(b - a, c - a);  // twice the area times the unit normal: area-weighted when summed
}

Vec3 unit_or_zero(const Vec3& v) {
  const double n = v.norm();
  return n > 0 ? v / n : Vec3(0, 0, 0);
}

// Per face, its three corner normals: the area-weighted mean of the normals of the faces around the corner
// that meet this face at less than the crease angle (so a cube stays flat, a sphere goes smooth).
std::vector<Vec3> corner_normals(const Mesh& mesh, const std::vector<Vec3>& face_n, double crease_deg) {
  const double cos_crease = std::cos(crease_deg * M_PI / 180.0);
  std::vector<Vec3> out(3 * mesh.n_faces(), Vec3(0, 0, 0));
  for (Mesh::FaceHandle f : mesh.faces()) {
    const Vec3 nf = unit_or_zero(face_n[f.idx()]);
    int k = 0;
    for (Mesh::VertexHandle v : mesh.fv_range(f)) {
      Vec3 sum(0, 0, 0);
      for (Mesh::FaceHandle g : mesh.vf_range(v)) {
        if (OpenMesh::dot(unit_or_zero(face_n[g.idx()]), nf) >= cos_crease) sum += face_n[g.idx()];
      }
      out[3 * f.idx() + k++] = sum.sqrnorm() > 0 ? unit_or_zero(sum) : nf;
    }
  }
  return out;
}

uint8_t shade_channel(uint8_t c, double s) {
  return static_cast<uint8_t>(std::clamp(std::lround(c * s), 0L, 255L));
}

}  // namespace

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(3 * static_cast<size_t>(w) * h) {
  for (size_t i = 0; i < rgb.size(); i += 3) rgb[i] = fill[0], rgb[i + 1] = fill[1], rgb[i + 2] = fill[2];
}

std::vector<std::string> view_names() {
  return {"iso", "front", "back", "left", "right", "top", "bottom"};
}

View parse_view(const std::string& name) {
  const auto names = view_names();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<View>(i);
  }
  throw OptionError("unknown view '" + name + "' (iso, front, back, left, right, top, bottom)");
}

Shading parse_shading(const std::string& name) {
  if (name == "flat") return Shading::kFlat;
  if (name == "smooth") return Shading::kSmooth;
  if (name == "unlit") return Shading::kUnlit;
  throw OptionError("unknown shading '" + name + "' (flat, smooth, unlit)");
}

std::pair<int, int> parse_image_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 ||
      h < 16 || w > 8192 || h > 8192) {
    throw OptionError("image size must be WxH with each side in 16..8192, not '" + text + "'");
  }
  return {w, h};
}

Image render(const Mesh& mesh, const RenderOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384) {
    throw OptionError("render: the image size must be 1..16384 pixels on each side");
  }
  if (o.face_colours && o.face_colours->size() != mesh.n_faces()) {
    throw MeshError("render: " + std::to_string(o.face_colours->size()) + " face colours for a mesh of " +
                    std::to_string(mesh.n_faces()) + " faces");
  }
  for (const LineSet& l : o.lines) {
    if (l.width < 1 || l.width > 16) throw OptionError("render: the line width must be 1..16 pixels");
  }
  if (mesh.faces().begin() == mesh.faces().end()) throw MeshError("render: the mesh has no face");
  std::vector<Vec3> own;
  if (o.frame_points.empty()) {
    for (Mesh::VertexHandle v : mesh.vertices()) {
      if (!mesh.is_isolated(v)) own.push_back(mesh.point(v));
    }
  }
  const Camera cam = make_camera(o.view, o.y_up, o.frame_points.empty() ? own : o.frame_points, o.width, o.height);
  Image img(o.width, o.height, o.background);
  std::vector<double> depth(static_cast<size_t>(o.width) * o.height, -INFINITY);

  std::vector<Vec3> face_n(mesh.n_faces(), Vec3(0, 0, 0));
  for (Mesh::FaceHandle f : mesh.faces()) face_n[f.idx()] = face_cross(mesh, f);
  std::vector<Vec3> corner_n;
  if (o.shading == Shading::kSmooth) corner_n = corner_normals(mesh, face_n, o.crease_angle_deg);
  // A key light a little above and to the left of the eye; two-sided, so open meshes show their insides lit.
  const Vec3 light = unit_or_zero(cam.dir + cam.up * 0.45 - cam.right * 0.3);
  auto shade = [&](const Vec3& n) { return 0.25 + 0.75 * std::abs(OpenMesh::dot(n, light)); };

  // Texture coordinates per corner, where there is a texture to sample.
  const AttributeChannel* uv_channel = nullptr;
  if (o.attributes && o.textures && o.face_texture && !o.attributes->empty()) {
    if (o.attributes->corners.size() != 3 * mesh.n_faces() || o.face_texture->size() != mesh.n_faces()) {
      throw MeshError("render: the texture attributes do not fit the mesh's faces");
    }
    uv_channel = o.attributes->channel("TEXCOORD_0");
  }
  for (Mesh::FaceHandle f : mesh.faces()) {
    Vec3 s[3];
    int k = 0;
    for (Mesh::VertexHandle v : mesh.fv_range(f)) s[k++] = cam.project(mesh.point(v));
    const Image* tex = nullptr;
    float uv[3][2] = {{0, 0}, {0, 0}, {0, 0}};
    if (uv_channel) {
      const int32_t t = (*o.face_texture)[f.idx()];
      if (t >= 0 && static_cast<size_t>(t) < o.textures->size() && (*o.textures)[t].width > 0) {
        tex = &(*o.textures)[t];
        for (int c = 0; c < 3; ++c) {
          const float* x = o.attributes->wedge(o.attributes->corners[3 * static_cast<size_t>(f.idx()) + c]);
          uv[c][0] = x[uv_channel->offset];
          uv[c][1] = x[uv_channel->offset + 1];
        }
      }
    }
    const double area = (s[1][0] - s[0][0]) * (s[2][1] - s[0][1]) - (s[2][0] - s[0][0]) * (s[1][1] - s[0][1]);
    if (!(std::abs(area) > 1e-12)) continue;  // seen edge-on
    const Rgb base = o.face_colours ? (*o.face_colours)[f.idx()] : o.colour;
    const Vec3 nf = unit_or_zero(face_n[f.idx()]);
    const double flat = o.shading == Shading::kUnlit ? 1.0 : shade(nf);
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({s[0][0], s[1][0], s[2][0]}))));
    const int x1 = std::min(o.width - 1, static_cast<int>(std::ceil(std::max({s[0][0], s[1][0], s[2][0]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({s[0][1], s[1][1], s[2][1]}))));
    const int y1 = std::min(o.height - 1, static_cast<int>(std::ceil(std::max({s[0][1], s[1][1], s[2][1]}))));
    for (int y = y0; y <= y1; ++y) {
      const double py = y + 0.5;
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5;
        // Barycentric weights from the edge functions; dividing by the signed area makes them positive inside
        // for either winding, and pixels on a shared edge are drawn by both faces (no cracks).
        const double w0 =
            ((s[2][0] - s[1][0]) * (py - s[1][1]) - (s[2][1] - s[1][1]) * (px - s[1][0])) / area;
        const double w1 =
            ((s[0][0] - s[2][0]) * (py - s[2][1]) - (s[0][1] - s[2][1]) * (px - s[2][0])) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * s[0][2] + w1 * s[1][2] + w2 * s[2][2];
        double& zb = depth[static_cast<size_t>(y) * o.width + x];
        if (!(z > zb)) continue;
        zb = z;
        double lit = flat;
        if (o.shading == Shading::kSmooth) {
          const Vec3* cn = &corner_n[3 * f.idx()];
          lit = shade(unit_or_zero(cn[0] * w0 + cn[1] * w1 + cn[2] * w2));
        }
        Rgb colour = base;
        if (tex) {
          const double u = w0 * uv[0][0] + w1 * uv[1][0] + w2 * uv[2][0];
          const double v = w0 * uv[0][1] + w1 * uv[1][1] + w2 * uv[2][1];
          auto wrap = [](double t, int n) {
            const int i = static_cast<int>(std::floor((t - std::floor(t)) * n));
            return std::min(std::max(i, 0), n - 1);
          };
          colour = tex->at(wrap(u, tex->width), wrap(v, tex->height));
        }
        img.set(x, y,
                {shade_channel(colour[0], lit), shade_channel(colour[1], lit), shade_channel(colour[2], lit)});
      }
    }
  }

  // Lines: stepped one pixel at a time, each step a width x width square, drawn where no surface lies more
  // than the tolerance in front. The tolerance covers the depth change across a few pixels of a slanted face.
  const double tol = std::max(2e-3 * cam.depth_extent, 3.0 / cam.scale);
  // `plot(x, y)` is called for every covered pixel.
  auto draw = [&](const std::vector<Segment3>& segs, int width, const auto& plot) {
    const int lo = -(width - 1) / 2, hi = width / 2;
    for (const Segment3& seg : segs) {
      const Vec3 a = cam.project(seg.a), b = cam.project(seg.b);
      const int steps =
          static_cast<int>(std::ceil(std::max(std::abs(b[0] - a[0]), std::abs(b[1] - a[1])))) + 1;
      if (steps > 4 * (o.width + o.height)) continue;  // not from a sane scene; nothing to draw
      for (int i = 0; i <= steps; ++i) {
        const Vec3 p = a + (b - a) * (static_cast<double>(i) / steps);
        const int cx = static_cast<int>(std::floor(p[0])), cy = static_cast<int>(std::floor(p[1]));
        for (int dy = lo; dy <= hi; ++dy) {
          for (int dx = lo; dx <= hi; ++dx) {
            const int x = cx + dx, y = cy + dy;
            if (x < 0 || y < 0 || x >= o.width || y >= o.height) continue;
            if (p[2] + tol >= depth[static_cast<size_t>(y) * o.width + x]) plot(x, y);
          }
        }
      }
    }
  };
  if (o.wireframe) {
    // Blended once per pixel, however many edges cross it, so dense meshes stay readable.
    std::vector<uint8_t> covered(depth.size(), 0);
    draw(mesh_edge_segments(mesh), 1,
         [&](int x, int y) { covered[static_cast<size_t>(y) * o.width + x] = 1; });
    const double a = std::clamp(o.wire_opacity, 0.0, 1.0);
    for (int y = 0; y < o.height; ++y) {
      for (int x = 0; x < o.width; ++x) {
        if (!covered[static_cast<size_t>(y) * o.width + x]) continue;
        const Rgb c = img.at(x, y);
        Rgb m;
        for (int k = 0; k < 3; ++k)
          m[k] = static_cast<uint8_t>(std::lround((1 - a) * c[k] + a * o.wire_colour[k]));
        img.set(x, y, m);
      }
    }
  }
  for (const LineSet& l : o.lines) draw(l.segments, l.width, [&](int x, int y) { img.set(x, y, l.colour); });
  return img;
}

Image side_by_side(const std::vector<Image>& images, int gap, Rgb background) {
  gap = std::max(0, gap);
  int w = gap, h = 0;
  for (const Image& i : images) w += i.width + gap, h = std::max(h, i.height);
  Image out(w, h + 2 * gap, background);
  int x0 = gap;
  for (const Image& i : images) {
    for (int y = 0; y < i.height; ++y) {
      std::copy_n(&i.rgb[3 * static_cast<size_t>(y) * i.width], 3 * static_cast<size_t>(i.width),
                  &out.rgb[3 * (static_cast<size_t>(y + gap) * out.width + x0)]);
    }
    x0 += i.width + gap;
  }
  return out;
}

Image stack_rows(const std::vector<Image>& images, Rgb background) {
  int w = 0, h = 0;
  for (const Image& i : images) w = std::max(w, i.width), h += i.height;
  Image out(w, h, background);
  int y0 = 0;
  for (const Image& i : images) {
    for (int y = 0; y < i.height; ++y) {
      std::copy_n(&i.rgb[3 * static_cast<size_t>(y) * i.width], 3 * static_cast<size_t>(i.width),
                  &out.rgb[3 * static_cast<size_t>(y0 + y) * out.width]);
    }
    y0 += i.height;
  }
  return out;
}

}  // namespace basin
