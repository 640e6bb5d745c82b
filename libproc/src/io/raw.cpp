#include "proc/io/raw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/utf8.hpp"
#include "proc/io/fd_stream.hpp"
#include "proc/io/output_set.hpp"

namespace proc::io {

namespace {

// An optional file (the sidecar) may be missing, but if it is there it is an
// input like any other.
std::string readFile(const std::string& path, bool required) {
  if (!required && inputProblem(path) == "file not found") return {};
  return readInputFile(path);
}

}  // namespace

void writeRaw16(const std::string& path, const Image& image, const RawOptions& options, OutputSet* outputs) {
  PROC_CHECK(image.channels == 1);
  std::string bytes(std::size_t(image.width * image.height) * 2, '\0');
  for (std::int64_t y = 0; y < image.height; ++y) {
    const std::int64_t srcRow = options.flipVertical ? image.height - 1 - y : y;
    for (std::int64_t x = 0; x < image.width; ++x) {
      const float v = image.pixels[std::size_t(srcRow * image.width + x)];
      const auto q = static_cast<std::uint16_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535.0f));
      const std::size_t o = std::size_t(y * image.width + x) * 2;
      bytes[o] = char(q & 0xFF);
      bytes[o + 1] = char(q >> 8);
    }
  }
  nlohmann::ordered_json side;
  side["format"] = "raw16";
  side["width"] = image.width;
  side["height"] = image.height;
  side["byte_order"] = "little";
  side["flip_vertical"] = options.flipVertical;
  side["metadata"] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : image.metadata)
    if (k != "compression") side["metadata"][validUtf8(k)] = validUtf8(v);  // JSON needs UTF-8
  // Both in one set: a reader never finds data without its description.
  OutputSet local;
  OutputSet& set = outputSetOr(outputs, local);
  const std::string sidecar = side.dump(2) + "\n";
  writeAll(set.add(path + ".json").fd(), sidecar.data(), sidecar.size(), path + ".json");
  writeAll(set.add(path).fd(), bytes.data(), bytes.size(), path);
  if (!outputs) local.commit();
}

Image parseRaw16(std::string_view data, std::string_view sidecarJson, const std::string& name) {
  auto bad = [&](const std::string& what) -> Error {
    return Error(ErrorKind::kInput, cat(name, ": ", what));
  };
  Image image;
  image.channels = 1;
  image.storedType = PixelType::kUInt16;
  bool flip = false;
  bool bigEndian = false;
  const std::uint64_t samples = data.size() / 2;
  if (data.size() % 2 != 0) throw bad(cat("RAW16 file has an odd number of bytes (", data.size(), ")"));
  if (!sidecarJson.empty()) {
    nlohmann::json side;
    try {
      side = nlohmann::json::parse(sidecarJson);
    } catch (const nlohmann::json::parse_error& e) {
      throw bad(cat("sidecar ", name, ".json is not valid JSON (byte ", e.byte, ")"));
    } catch (const nlohmann::json::exception& e) {  // e.g. a number out of range
      throw bad(cat("sidecar ", name, ".json: ", e.what()));
    }
    if (!side.is_object()) throw bad("sidecar must be a JSON object");
    auto dimension = [&](const char* key) -> std::int64_t {
      if (!side.contains(key) || !side[key].is_number_integer())
        throw bad(cat("sidecar needs an integer \"", key, "\""));
      const std::int64_t v = side[key].get<std::int64_t>();
      if (v < 1 || v > (std::int64_t{1} << 31))
        throw bad(cat("sidecar \"", key, "\" = ", v, " is out of range"));
      return v;
    };
    image.width = dimension("width");
    image.height = dimension("height");
    if (side.contains("byte_order")) {
      if (!side["byte_order"].is_string()) throw bad("sidecar \"byte_order\" must be \"little\" or \"big\"");
      const std::string order = side["byte_order"].get<std::string>();
      if (order != "little" && order != "big")
        throw bad("sidecar \"byte_order\" must be \"little\" or \"big\"");
      bigEndian = order == "big";
    }
    if (side.contains("flip_vertical")) {
      if (!side["flip_vertical"].is_boolean()) throw bad("sidecar \"flip_vertical\" must be true or false");
      flip = side["flip_vertical"].get<bool>();
    }
    if (side.contains("metadata") && side["metadata"].is_object())
      for (const auto& [k, v] : side["metadata"].items())
        if (v.is_string()) image.metadata.emplace_back(k, v.get<std::string>());
    if (mulSat(std::uint64_t(image.width), std::uint64_t(image.height)) != samples)
      throw bad(cat("sidecar says ", image.width, "x", image.height, " = ",
                    mulSat(std::uint64_t(image.width), std::uint64_t(image.height)),
                    " samples but the file holds ", samples));
  } else {
    const auto side = static_cast<std::int64_t>(std::llround(std::sqrt(double(samples))));
    if (side < 1 || std::uint64_t(side) * std::uint64_t(side) != samples)
      throw bad(
          cat("RAW16 file of ", samples, " samples is not square and has no sidecar (", name, ".json)"));
    image.width = image.height = side;
  }
  checkMemory(mulSat(samples, sizeof(float)), cat("reading ", name));
  image.pixels.resize(samples);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  for (std::int64_t y = 0; y < image.height; ++y) {
    const std::int64_t dstRow = flip ? image.height - 1 - y : y;
    for (std::int64_t x = 0; x < image.width; ++x) {
      const std::size_t o = std::size_t(y * image.width + x) * 2;
      const unsigned v = bigEndian ? (bytes[o] << 8) | bytes[o + 1] : bytes[o] | (bytes[o + 1] << 8);
      image.pixels[std::size_t(dstRow * image.width + x)] = float(v) / 65535.0f;
    }
  }
  return image;
}

Image readRaw16(const std::string& path) {
  const std::string data = readFile(path, true);
  const std::string side = readFile(path + ".json", false);
  return parseRaw16(data, side, path);
}

}  // namespace proc::io
