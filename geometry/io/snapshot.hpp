// Froth snapshots in HDF5 (format "froth-snapshot", version 2; layout in docs/formats.md).
// Lossless: reading a snapshot and writing it again gives a byte-identical file.
#pragma once

#include <string>

#include "geometry/froth.hpp"

namespace froth {

// Version 2 added the sheared box (attributes tilt and strain); version 1 reads as untilted.
// Version 3 added the areas tracked from the last series row (bubbles/row_area, attribute
// row_time); versions 1 and 2 read with none tracked.
constexpr int kSnapshotVersion = 3;

// Writes atomically (PATH.tmp, fsync, rename; atomic_file.hpp): an existing file at path is
// replaced only by a complete one. With verify, the written file is read back and compared
// before it replaces anything (checkpoints). Throws InputError if the file cannot be created
// (no such directory, no permission), ResourceError if the machine fails the write (full disk,
// file size limit, I/O error, a file that does not read back).
void write_snapshot(const Froth& f, const std::string& path, bool verify = false);

// Throws InputError naming what is wrong for a missing, truncated, foreign or damaged file.
Froth read_snapshot(const std::string& path);

}  // namespace froth
