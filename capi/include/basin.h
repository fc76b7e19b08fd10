/* basin C API: watershed segmentation and boundary-keeping decimation over index buffers.
 *
 * Plain C99; no C++ type crosses it and no exception leaves it. Every function that can fail returns a
 * basin_status; on failure basin_last_error() gives a one-line message for this thread. Buffers the library
 * makes come from the caller's allocator (or malloc) and go back through basin_decimate_result_free.
 *
 * Meshes are index buffers, the form asset pipelines hold: positions x,y,z per vertex (float or double,
 * optionally interleaved with a byte stride), three uint32 vertex indices per triangle. The library copies
 * them in; it never keeps a pointer past the call and never writes to them.
 *
 * Faces with a repeated index, and faces with the corners of an earlier face in the same order, add nothing and
 * are skipped; the reports count them (they are never dropped silently) and per-face outputs give them the
 * label -1. Faces that would make the mesh non-manifold where they are (a third face on an edge, a face wound
 * against its neighbour, two parts touching along an edge) are kept on copies of their vertices, as the CLI
 * loads them: the output's source_vertex still names the caller's vertices.
 *
 * Thread safety: calls on different data may run concurrently; basin_last_error is per thread.
 * ABI: option structs begin with struct_size (set by the *_default functions), so a program built against an
 * older header keeps working with a newer library; fields are only ever appended. The structs the library
 * fills (reports, results) have no struct_size: a field appended to one changes the ABI, and the library's
 * minor version and soname with it while the major version is 0 (0.2.0 grew basin_decimate_report and
 * basin_decimate_result, 0.3.0 basin_textured_result: libbasin_c.so.0.3); a program is built against the
 * header of the library it loads. */
#ifndef BASIN_H
#define BASIN_H

#include <stddef.h>
#include <stdint.h>

/* The library is built with hidden visibility; only these functions are exported. */
#if defined(__GNUC__)
#define BASIN_API __attribute__((visibility("default")))
#else
#define BASIN_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The version of this header. basin_version() tells the version of the library actually loaded. */
#define BASIN_VERSION_MAJOR 0
#define BASIN_VERSION_MINOR 3
#define BASIN_VERSION_PATCH 0
#define BASIN_VERSION_STRING "0.3.0"
/* major * 10000 + minor * 100 + patch */
#define BASIN_VERSION_NUMBER (BASIN_VERSION_MAJOR * 10000 + BASIN_VERSION_MINOR * 100 + BASIN_VERSION_PATCH)

/* "0.2.0": the loaded library's version. */
BASIN_API const char* basin_version(void);
/* The loaded library's BASIN_VERSION_NUMBER. Compatible with this header when the major and minor agree. */
BASIN_API uint32_t basin_version_number(void);

typedef enum basin_status {
  BASIN_OK = 0,
  BASIN_ERROR_INVALID_ARGUMENT =
      1, /* a null pointer, a bad count, an option out of range, labels of the wrong length */
  BASIN_ERROR_INVALID_MESH =
      2, /* NaN/Inf coordinate (or one beyond 1e150 in magnitude, whose squares overflow), index out of range, no faces (none left after skipping) */
  BASIN_ERROR_OUT_OF_MEMORY = 3, /* the allocator returned NULL, or an internal allocation failed */
  BASIN_ERROR_CANCELLED = 4,     /* the progress callback returned 0 */
  BASIN_ERROR_INTERNAL = 5       /* a bug: please report the message */
} basin_status;

/* The message of the last call made by this thread: "" when it succeeded. Valid until this thread's next
 * call. */
BASIN_API const char* basin_last_error(void);
/* A static name for a status: "ok", "invalid argument", ... */
BASIN_API const char* basin_status_string(basin_status status);

/* Where buffers come from. alloc returns NULL on failure; free accepts what alloc returned (never NULL). */
typedef struct basin_allocator {
  void* (*alloc)(size_t size, void* user_data);
  void (*free)(void* pointer, void* user_data);
  void* user_data;
} basin_allocator;

typedef enum basin_scalar { BASIN_FLOAT64 = 0, BASIN_FLOAT32 = 1 } basin_scalar;

/* A triangle mesh the caller owns. */
typedef struct basin_mesh {
  const void* positions; /* vertex_count points of three position_type scalars (x, y, z) */
  basin_scalar position_type;
  size_t position_stride;  /* bytes from one vertex to the next; 0 = tightly packed (3 scalars) */
  size_t vertex_count;     /* at most 2^31 - 1 */
  const uint32_t* indices; /* 3 * face_count vertex indices, each < vertex_count */
  size_t face_count;
} basin_mesh;

