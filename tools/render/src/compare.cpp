// basin compare: three decimations of one mesh to one face count, measured against the input and pictured.
#include "basin/compare.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "basin/error.hpp"
#include "basin/io.hpp"

namespace basin {

namespace {

constexpr BoundaryPolicy kMethods[] = {BoundaryPolicy::kNone, BoundaryPolicy::kLock,
                                       BoundaryPolicy::kPreserve};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<int> as_int(const std::vector<int32_t>& v) {
  return std::vector<int>(v.begin(), v.end());
}

// A fixed palette of well-separated colours for when the caller gives none.
Rgb palette_colour(int label) {
  static const Rgb kPalette[] = {{228, 26, 28},   {55, 126, 184}, {77, 175, 74}, {152, 78, 163},
                                 {255, 127, 0},   {230, 200, 50}, {166, 86, 40}, {247, 129, 191},
                                 {100, 200, 200}, {140, 140, 60}, {60, 60, 160}, {200, 120, 120}};
  const int n = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);
  return kPalette[((label % n) + n) % n];
}

// "12.3456" style: a distance as a percentage of the diagonal, four significant figures.
std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "n/a";
  if (std::abs(fraction) < 1e-12) return "0%";  // rounding noise of an exact match
  std::ostringstream s;
  s << std::setprecision(4) << fraction * 100 << "%";
  return s.str();
}

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json one_sided(const OneSided& o) {
  return {{"max", o.max}, {"mean", o.mean}, {"rms", o.rms}};
}

}  // namespace

std::string method_picture_name(const Comparison& c, size_t run, size_t method) {
  const std::string name = to_string(c.runs.at(run).methods.at(method).policy);
  if (c.runs.size() == 1) return name + ".png";
  std::ostringstream s;
  s << name << "-" << c.runs[run].ratio << ".png";
  return s.str();
}

Comparison compare_decimations(const Mesh& input, const CompareOptions& o) {
  if (o.ratios.empty()) throw OptionError("compare: no ratio given");
  for (double r : o.ratios) {
    if (!(r > 0 && r <= 1)) throw OptionError("compare: every ratio must be in (0, 1]");
  }
  if (!(o.boundary_tolerance > 0) || !(o.boundary_spacing > 0)) {
    throw OptionError("compare: the boundary tolerance and sample spacing must be > 0");
  }
  if (input.n_faces() == 0) throw MeshError("compare: the input mesh has no face");
  Comparison c;
  c.options = o;
  c.faces = input.n_faces();
  c.vertices = input.n_vertices();
  c.diagonal = bbox_diagonal(input);
  if (o.face_labels.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    const Segmentation seg = segment(input, o.segment);
    c.seconds_segment = seconds_since(t0);
    c.segmented_regions = seg.region_count();
    c.face_labels = o.merge_smooth_boundaries ? merge_smooth_boundaries(input, seg.face_labels, o.crease_merge)
                                              : seg.face_labels;
    c.seconds_segment = seconds_since(t0);
    c.segmented = true;
  } else {
    if (o.face_labels.size() != input.n_faces()) {
      throw OptionError("compare: " + std::to_string(o.face_labels.size()) + " face labels for a mesh of " +
                        std::to_string(input.n_faces()) + " faces");
    }
    c.face_labels = o.face_labels;
  }
  std::vector<int32_t> distinct(c.face_labels);
  std::sort(distinct.begin(), distinct.end());
  c.regions = static_cast<size_t>(std::unique(distinct.begin(), distinct.end()) - distinct.begin());

  // What is measured on every output: the input's region boundaries and creases, against the output's edges.
  const std::vector<Segment3> boundary = label_boundary_segments(input, as_int(c.face_labels));
  const std::vector<Segment3> creases = sharp_edge_segments(input, o.crease_angle_deg);
  const double tol = o.boundary_tolerance * c.diagonal, spacing = o.boundary_spacing * c.diagonal;
  for (const Segment3& s : boundary) c.boundary_length += (s.b - s.a).norm();
  for (const Segment3& s : creases) c.crease_length += (s.b - s.a).norm();

  const bool attributed = o.attributes && !o.attributes->empty();
  for (double ratio : o.ratios) {
    RatioResult run;
    run.ratio = ratio;
    for (BoundaryPolicy policy : kMethods) {
      MethodResult m;
      m.policy = policy;
      m.mesh = input;
      DecimateOptions d;
      d.ratio = ratio;
      d.policy = policy;
      d.face_labels = c.face_labels;  // carried along by `none` too, so its output can be coloured
      d.placement = o.placement;
      // As basin decimate --preserve-boundaries: under preserve the mesh borders move along themselves.
      d.keep_borders = o.keep_borders && policy != BoundaryPolicy::kPreserve;
      const auto t0 = std::chrono::steady_clock::now();
      if (attributed) {
        m.attributes = *o.attributes;
        m.report = decimate(m.mesh, m.attributes, d);
      } else {
        m.report = decimate(m.mesh, d);
      }
      m.seconds = seconds_since(t0);
      run.target_faces = m.report.target_faces;
      m.surface = compare_surfaces(input, m.mesh, o.samples);
      if (attributed) {
        for (const AttributeChannel& ch : o.attributes->channels) {
          const bool uv = ch.kind == AttributeKind::kTexcoord && !m.has_uv_error;
          const bool normal = ch.kind == AttributeKind::kNormal && !m.has_normal_error;
          if (!uv && !normal) continue;
          const AttributeError e = attribute_error(input, *o.attributes, m.mesh, m.attributes, ch.name, o.samples);
          (uv ? m.uv_error : m.normal_error) = e;
          (uv ? m.has_uv_error : m.has_normal_error) = true;
        }
      }
      const std::vector<Segment3> edges = mesh_edge_segments(m.mesh);
      m.boundary = boundary_keeping(boundary, edges, tol, spacing);
      m.creases = boundary_keeping(creases, edges, tol, spacing);
      run.methods.push_back(std::move(m));
    }
    c.runs.push_back(std::move(run));
  }
  return c;
}

