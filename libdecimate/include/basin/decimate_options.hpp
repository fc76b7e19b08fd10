#pragma once
// The option table of DecimateOptions (decimate.hpp): the CLI's flags, the C API, the Python module and
// `basin batch` read these rows; see option_table.hpp for what a row holds.
#include <vector>

#include "basin/decimate.hpp"
#include "basin/option_table.hpp"

namespace basin {

/// Every field of DecimateOptions but the labels and the progress callback, in the CLI's order.
const std::vector<OptionField<DecimateOptions>>& decimate_option_table();

/// Throws OptionError naming the first field out of its range (the table's `name`); decimate() calls it on
/// entry.
void validate(const DecimateOptions& options);

}  // namespace basin