typedef enum basin_label_kind { BASIN_LABELS_PER_FACE = 0, BASIN_LABELS_PER_VERTEX = 1 } basin_label_kind;

/* Called between stages with the fraction done (0..1); return 0 to cancel (the call then fails with
 * BASIN_ERROR_CANCELLED and writes nothing). basin_decimate_textured and basin_decimate_lods report one 0 -> 1
 * over the whole call (for the lods, over the whole chain, not one per level), never going back. */
typedef int (*basin_progress_fn)(double fraction, void* user_data);

/* ---- Segmentation (basin::segment: heights, watershed, merging) ---- */

typedef enum basin_height {
  BASIN_HEIGHT_COVARIANCE = 0,      /* spectral norm of the normals' covariance (eqs. 4-7) */
  BASIN_HEIGHT_TOTAL = 1,           /* total curvature sqrt(k1^2 + k2^2) of a 2-ring quadric fit (eq. 3) */
  BASIN_HEIGHT_DIHEDRAL = 2,        /* largest exterior angle at a vertex */
  BASIN_HEIGHT_CONCAVE = 3,         /* max(0, -k_min): concave folds only (parts) */
  BASIN_HEIGHT_CONCAVE_DIHEDRAL = 4, /* largest exterior angle of the concave edges */
  BASIN_HEIGHT_AUTO = 5 /* total on the vertex graph; on the edge graph each edge's angle (right angle = 1) */
} basin_height;

typedef enum basin_graph {
  BASIN_GRAPH_VERTEX = 0, /* nodes are vertices (dense meshes) */
  BASIN_GRAPH_EDGE = 1,   /* nodes are edges: the edge-node dual of the paper's 4.3 (sparse meshes) */
  BASIN_GRAPH_AUTO = 2    /* edge graph for sparse meshes, else the vertex graph */
} basin_graph;

typedef enum basin_saliency {
  BASIN_SALIENCY_DEPTH = 0, /* merge by region depth (the paper) */
  BASIN_SALIENCY_VOLUME = 1 /* depth times area fraction */
} basin_saliency;

typedef struct basin_segment_options {
  size_t struct_size;         /* sizeof(basin_segment_options); set by basin_segment_options_default */
  basin_height height;        /* BASIN_HEIGHT_AUTO */
  basin_graph graph;          /* BASIN_GRAPH_AUTO */
  double threshold;           /* 0.03: merge regions shallower than this fraction of the height range, >= 0 */
  double min_depth;           /* 0.014: floor of the applied threshold, in normalised height units, >= 0 */
  int32_t regions;            /* 0; > 0: merge until this many regions remain instead of using threshold */
  double flat;                /* 0: normalised heights below this become 0 (Fig. 8), [0, 1] */
  int32_t smooth;             /* 2: smoothing passes of the height field, 0..10000 */
  double feature_angle_deg;   /* 40: edges sharper than this are creases for smoothing, [0, 180] */
  basin_saliency saliency;    /* BASIN_SALIENCY_DEPTH */
  basin_progress_fn progress; /* NULL */
  void* progress_user_data;
  /* Appended later: a caller built with an older basin.h (a smaller struct_size) gets their defaults. */
  double noise;        /* 0: noise in [0, noise * height range) added to the heights (Fig. 12), [0, 10] */
  uint32_t noise_seed; /* 1: seed of that noise */
} basin_segment_options;

/* What a segmentation found. */
typedef struct basin_segment_report {
  size_t region_count;
  size_t skipped_faces;   /* input faces skipped (repeated index or duplicate face); labelled -1 */
  size_t unused_vertices; /* vertices no face uses; labelled -1 with per-vertex labels */
  basin_graph graph;      /* the graph actually used (never BASIN_GRAPH_AUTO) */
  double seconds;         /* wall time of the whole call */
} basin_segment_report;

BASIN_API void basin_segment_options_default(basin_segment_options* options);

/* Segments `mesh` and writes one region id per face (label_kind BASIN_LABELS_PER_FACE: face_count labels) or
 * per vertex (vertex_count labels) into `labels`, which the caller provides. Regions are numbered 0..n-1 by
 * their smallest face index. `options` NULL means the defaults; `report` may be NULL. */