std::string comparison_markdown(const Comparison& c, const std::string& input_name) {
  std::ostringstream s;
  s << "# basin compare: " << input_name << "\n\n"
    << c.faces << " faces, " << c.vertices << " vertices, bounding-box diagonal " << c.diagonal << "; "
    << c.regions << " regions ("
    << (!c.segmented ? std::string("given labels")
        : c.options.merge_smooth_boundaries
            ? "watershed segmentation of " + std::to_string(c.segmented_regions) +
                  " regions, boundaries snapped onto creases and regions merged across smooth boundaries, " +
                  fixed(c.seconds_segment, 3) + " s"
            : "watershed segmentation, " + fixed(c.seconds_segment, 3) + " s")
    << ").\n\n"
    << "Distances are in percent of the input's bounding-box diagonal, from " << c.options.samples.samples
    << " area-weighted samples each way (seed " << c.options.samples.seed
    << "). *Boundary kept* is the fraction of "
    << "the input's region boundaries (length " << fixed(c.boundary_length, 4) << ") within "
    << percent(c.options.boundary_tolerance)
    << " of the diagonal of an output edge; *crease kept* the same for "
    << "the input's edges sharper than " << c.options.crease_angle_deg << " degrees (length "
    << fixed(c.crease_length, 4) << ").\n";
  for (size_t r = 0; r < c.runs.size(); ++r) {
    const RatioResult& run = c.runs[r];
    s << "\n## Ratio " << run.ratio << " (target " << run.target_faces << " faces)\n\n"
      << "| method | faces | Hausdorff | RMS | normal deviation mean / 95% (deg) | boundary kept | "
         "boundary Hausdorff | crease kept | time (s) | stop | picture |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (size_t k = 0; k < run.methods.size(); ++k) {
      const MethodResult& m = run.methods[k];
      s << "| " << to_string(m.policy) << " | " << m.report.faces_after << " | "
        << percent(m.surface.distance.hausdorff) << " | " << percent(m.surface.distance.rms) << " | "
        << fixed(m.surface.normals.mean_deg, 2) << " / " << fixed(m.surface.normals.p95_deg, 2) << " | "
        << (c.boundary_length > 0 ? fixed(m.boundary.kept_fraction, 4) : "n/a") << " | "
        << (c.boundary_length > 0 ? percent(m.boundary.hausdorff / c.diagonal) : "n/a") << " | "
        << (c.crease_length > 0 ? fixed(m.creases.kept_fraction, 4) : "n/a") << " | " << fixed(m.seconds, 3)
        << " | " << to_string(m.report.stop) << " | ![" << to_string(m.policy) << "]("
        << method_picture_name(c, r, k) << ") |\n";
    }
    if (!run.methods.empty() && (run.methods[0].has_uv_error || run.methods[0].has_normal_error)) {
      s << "\nAttributes, at samples of each output against the input's closest point (95th percentile / "
           "mean / max): texture coordinates in texture widths, normals in unit-vector lengths.\n\n"
        << "| method | UV error | normal error | seam edges | hard edges given up | texture seams given up |\n"
           "|---|---|---|---|---|---|\n";
      for (const MethodResult& m : run.methods) {
        auto err = [](bool has, const AttributeError& e) {
          return has ? fixed(e.p95, 4) + " / " + fixed(e.mean, 4) + " / " + fixed(e.max, 3) : std::string("n/a");
        };
        s << "| " << to_string(m.policy) << " | " << err(m.has_uv_error, m.uv_error) << " | "
          << err(m.has_normal_error, m.normal_error) << " | " << seam_edge_count(m.report.seam_edges) << " | " << m.report.hard_edges_given_up
          << " | " << m.report.texture_seams_given_up << " |\n";
      }
    }
    for (const MethodResult& m : run.methods) {
      if (m.report.faces_after > run.target_faces) {
        s << "\n`" << to_string(m.policy) << "` stopped at " << m.report.faces_after << " faces ("
          << to_string(m.report.stop) << "; " << m.report.refused.total() << " collapses refused, "
          << m.report.refused.locked << " by the lock): its figures are at a larger face count.\n";
      }
    }
  }
  s << "\nPictures: `segmentation.png` (the input, one colour per region, boundaries in black), one picture "
       "per "
       "method (the output with its edges), `overview.png` (the same side by side: segmentation, none, lock, "
       "preserve; one row per ratio).\n";
  return s.str();
}

