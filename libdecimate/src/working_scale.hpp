#pragma once
// Decimation of a mesh far larger or smaller than 1, at a scale the quadrics can hold. The costs are powers
// of the coordinates (a quadric's error is an area times a squared distance, the degeneracy test compares
// eighth powers of edge lengths): a cube of side 1e-200 has squared distances of 1e-400, which are 0 in a
// double, so every collapse costs nothing and every face is degenerate; one of side 1e200 overflows to inf.
// Such a mesh is decimated scaled by a power of two (exact: only the exponents change) to a size in [1, 2),
// and the output scaled back, so it gets the collapses the same shape of size 1 gets. Meshes of sizes in
// [2^-64, 2^64] (where the eighth powers stay in a double's normal range) are decimated as they are.
#include "basin/decimate.hpp"
#include "basin/mesh.hpp"

namespace basin::detail {

/// The power of two to scale `mesh` by for decimation: 0 for a mesh whose largest bounding-box side is in
/// [2^-64, 2^64], or that is empty, of one point or not finite (decimate refuses the last); else the exponent
/// that brings that side into [1, 2).
int working_scale_exponent(const Mesh& mesh);

/// Multiplies every point of `mesh` by 2^exponent.
void scale_points(Mesh& mesh, int exponent);

/// A copy of `mesh` with its points multiplied by 2^exponent.
Mesh scaled_copy(const Mesh& mesh, int exponent);

/// `options` for the mesh scaled by 2^exponent: what is in mesh units (an absolute max_error, the corner
/// values) scaled with it; fractions of the diagonal, angles and counts as they are.
DecimateOptions scaled_options(const DecimateOptions& options, int exponent);

/// The report of a run on the mesh scaled by 2^exponent, in the caller's units: max_error and diagonal.
void unscale_report(DecimateReport& report, int exponent);

}  // namespace basin::detail
