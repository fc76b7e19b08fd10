// The per-file work of `basin decimate` and `basin segment` (see mesh_work.hpp).
#include "mesh_work.hpp"

#include "basin/attribute_transfer.hpp"
#include "basin/error.hpp"
#include "volume_input.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <future>

namespace basin::cli {

std::vector<Rgb> region_colours(const std::vector<int32_t>& labels) {
  std::vector<Rgb> colours(labels.size());
  for (size_t f = 0; f < colours.size(); ++f) colours[f] = region_colour(labels[f]);
  return colours;
}

void SegmentWork::add_to(CLI::App& app) {
  app.add_flag("--binary", binary, "Binary output where the format has it (ply, stl)");
  seg.add_to(app);
  load.add_to(app);
}

FileResult SegmentWork::run(const std::string& input, const std::string& output) const {
  seg.to_options();  // bad flags fail before the file is read
  refuse_overwrite(input, output);
  const LoadedMesh in = load_mesh(input, load.to_options());
  const Segmentation s = seg.run(in.mesh);
  const std::vector<Rgb> colours = region_colours(s.face_labels);
  SaveOptions so;
  so.binary = binary;
  so.exact_coordinates = in.report.beyond_float;  // the input's own positions, as precise as they matter
  so.face_colors = &colours;
  save_mesh(in.mesh, output, so);
  FileResult r;
  r.faces_in = r.faces_out = in.mesh.n_faces();
  r.regions = s.regions.size();
  r.warnings = in.report.warnings();
  r.files_read = in.report.files_read;
  return r;
}

void DecimateWork::add_to(CLI::App& app) {
  app_ = &app;
  CLI::Option* ratio_option = nullptr;
  CLI::Option* faces_option = nullptr;
  for (const auto& row : decimate_option_table()) {
    const std::string name = row.name;
    if (name == "policy") {
      // A bare --preserve-boundaries means preserve (finish_parse); a name is checked by to_options.
      preserve_option_ =
          app.add_option(row.flag, preserve, row.doc)->expected(0, 1)->check(choice_check(row.choices));
      continue;
    }
    CLI::Option* option = add_table_option(app, row, values);
    if (name == "ratio") ratio_option = option;
    if (name == "max_error") max_error_option_ = option;
    if (name == "keep_borders") keep_borders_option_ = option;
    if (name == "target_faces") {
      option->excludes(ratio_option);
      faces_option = option;
    }
  }
  app.add_flag("--binary", binary, "Binary output where the format has it (ply, stl)");
  app.add_option(
         "--labels-from", labels_source,
         "An input with 2+ materials (glTF, OBJ usemtl): auto keeps their boundaries besides the regions', "
         "materials keeps theirs alone (no segmentation), segmentation ignores them")
      ->capture_default_str();
  // The chain's ratios are its targets: --ratio and --faces would be ignored, so they are refused beside it.
  app.add_option("--lods", lods,
                 "A LOD chain in one run: ratios, decreasing (0.5,0.25,0.1); writes OUT's <stem>_LOD1.<ext>, "
                 "_LOD2, ... instead of OUT")
      ->excludes(ratio_option)
      ->excludes(faces_option)
      ->check([](const std::string& v) { return v.empty() ? std::string("an empty list (give ratios)") : ""; });
  seg.add_to(app);
  crease.add_to(app);
  load.add_to(app);
}

std::vector<double> DecimateWork::lod_ratios() const {
  std::vector<double> out;
  if (lods.empty()) return out;
  size_t at = 0;
  while (at <= lods.size()) {
    const size_t comma = std::min(lods.find(',', at), lods.size());
    const std::string item = lods.substr(at, comma - at);
    char* end = nullptr;
    const double r = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !(r > 0 && r < 1) ||
        (!out.empty() && !(r < out.back()))) {
      throw UsageError("--lods needs decreasing ratios in (0, 1), comma-separated (e.g. 0.5,0.25,0.1), not '" +
                       lods + "'");
    }
    out.push_back(r);
    at = comma + 1;
  }
  return out;
}

void DecimateWork::refuse_overwriting_input(const std::string& input, const std::string& output) const {
  const size_t levels = lod_ratios().size();
  refuse_unwritable_format(output);  // OUT names the format of every level
  if (levels == 0) refuse_output(input, output);
  for (size_t i = 0; i < levels; ++i) refuse_output(input, lod_path(output, i));
}