std::string comparison_json(const Comparison& c, const std::string& input_name,
                            const std::vector<std::string>& warnings) {
  nlohmann::json j;
  j["input"] = input_name;
  j["warnings"] = warnings;
  j["faces"] = c.faces;
  j["vertices"] = c.vertices;
  j["diagonal"] = c.diagonal;
  j["regions"] = c.regions;
  j["labels"] = c.segmented ? "segmentation" : "given";
  if (c.segmented) {
    j["segmented_regions"] = c.segmented_regions;
    j["crease_merge"] = c.options.merge_smooth_boundaries;
  }
  j["seconds_segment"] = c.seconds_segment;
  j["samples"] = c.options.samples.samples;
  j["seed"] = c.options.samples.seed;
  j["boundary_tolerance"] = c.options.boundary_tolerance;
  j["boundary_spacing"] = c.options.boundary_spacing;
  j["crease_angle_deg"] = c.options.crease_angle_deg;
  j["boundary_length"] = c.boundary_length;
  j["crease_length"] = c.crease_length;
  j["runs"] = nlohmann::json::array();
  for (size_t r = 0; r < c.runs.size(); ++r) {
    const RatioResult& run = c.runs[r];
    nlohmann::json jr{
        {"ratio", run.ratio}, {"target_faces", run.target_faces}, {"methods", nlohmann::json::array()}};
    for (size_t k = 0; k < run.methods.size(); ++k) {
      const MethodResult& m = run.methods[k];
      const DistanceReport& d = m.surface.distance;
      const Refusals& rf = m.report.refused;
      jr["methods"].push_back({
          {"method", to_string(m.policy)},
          {"faces", m.report.faces_after},
          {"vertices", m.report.vertices_after},
          {"stop", to_string(m.report.stop)},
          {"seconds", m.seconds},
          {"hausdorff", d.hausdorff},
          {"mean", d.mean},
          {"rms", d.rms},
          {"forward", one_sided(d.forward)},
          {"backward", one_sided(d.backward)},
          {"normal_mean_deg", m.surface.normals.mean_deg},
          {"normal_p95_deg", m.surface.normals.p95_deg},
          {"normal_max_deg", m.surface.normals.max_deg},
          {"uv_error", m.has_uv_error ? nlohmann::json{{"p95", m.uv_error.p95}, {"mean", m.uv_error.mean},
                                                        {"max", m.uv_error.max}}
                                      : nlohmann::json(nullptr)},
          {"normal_error", m.has_normal_error ? nlohmann::json{{"p95", m.normal_error.p95},
                                                                {"mean", m.normal_error.mean},
                                                                {"max", m.normal_error.max}}
                                              : nlohmann::json(nullptr)},
          {"boundary_kept", m.boundary.kept_fraction},
          {"boundary_hausdorff", number(m.boundary.hausdorff)},
          {"crease_kept", m.creases.kept_fraction},
          {"crease_hausdorff", number(m.creases.hausdorff)},
          {"max_quadric_error_relative", m.report.max_error_relative},
          {"refused",
           {{"locked", rf.locked},
            {"boundary", rf.boundary},
            {"border", rf.border},
            {"topology", rf.topology},
            {"normal_flip", rf.normal_flip},
            {"degenerate", rf.degenerate},
            {"quality", rf.quality},
            {"curve", rf.curve},
            {"distance", rf.distance}}},
          {"picture", method_picture_name(c, r, k)},
      });
    }
    j["runs"].push_back(std::move(jr));
  }
  return j.dump(2) + "\n";
}

