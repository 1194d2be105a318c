#pragma once
// certify.h5: the branch-and-bound's whole search (docs/hdf5-schema.md, "Certificate"): every box
// with its bound, centre value, parent and fate, the near-optimal regions and the gap over time,
// for analysis/certify.py to draw the pruned tree on a 2-D slice.
#include <string>

#include <nlohmann/json.hpp>

#include "liraco/search/branch_and_bound.hpp"

namespace liraco {

// Written whole or not at all (PendingOutput); throws InputError naming the path.
void write_certificate_file(const std::string& path, const Certificate& certificate);

// calibration.json's `certificate` object (without the tree).
nlohmann::json certificate_json(const Certificate& certificate);

}  // namespace liraco