std::string lod_path(const std::string& output, size_t level) {
  const std::filesystem::path p(output);
  const std::string name = p.stem().string() + "_LOD" + std::to_string(level + 1) + p.extension().string();
  return (p.parent_path() / name).string();
}

std::vector<Lod> DecimateWork::run_lods(LoadedMesh& in, const DecimateOptions& o, const std::string& input,
                                        const std::string& output) const {
  const std::vector<double> ratios = lod_ratios();
  (void)input;
  std::vector<Lod> levels = decimate_lods(in.mesh, in.attributes, o, ratios);
  const std::vector<EncodedImage> textures = base_color_textures_for(in, output);  // the same for every level
  // The levels are written at once, the deepest on this thread (a level's file is its own).
  std::vector<std::future<void>> saving;
  for (size_t i = 0; i + 1 < levels.size(); ++i) {
    saving.push_back(std::async(std::launch::async, [&, i]() {
      save(levels[i].mesh, levels[i].report, lod_path(output, i), &in, &levels[i].attributes, &textures);
    }));
  }
  const size_t last = levels.size() - 1;
  save(levels[last].mesh, levels[last].report, lod_path(output, last), &in, &levels[last].attributes, &textures);
  for (std::future<void>& s : saving) s.get();  // rethrows what a save threw
  return levels;
}

std::vector<int32_t> DecimateWork::labels_from(const Mesh& mesh, const Segmentation& s, size_t* regions) const {
  if (!crease.enabled(seg.segment_mode())) {
    if (regions) *regions = s.region_count();
    return s.face_labels;
  }
  CreaseMergeReport report;
  std::vector<int32_t> labels = merge_smooth_boundaries(mesh, s.face_labels, crease.to_options(), &report);
  if (regions) *regions = report.regions_after;
  return labels;
}

void DecimateWork::finish_parse() {
  if (preserve_option_ != nullptr && preserve_option_->count() > 0 && preserve.empty()) preserve = "preserve";
}

DecimateOptions DecimateWork::to_options() const {
  DecimateOptions o = values;
  lod_ratios();  // a bad list fails before the file is read
  o.policy = preserve.empty() ? BoundaryPolicy::kNone : parse_boundary_policy(preserve);
  validate(o);
  crease.to_options();  // bad crease-merge flags fail before the file is read
  parse_labels_from(labels_source);
  if (o.max_error_absolute && (max_error_option_ == nullptr || max_error_option_->count() == 0)) {
    throw UsageError("--absolute needs --max-error");
  }
  if (app_ != nullptr) {
    if (o.cost != CostKind::kCurvatureWeighted) {
      refuse_given(*app_, {"--curvature-weight"}, "needs --cost curvature (the quadric cost has no curvature term)");
    }
    if (o.policy != BoundaryPolicy::kPreserve) {
      refuse_given(*app_, {"--preserve-feature-angle", "--curve-vertex-share"},
                   "applies to --preserve-boundaries preserve only");
    }
  }
  return o;
}

std::string DecimateWork::why_unsegmented(bool writes_labels, const std::string& labels_flag) const {
  if (parse_labels_from(labels_source) == LabelsFrom::kMaterials) {
    return "--labels-from materials makes the materials the regions (nothing is segmented)";
  }
  if (segments() || writes_labels) return "";
  return "nothing is segmented without --preserve-boundaries" + (labels_flag.empty() ? "" : " or " + labels_flag);
}

void DecimateWork::refuse_unused_segmentation(const std::string& why) const {
  if (why.empty()) {
    crease.refuse_unused(seg.segment_mode());
    return;
  }
  seg.refuse_unused(why);
  crease.refuse_unused(why);
}

namespace {
/// Whether a material of `in` names a texture file (an OBJ library's map_Kd, a PLY's TextureFile).
bool names_texture_files(const LoadedMesh& in) {
  return std::any_of(in.materials.begin(), in.materials.end(),
                     [](const MaterialInfo& m) { return !m.texture_file.empty(); });
}
}  // namespace