void write_comparison(const Comparison& c, const Mesh& input, const std::string& input_name,
                      const std::string& dir, const ReportFiles& files) {
  namespace fs = std::filesystem;
  const auto path = [&](const std::string& name) { return (fs::path(dir) / name).string(); };
  const LabelColours colour_of = files.colours ? files.colours : LabelColours(palette_colour);
  RenderOptions ro;
  ro.width = files.width;
  ro.height = files.height;
  ro.view = files.view;
  ro.y_up = files.y_up;
  for (Mesh::VertexHandle v : input.vertices()) {
    if (!input.is_isolated(v)) ro.frame_points.push_back(input.point(v));
  }
  auto colours_of = [&](const std::vector<int32_t>& labels) {
    std::vector<Rgb> out(labels.size());
    for (size_t f = 0; f < labels.size(); ++f) out[f] = colour_of(labels[f]);
    return out;
  };

  // The input: region colours with the boundaries drawn over them, as the paper's Fig. 18 (a).
  const std::vector<Rgb> in_colours = colours_of(c.face_labels);
  RenderOptions seg = ro;
  seg.face_colours = &in_colours;
  seg.lines.push_back({label_boundary_segments(input, as_int(c.face_labels)), {0, 0, 0}, 2});
  const Image segmentation = render(input, seg);
  write_png(path("segmentation.png"), segmentation);
  // Overview tiles carry captions (the single pictures stay clean).
  const int text_scale = std::max(1, files.height / 240);
  auto captioned = [&](Image img, const std::string& caption) {
    draw_text(img, 4 * text_scale, 4 * text_scale, caption, {0, 0, 0}, text_scale);
    return img;
  };

  // Each output, shaded in its regions' colours with its edges drawn (Fig. 18 (b), (d)).
  std::vector<Image> rows;
  for (size_t r = 0; r < c.runs.size(); ++r) {
    std::ostringstream head;
    head << "input " << c.faces << " faces " << c.regions << " regions";
    std::vector<Image> row{captioned(segmentation, head.str())};
    for (size_t k = 0; k < c.runs[r].methods.size(); ++k) {
      const MethodResult& m = c.runs[r].methods[k];
      RenderOptions mo = ro;
      std::vector<Rgb> out_colours;
      std::vector<int32_t> face_texture;
      if (files.textures && files.textures->any() && !m.attributes.empty() &&
          m.report.source_face.size() == m.mesh.n_faces()) {
        // Textured: each face with the texture of the input face it was.
        for (int32_t g : m.report.source_face) {
          face_texture.push_back(static_cast<size_t>(g) < files.textures->face_texture.size()
                                     ? files.textures->face_texture[static_cast<size_t>(g)]
                                     : -1);
        }
        mo.attributes = &m.attributes;
        mo.textures = &files.textures->textures;
        mo.face_texture = &face_texture;
      } else if (m.report.face_labels.size() == m.mesh.n_faces()) {
        out_colours = colours_of(m.report.face_labels);
        mo.face_colours = &out_colours;
      }
      mo.wireframe = true;
      const Image picture = render(m.mesh, mo);
      write_png(path(method_picture_name(c, r, k)), picture);
      std::ostringstream caption;
      caption << to_string(m.policy) << " " << m.report.faces_after << " faces  hd "
              << percent(m.surface.distance.hausdorff);
      row.push_back(captioned(picture, caption.str()));
    }
    rows.push_back(side_by_side(row, 8));
  }
  write_png(path("overview.png"), stack_rows(rows));
  write_file_atomic(path("report.md"), comparison_markdown(c, input_name));
  write_file_atomic(path("report.json"), comparison_json(c, input_name, files.warnings));
}

}  // namespace basin