BASIN_API basin_status basin_segment(const basin_mesh* mesh, const basin_segment_options* options,
                                     basin_label_kind label_kind, int32_t* labels,
                                     basin_segment_report* report);

/* ---- Decimation (basin::decimate: quadric edge collapse keeping region boundaries) ---- */

typedef enum basin_policy {
  BASIN_POLICY_NONE = 0, /* labels travel with the faces but constrain nothing */
  BASIN_POLICY_LOCK = 1, /* no edge joining two labels collapses (the paper's 5.6) */
  BASIN_POLICY_PRESERVE =
      2 /* boundary vertices move only along their boundary; corners of 3+ regions never */
} basin_policy;

typedef enum basin_placement {
  BASIN_PLACEMENT_OPTIMAL = 0, /* quadric minimiser, falling back to an endpoint or the midpoint */
  BASIN_PLACEMENT_ENDPOINT = 1 /* every output vertex is an input vertex, unmoved */
} basin_placement;

typedef enum basin_stop_reason {
  BASIN_STOP_TARGET_REACHED = 0,
  BASIN_STOP_ERROR_BOUND = 1,      /* every collapse left would exceed max_error */
  BASIN_STOP_NO_LEGAL_COLLAPSE = 2 /* every edge left is refused by a constraint or a legality check */
} basin_stop_reason;

/* What PRESERVE gave up to reach its target: each step is taken only when the one before stopped short with
 * no legal collapse left. */
typedef enum basin_relaxation {
  BASIN_RELAXATION_NONE = 0,    /* nothing: every constraint held to the end */
  BASIN_RELAXATION_CREASES = 1, /* creases that are not region boundaries were no longer kept as curves */
  BASIN_RELAXATION_SMALL_REGIONS = 2 /* regions under 1% of the area were merged into a neighbour */
} basin_relaxation;

typedef enum basin_cost {
  BASIN_COST_QUADRIC = 0,  /* Garland-Heckbert quadric error */
  BASIN_COST_CURVATURE = 1 /* quadric error times (1 + curvature_weight * curvature): flat parts go first */
} basin_cost;

typedef struct basin_decimate_options {
  size_t struct_size;          /* sizeof(basin_decimate_options); set by basin_decimate_options_default */
  double ratio;                /* 0.5: keep this fraction of the faces, in (0, 1] */
  size_t target_faces;         /* 0; > 0: stop at this many faces instead (ratio is then not used) */
  double max_error;            /* INFINITY (no bound): stop before a collapse whose error exceeds it */
  int max_error_absolute;      /* 0: max_error is a fraction of the bounding-box diagonal; 1: mesh units */
  basin_policy policy;         /* BASIN_POLICY_NONE; LOCK and PRESERVE need labels */
  basin_placement placement;   /* BASIN_PLACEMENT_OPTIMAL */
  int keep_borders;            /* 1: mesh border vertices never move */
  double curve_weight;         /* 8: weight of border and boundary curves, >= 0 */
  double corner_angle_deg;     /* 60: a curve vertex turning more than this never moves, [0, 180] */
  double feature_angle_deg;    /* 60: with PRESERVE, edges sharper than this are kept as curves; 180 = off */
  double max_normal_angle_deg; /* 60: no face normal turns more than this in one collapse, (0, 180] */
  double min_quality;          /* 0: no collapse creates a face of lower quality (1 = equilateral), [0, 1) */
  basin_progress_fn progress;  /* NULL */
  void* progress_user_data;
  /* Appended later: a caller built with an older basin.h (a smaller struct_size) gets their defaults. */
  double crease_weight;    /* 3: weight of the deviation along a curve that is a crease, >= 0 */
  double curve_tolerance;  /* 0.001: smooth-surface curves move freely this close (diagonals), [0, 1] */
  basin_cost cost;         /* BASIN_COST_QUADRIC */
  double curvature_weight; /* 4: with BASIN_COST_CURVATURE, the weight of the curvature, >= 0 */
  int32_t threads;         /* 0: OpenMP's default; threads for costing edges, 0..1024 (same output) */
  double max_drift_angle_deg; /* 45: no face ends further from its input normal while others can go, (0, 180] */
  double seam_weight;      /* 1: weight of the deviation along a texture or normal seam, >= 0 */
  /* With attributes (basin_decimate_textured, basin_decimate_lods): how much a change of each kind of value
     counts in a collapse's cost, a difference of 1 as this times the diagonal; 0 leaves it out, >= 0. The
     attributes of the kinds weighted above 0 join the cost with all their floats, at most 16 a vertex in all
     (8 texture coordinate sets, or 2 of them, a normal and 2 RGBA colours); more fails with
     BASIN_ERROR_INVALID_ARGUMENT and a message naming the limit (a weight of 0 leaves a kind out). */
  double uv_weight;        /* 0.1: texture coordinates (1 = a texture's width) */
  double normal_weight;    /* 0: unit normals (a difference of 1 is 60 degrees) */
  double color_weight;     /* 0.1: colours (channels in [0, 1]) */
  /* Since 0.2.0: no face ends with its centroid or an edge midpoint farther than this (diagonals) from the
     input surface while others can go (then the limit doubles); 0 = off, else [0.001, 1]. */
  double max_surface_distance; /* 0.01 */
  /* Since 0.2.0: 1: with no collapse left above the target, remove separate parts that lie within
     max_surface_distance of the rest, smallest first (the report's parts_removed); 0: stop short. */
  int remove_parts; /* 1 */
  /* Since 0.2.0: corner_angle_deg for a vertex on seams only (no region boundary or crease), [0, 180]. */
  double seam_corner_angle_deg; /* 80 */
  /* Appended after 0.2.0: edges sharper than crease_angle_deg that are not kept as curves (without
     PRESERVE every crease but a seam) hold their vertices with constraint planes of weight
     crease_plane_weight. */
  double crease_angle_deg;    /* 60: degrees, [0, 180]; 180 = off */
  double crease_plane_weight; /* 8: >= 0; 0 = off */
  /* Appended after 0.2.0: under PRESERVE, where the curves need more than this share of the output's vertices
     (target faces / 2) to stay within curve_tolerance, curve_weight and crease_weight count as at most 1. */
  double curve_vertex_share; /* 1 (only where they need more than the output has): >= 0; 1e9 = off */
} basin_decimate_options;

