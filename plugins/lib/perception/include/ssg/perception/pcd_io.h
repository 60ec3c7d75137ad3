#pragma once

#include <string>

#include "ssg/perception/depth_camera.h"

namespace ssg::perception {

enum class PcdEncoding { kAscii, kBinary };

/// Reads the x, y, z fields of a PCD v0.7 file (DATA ascii or binary; other fields
/// are skipped; binary_compressed is refused). Throws FormatError naming the file and
/// what is wrong for a missing, truncated or malformed file (docs/formats.md).
OrganizedCloud ReadPcd(const std::string& path);

/// Writes x, y, z as F4 fields, keeping width and height (organized) and NaNs.
/// Throws std::runtime_error when the file cannot be written.
void WritePcd(const std::string& path, const OrganizedCloud& cloud,
              PcdEncoding encoding = PcdEncoding::kBinary);

}  // namespace ssg::perception