std::vector<EncodedImage> base_color_textures_for(const LoadedMesh& in, const std::string& output) {
  const std::filesystem::path ext = std::filesystem::path(output).extension();
  std::string e = ext.string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool to_gltf = e == ".gltf" || e == ".glb";
  // Every output that holds textures needs them but those that copy the input's own: a glTF output writes a
  // glTF input's assets unchanged, an OBJ output an OBJ input's libraries; OFF and STL hold none. Materials
  // that are names alone (an OBJ's usemtl with no library) have none: an OBJ output names them in usemtl
  // lines, as the input did, with no library of its own to make them up.
  const bool holds = to_gltf || e == ".obj" || e == ".ply";
  const bool copies = (in.gltf_assets && to_gltf) || (!in.material_libraries.empty() && e == ".obj");
  const bool names_only = !in.gltf_assets && in.material_libraries.empty() && !names_texture_files(in);
  if (in.materials.empty() || !holds || copies || names_only) return {};
  return base_color_textures(in);
}

void InputCarried::apply(SaveOptions& so, const LoadedMesh& in, const std::vector<int32_t>& source_face,
                         const CornerAttributes* attributes, const std::string& output,
                         const std::vector<EncodedImage>* textures) {
  // A textured asset's faces keep the materials they had, each the material of the input face it was.
  if (!in.attributes.empty()) so.attributes = attributes ? attributes : &in.attributes;
  if (in.gltf_assets) so.gltf_assets = in.gltf_assets.get();
  if (!in.material_libraries.empty()) so.material_libraries = &in.material_libraries;
  so.inputs = &in.report.files_read;  // never replaced by a texture or library written beside the output
  // A PLY's TextureFile is a material too, and so is an OBJ's usemtl that no library defines (its name).
  if (in.gltf_assets || !in.material_libraries.empty() || names_texture_files(in) || !in.face_materials.empty()) {
    face_material.assign(source_face.size(), -1);
    if (!in.face_materials.empty()) {
      for (size_t f = 0; f < face_material.size(); ++f) {
        face_material[f] = in.face_materials[static_cast<size_t>(source_face[f])];
      }
    }
    so.face_labels = &face_material;
    so.materials = &in.materials;
  }
  // Names go with the faces as materials do, without constraining the decimation: an output face is an input
  // face, and a writer parts its faces by name.
  if (!in.face_names.empty()) {
    face_name.resize(source_face.size());
    for (size_t f = 0; f < face_name.size(); ++f)
      face_name[f] = in.face_names[static_cast<size_t>(source_face[f])];
    so.face_names = &face_name;
    so.names = &in.names;
  }
  // Base colour textures go to an output whose format holds them otherwise (OBJ to glTF, glTF to OBJ).
  if (so.face_labels && !in.materials.empty()) {
    if (!textures) {
      own_textures = base_color_textures_for(in, output);
      textures = &own_textures;
    }
    if (!textures->empty()) so.base_color_textures = textures;
  }
}

void DecimateWork::save(const Mesh& mesh, const DecimateReport& report, const std::string& output,
                        const LoadedMesh* in, const CornerAttributes* attributes,
                        const std::vector<EncodedImage>* textures) const {
  SaveOptions so;
  so.binary = binary;
  // Positions as precise as the input's, where a float would round them (LoadReport::beyond_float).
  so.exact_coordinates = in != nullptr && in->report.beyond_float;
  std::vector<Rgb> colours;
  if (!report.face_labels.empty()) {
    colours = region_colours(report.face_labels);
    so.face_colors = &colours;
  }
  InputCarried carried;
  if (in) carried.apply(so, *in, report.source_face, attributes, output, textures);
  save_mesh(mesh, output, so);
}

// A textured asset's open borders are where its parts stop (sheets, cards, the rims of separate pieces), not
// seams to a neighbour tile: held in place they pinned most of what a small multi-part asset keeps at 10%
// (a VR controller of 8 primitives: 4.9% Hausdorff held, 1.8% moving along themselves; on 12 assets at 25, 10
// and 5%, geometric means 0.815x Hausdorff and 0.687x UV error p95; bench/README.md, Textured assets).
// Under preserve every mesh's borders move along themselves, as its region boundaries do: held in place
// besides the boundaries' curves they starved the surface (43 held-out assets, positions only, at 10%:
// preserve / plain Hausdorff 1.511 held, 0.916 moving; the corpus at 1% 1.151 -> 1.099; bench/README.md,
// "Borders under preserve").
DecimateOptions DecimateWork::for_input(DecimateOptions o, const LoadedMesh& in) const {
  const bool moving = !in.attributes.empty() || o.policy == BoundaryPolicy::kPreserve;
  if (moving && (keep_borders_option_ == nullptr || keep_borders_option_->count() == 0)) {
    o.keep_borders = false;
  }
  return o;
}

