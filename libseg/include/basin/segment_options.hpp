#pragma once
// The option tables of libseg's stages that front ends set: SegmentOptions (segment.hpp) and
// CreaseMergeOptions (crease_merge.hpp). The CLI's flags, the C API, the Python module and `basin batch` read
// these rows; see option_table.hpp for what a row holds.
#include <vector>

#include "basin/crease_merge.hpp"
#include "basin/option_table.hpp"
#include "basin/segment.hpp"

namespace basin {

/// Every field of SegmentOptions but the progress callback, in the CLI's order.
const std::vector<OptionField<SegmentOptions>>& segment_option_table();
/// Every field of CreaseMergeOptions.
const std::vector<OptionField<CreaseMergeOptions>>& crease_merge_option_table();

/// Throw OptionError naming the first field out of its range (the tables' `name`); segment() and
/// merge_smooth_boundaries() call them on entry.
void validate(const SegmentOptions& options);
void validate(const CreaseMergeOptions& options);

}  // namespace basin