/* What a decimation did. Counts of faces are those of the mesh after skipping (see above); vertices_before is
 * the caller's vertex_count (not the copies made for faces kept apart), vertices_after the result's. */
typedef struct basin_decimate_report {
  size_t faces_before, faces_after, vertices_before, vertices_after;
  size_t target_faces; /* the face target applied */
  size_t collapses;
  size_t skipped_faces;      /* input faces skipped (repeated index or duplicate face) */
  double max_error;          /* largest error of a collapse made, in mesh units */
  double max_error_relative; /* the same over the bounding-box diagonal */
  basin_stop_reason stop;
  /* Collapses refused, by reason (a refused edge is counted each time it is examined again). */
  size_t refused_locked, refused_boundary, refused_border, refused_topology, refused_normal_flip,
      refused_degenerate, refused_quality, refused_curve, refused_total;
  double seconds_decimate; /* the decimation itself */
  double seconds;          /* wall time of the whole call, conversions included */
  /* Since 0.2.0: what PRESERVE gave up to reach its target (all 0 under the other policies). */
  basin_relaxation relaxation;      /* the last constraint it gave up */
  size_t regions_merged;            /* regions merged into a neighbour (BASIN_RELAXATION_SMALL_REGIONS) */
  size_t corners_removed;           /* input corner vertices (which PRESERVE never moves) not in the output */
  size_t boundary_vertices_removed; /* input vertices on a region boundary (two labels) not in the output */
  /* The largest distance, over the diagonal, of a removed boundary vertex to the output boundary between the
     same two regions (to the output segment that replaced its stretch of curve, else the nearest such segment
     at the stretch's ends); boundaries merged away are not measured. */
  double boundary_deviation;
  /* Regions with a boundary that ends further than curve_tolerance from its course by that measure, or that
     lost a stretch of it; their labels are the result's regions_beyond_tolerance. */
  size_t regions_beyond_tolerance;
  /* Since 0.2.0: collapses refused because a face would end farther than max_surface_distance from the input
     (counted in refused_total too). */
  size_t refused_distance;
  /* Since 0.2.0: separate parts removed to reach the target (remove_parts), and their faces. */
  size_t parts_removed, part_faces_removed;
} basin_decimate_report;

/* The new mesh. All buffers come from the allocator given to basin_decimate and are released together by
 * basin_decimate_result_free. */