std::vector<std::string> run_warnings(const DecimateReport& r, const DecimateOptions& o, size_t level,
                                      size_t levels) {
  const std::string lod = levels > 0 ? "LOD" + std::to_string(level + 1) + " " : "";
  std::vector<std::string> w;
  if (r.parts_removed > 0) {
    w.push_back(lod + "removed " + std::to_string(r.parts_removed) + " separate parts (" +
                std::to_string(r.part_faces_removed) +
                " faces) lying within --max-surface-distance of the rest, to reach the target "
                "(--remove-parts=false keeps them)");
  }
  if (r.texture_seams_given_up > 0 && level == 0) {
    w.push_back(
        std::to_string(r.texture_seams_given_up) +
        " texture seam edges not kept as seams (with them the run reached its target only by folding a "
        "part in): the texture may part along them");
  }
  if (r.faces_after > r.target_faces) {
    std::string stop = lod + "stopped at " + std::to_string(r.faces_after) + " faces for a target of " +
                       std::to_string(r.target_faces) + " (" + to_string(r.stop) + ")";
    // A mesh of many open pieces (foliage cards, loose faces) is pinned by its borders when they are kept.
    const size_t locked = r.vertex_kinds[static_cast<int>(VertexKind::kLocked)];
    if (o.keep_borders && 4 * locked > r.vertices_before) {
      stop +=
          ": " + std::to_string(locked) + " of its " + std::to_string(r.vertices_before) +
          " vertices are on mesh borders, which never move (--keep-borders=false lets them move along the "
          "border)";
    }
    w.push_back(std::move(stop));
  }
  return w;
}

std::vector<std::string> run_warnings(const std::vector<Lod>& levels, const DecimateOptions& o) {
  std::vector<std::string> w;
  for (size_t i = 0; i < levels.size(); ++i) {
    for (std::string& line : run_warnings(levels[i].report, o, i, levels.size()))
      w.push_back(std::move(line));
  }
  return w;
}

std::vector<std::string> all_warnings(const LoadedMesh& in, const std::vector<std::string>& lost,
                                      const std::vector<std::string>& run) {
  std::vector<std::string> w = in.report.warnings();
  w.insert(w.end(), lost.begin(), lost.end());
  w.insert(w.end(), run.begin(), run.end());
  return w;
}

DecimateReport decimate_loaded(LoadedMesh& in, const DecimateOptions& options) {
  if (in.attributes.empty()) return decimate(in.mesh, options);
  return decimate(in.mesh, in.attributes, options);
}

FileResult DecimateWork::run(const std::string& input, const std::string& output) const {
  DecimateOptions o = to_options();
  const SegmentOptions seg_options = seg.to_options();
  refuse_overwriting_input(input, output);
  LoadedMesh in = load_mesh(input, load.to_options());
  FileResult r;
  MaterialLabels materials(in, parse_labels_from(labels_source), input);
  if (segments() && !materials.replaces_segmentation()) {
    // As `basin decimate` does without label files: the segmentation's options, never the automatic count.
    const Segmentation s = segment_input(in.mesh, {}, seg_options);
    o.face_labels = labels_from(in.mesh, s, &r.regions);
  }
  o.face_labels = materials.combine(o.face_labels);
  o = for_input(std::move(o), in);
  DecimateReport d;
  std::vector<std::string> ran;
  if (!lods.empty()) {
    const std::vector<Lod> levels = run_lods(in, o, input, output);
    ran = run_warnings(levels, o);
    d = levels.back().report;
  } else {
    d = decimate_loaded(in, o);
    save(in.mesh, d, output, &in);
    ran = run_warnings(d, o);
  }
  r.faces_in = d.faces_before;
  r.faces_out = d.faces_after;
  r.error = d.max_error_relative;
  r.stop = to_string(d.stop);
  r.warnings = all_warnings(in, not_written(in, output), ran);
  r.files_read = in.report.files_read;
  return r;
}

}  // namespace basin::cli
