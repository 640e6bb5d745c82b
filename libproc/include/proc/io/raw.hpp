// RAW height maps: headerless little-endian unsigned 16-bit samples, row
// major, the format Unity and Unreal import. A JSON sidecar (<file>.json)
// records what the bytes cannot: width, height, byte order, whether rows
// were flipped (bottom row first), and any metadata.
//
//   {"format": "raw16", "width": 1025, "height": 1025, "byte_order": "little",
//    "flip_vertical": false, "metadata": {"proc:seed": "7", ...}}
//
// Without a sidecar the reader assumes a square little-endian image, as
// Unity does, and fails if the size is not a square number of samples.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "proc/io/image.hpp"

namespace proc::io {

struct RawOptions {
  bool flipVertical = false;  ///< write the bottom row first (Unity's default orientation)
};

/// Writes a one-channel image as RAW16 plus its sidecar (<path>.json), both
/// atomically and together: into `outputs` if given, else committed at once.
void writeRaw16(const std::string& path, const Image& image, const RawOptions& options = {},
                OutputSet* outputs = nullptr);

/// Reads RAW16 (values in [0, 1]); rows come back top row first whatever the
/// file's orientation. Throws Error(kInput) with the file name for a bad
/// sidecar or a size mismatch.
Image readRaw16(const std::string& path);

/// The parser behind readRaw16, on bytes in memory (the fuzz target's entry).
Image parseRaw16(std::string_view data, std::string_view sidecarJson, const std::string& name);

}  // namespace proc::io
