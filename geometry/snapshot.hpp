// Froth snapshots in HDF5 (format "froth-snapshot", version 1; layout in docs/snapshot.md).
// Lossless: reading a snapshot and writing it again gives a byte-identical file.
#pragma once

#include <string>

#include "geometry/froth.hpp"

namespace froth {

constexpr int kSnapshotVersion = 1;

// Writes atomically (PATH.tmp then rename). Throws InputError if the file cannot be written.
void write_snapshot(const Froth& f, const std::string& path);

// Throws InputError naming what is wrong for a missing, truncated, foreign or damaged file.
Froth read_snapshot(const std::string& path);

}  // namespace froth