typedef struct basin_decimate_result {
  void* positions; /* 3 * vertex_count scalars of the input's position_type, tightly packed */
  basin_scalar position_type;
  size_t vertex_count;
  uint32_t* indices; /* 3 * face_count */
  size_t face_count;
  int32_t* labels;         /* per face or per vertex as given (label_kind); NULL when no labels were given */
  uint32_t* source_vertex; /* per output vertex: its index in the input, to carry other attributes over */
  basin_decimate_report report;
  basin_allocator allocator; /* how the buffers were allocated (filled in by basin_decimate) */
  /* Since 0.2.0: the labels (ascending) of report.regions_beyond_tolerance regions; NULL if there is none. */
  int32_t* regions_beyond_tolerance;
} basin_decimate_result;

BASIN_API void basin_decimate_options_default(basin_decimate_options* options);

/* Decimates `mesh`. `labels` (NULL, or one per face or per vertex as label_kind says) are region ids whose
 * boundaries the policy keeps; they travel with the output. `options` NULL means the defaults, `allocator`
 * NULL means malloc/free. On success *result owns new buffers; on failure it holds none (all NULL). */
BASIN_API basin_status basin_decimate(const basin_mesh* mesh, const int32_t* labels,
                                      basin_label_kind label_kind, const basin_decimate_options* options,
                                      const basin_allocator* allocator, basin_decimate_result* result);

/* Releases the buffers of a result through its allocator and sets them to NULL. NULL or an empty result is
 * fine. */
BASIN_API void basin_decimate_result_free(basin_decimate_result* result);

/* ---- Textured meshes (basin/attribute_transfer.hpp: seams kept, attributes carried) and LOD chains ---- */

typedef enum basin_attribute_kind {
  BASIN_ATTRIBUTE_NORMAL = 0,   /* 3 floats, unit length */
  BASIN_ATTRIBUTE_TEXCOORD = 1, /* 2 floats (u, v) */
  BASIN_ATTRIBUTE_COLOR = 2,    /* 3 or 4 floats */
  BASIN_ATTRIBUTE_TANGENT = 3,  /* 4 floats: unit xyz and the handedness w */
  BASIN_ATTRIBUTE_OTHER = 4     /* interpolated as they are */
} basin_attribute_kind;

/* One per-vertex attribute of a mesh whose vertices are split at its seams, as glTF and GPU buffers hold them
 * (one vertex per position and attribute set). The library joins the vertices at identical positions, so the
 * seams are interior edges kept as curves, and splits the output again. */
typedef struct basin_attribute {
  const float* data; /* vertex_count elements of `width` floats */
  size_t stride;     /* bytes from one vertex to the next; 0 = tightly packed */
  int32_t width;     /* 1..4 */
  basin_attribute_kind kind;
} basin_attribute;

/* A decimated textured mesh: `mesh` as basin_decimate gives it (labels per face), its vertices split where its
 * attributes part, and their attributes. */
typedef struct basin_textured_result {
  basin_decimate_result mesh; /* source_vertex: per output vertex, an input vertex at its position */
  float* attributes;          /* mesh.vertex_count rows of attribute_width floats, the channels in order */
  size_t attribute_width;
  size_t seam_edges;          /* seam edges of the output */
  size_t hard_edges_given_up; /* hard normal edges not kept, to reach the target */
  /* texture and colour seam edges not kept: with them the run reached its target only by folding a part in */
  size_t texture_seams_given_up;
} basin_textured_result;

/* Decimates a mesh with per-vertex attributes (attribute_count 0: positions only). `face_labels` NULL or one
 * per face. On failure *result holds no buffer. */
BASIN_API basin_status basin_decimate_textured(const basin_mesh* mesh, const basin_attribute* attributes,
                                               size_t attribute_count, const int32_t* face_labels,
                                               const basin_decimate_options* options,
                                               const basin_allocator* allocator, basin_textured_result* result);

/* A LOD chain in one run: results[i] is the level at ratios[i] (decreasing, each in (0, 1)) of the input's
 * faces, each level continuing the collapses of the one before; options' ratio and target_faces are not
 * used. `results` holds lod_count results; on failure none holds a buffer. */
BASIN_API basin_status basin_decimate_lods(const basin_mesh* mesh, const basin_attribute* attributes,
                                           size_t attribute_count, const int32_t* face_labels,
                                           const basin_decimate_options* options, const double* ratios,
                                           size_t lod_count, const basin_allocator* allocator,
                                           basin_textured_result* results);

/* Releases a textured result's buffers (NULL or empty is fine). */
BASIN_API void basin_textured_result_free(basin_textured_result* result);

#ifdef __cplusplus
}
#endif

#endif /* BASIN_H */
