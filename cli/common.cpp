#include "common.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <system_error>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/simd.hpp"
#include "proc/core/utf8.hpp"
#include "proc/io/atomic_file.hpp"
#include "proc/io/fd_stream.hpp"
#include "proc/io/mesh_io.hpp"

namespace proc::cli {

void addCommonOptions(CLI::App& app, CommonOptions& o) {
  auto* g = "Common";
  app.add_option("--threads", o.threads, "Worker threads (0 = all cores)")
      ->default_val(0)
      ->check(CLI::Range(0, 4096))
      ->group(g);
  app.add_flag("-q,--quiet", o.quiet, "No progress and no summary on stderr")->group(g);
  // A flag that takes its file only as --json=FILE: "--json g.lsys" must not
  // swallow the grammar (issue 17).
  o.jsonOption =
      app.add_flag("--json{}", o.jsonFile,
                   "Print run statistics as one JSON object: to stdout, or to FILE with --json=FILE")
          ->group(g);
  app.add_option("--memory-limit", o.memoryLimit,
                 "Largest allowed peak allocation, e.g. 8G or 512MiB (default: the machine's memory, or "
                 "less where ulimit -v or the cgroup's memory limit say so)")
      ->group(g);
  app.add_option("--simd", o.simd,
                 "auto: fastest SIMD path; scalar: portable path, byte-identical across machines")
      ->default_val("auto")
      ->check(CLI::IsMember({"auto", "scalar"}))
      ->group(g);
}

namespace {

// What applyCommonOptions saw, for baseMetadata: one run per process.
struct RunProvenance {
  std::string commandLine;
  std::string compression;
  std::vector<std::pair<std::string, std::string>> attribs;
};
RunProvenance& provenance() {
  static RunProvenance p;
  return p;
}

std::string shellQuote(std::string_view a) {
  const bool plain = !a.empty() && std::all_of(a.begin(), a.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("-_./=:,+@%^", c) != nullptr;
  });
  if (plain) return std::string(a);
  // Control characters or bytes that are not UTF-8 (a file name may hold
  // any): $'…' with escapes, so the line stays one line of valid text.
  bool special = false;
  for (std::size_t i = 0; i < a.size() && !special;) {
    const std::size_t n = utf8Length(a, i);
    special = n == 0 || static_cast<unsigned char>(a[i]) < 0x20 || a[i] == 0x7f;
    i += std::max<std::size_t>(n, 1);
  }
  if (special) {
    std::string q = "$'";
    for (std::size_t i = 0; i < a.size();) {
      const std::size_t n = utf8Length(a, i);
      const auto c = static_cast<unsigned char>(a[i]);
      if (n == 0 || c < 0x20 || c == 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02x", c);
        q += c == '\n' ? "\\n" : c == '\t' ? "\\t" : hex;
        ++i;
      } else {
        if (c == '\'' || c == '\\') q += '\\';
        q.append(a.substr(i, n));
        i += n;
      }
    }
    return q + "'";
  }
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// --attrib NAME=VALUE: a name PNG, EXR, TIFF and glTF all keep (1 … 79 of
// letters, digits and _ : . -), not ours (proc:) nor OpenImageIO's settings;
// a value without control characters.
std::pair<std::string, std::string> parseAttrib(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw Error(ErrorKind::kUsage, cat("--attrib ", text, ": expected NAME=VALUE"));
  std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  const bool nameOk = !name.empty() && name.size() <= 79 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_:.-", c) != nullptr;
  });
  if (!nameOk)
    throw Error(ErrorKind::kUsage,
                cat("--attrib ", text, ": NAME must be 1 … 79 letters, digits, '_', ':', '.' or '-'"));
  std::string folded = name;  // OpenImageIO looks names up without case
  for (char& c : folded) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (folded.starts_with("proc:") || folded.starts_with("proc_") || folded.starts_with("oiio:") ||
      folded == "compression" || folded == "imagedescription" || folded == "datetime")
    throw Error(ErrorKind::kUsage, cat("--attrib ", name,
                                       ": a reserved name (proc:*, proc_*, oiio:*, compression, "
                                       "ImageDescription and DateTime are set by proc; see --compression)"));
  if (value.size() > 65536)
    throw Error(ErrorKind::kUsage, cat("--attrib ", name, ": the value is over 64 KiB"));
  for (char c : value)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw Error(ErrorKind::kUsage, cat("--attrib ", name, ": the value has a control character"));
  if (validUtf8(value) != value)
    throw Error(ErrorKind::kUsage, cat("--attrib ", name, ": the value is not UTF-8"));
  return {std::move(name), std::move(value)};
}

}  // namespace

namespace {

// The length of a leading "file:line:col" or "file:line" in an error
// message (followed by ": "), else 0. Messages carry their place as text when
// a caller adds its own (a scene's object around a mesh file's error).
std::size_t placeLength(std::string_view what) {
  // A file name here has no space and is not an option ("--compression zip:12: …").
  if (what.starts_with("-") || what.substr(0, what.find(':')).find(' ') != std::string_view::npos) return 0;
  for (std::size_t colon = what.find(':'); colon != std::string_view::npos && colon > 0;
       colon = what.find(':', colon + 1)) {
    std::size_t i = colon, fields = 0;
    while (i < what.size() && what[i] == ':' && fields < 2) {
      std::size_t j = i + 1;
      while (j < what.size() && std::isdigit(static_cast<unsigned char>(what[j]))) ++j;
      if (j == i + 1) break;
      ++fields, i = j;
    }
    if (fields > 0 && what.substr(i, 2) == ": ") return i;
    if (what.substr(colon, 2) == ": ") return 0;  // "file: message" has no line
  }
  return 0;
}

}  // namespace

std::string errorLine(const std::string& verb, const Error& e) {
  // An error at a place in a file is in the compilers' form, which editors
  // jump to: "file:line:col: error: message".
  const std::string what = e.what();
  const std::size_t place = placeLength(what);
  if (place > 0) return cat(what.substr(0, place), ": error: ", what.substr(place + 2));
  return cat(verb, ": error: ", what);
}

void setCommandLine(int argc, char** argv) {
  // Options that cannot change an output (threads, reporting, the memory
  // limit) are left out, so the same work gives the same bytes.
  auto quiet = [](std::string_view a) {
    return a == "-q" || a == "--quiet" || a == "--json" || a.starts_with("--json=") ||
           a.starts_with("--threads=") || a.starts_with("--memory-limit=");
  };
  std::string line = "proc";
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--") {
      for (; i < argc; ++i) line += " " + shellQuote(argv[i]);
      break;
    }
    if (quiet(a)) continue;
    if ((a == "--threads" || a == "--memory-limit") && i + 1 < argc) {
      ++i;
      continue;
    }
    line += " " + shellQuote(a);
  }
  provenance().commandLine = line;
}

const std::string& commandLine() { return provenance().commandLine; }

namespace {
std::map<const CLI::Option*, std::vector<std::string>>& completionTable() {
  static std::map<const CLI::Option*, std::vector<std::string>> table;
  return table;
}
}  // namespace

void setCompletionValues(const CLI::Option* option, std::vector<std::string> values) {
  completionTable()[option] = std::move(values);
}

const std::vector<std::string>* completionValues(const CLI::Option* option) {
  const auto it = completionTable().find(option);
  return it == completionTable().end() ? nullptr : &it->second;
}

void addOutputOptions(CLI::App& app, CommonOptions& o) {
  auto* g = "Output";
  app.add_option(
         "--compression", o.compression,
         "EXR: none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab (zip/zips:1…9, dwaa/dwab:LEVEL); "
         "TIFF: none, lzw, zip, packbits (default zip)")
      ->group(g);
  app.add_option("--attrib", o.attribs,
                 "NAME=VALUE: metadata for every image and GLB written (repeat for more)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->group(g);
}

void addMeshPrecisionOption(CLI::App& app, int& precision, const std::string& group) {
  auto* opt = app.add_option("--precision", precision,
                             "Digits after the decimal point in text meshes (.obj .off, 0 … 17; default: the "
                             "shortest that reads back exactly)")
                  ->check(CLI::Range(0, 17));
  if (!group.empty()) opt->group(group);
}

void reportMeshWrite(Stats& stats, const io::MeshWriteResult& written, int precision) {
  stats.setCount("write.bytes", std::int64_t(written.bytes));
  if (written.seconds > 0)
    stats.setMetric("write.mb_per_s", double(written.bytes) / 1e6 / written.seconds, "MB/s");
  if (precision >= 0) stats.setMetric("write.rounding", written.rounding, "world units");
}

void applyCommonOptions(CommonOptions& o) {
  o.json = o.jsonOption && o.jsonOption->count() > 0;
  provenance().attribs.clear();
  for (const std::string& a : o.attribs) {
    auto kv = parseAttrib(a);
    for (const auto& [k, v] : provenance().attribs)
      if (k == kv.first) throw Error(ErrorKind::kUsage, cat("--attrib ", k, " is given twice"));
    provenance().attribs.push_back(std::move(kv));
  }
  provenance().compression = o.compression;
  if (!o.memoryLimit.empty()) setMemoryLimit(parseByteSize(o.memoryLimit));
  const char* env = std::getenv("PROC_SIMD");
  setSimdMode(o.simd == "scalar" || (env && std::string(env) == "scalar") ? SimdMode::kScalar
                                                                          : SimdMode::kAuto);
}

namespace {

[[noreturn]] void usage(const std::string& message) { throw Error(ErrorKind::kUsage, message); }

bool parseInt64(const std::string& s, std::int64_t& out) {
  if (s.empty()) return false;
  std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (i == s.size()) return false;
  for (std::size_t k = i; k < s.size(); ++k)
    if (s[k] < '0' || s[k] > '9') return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0') return false;
  out = v;
  return true;
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parts;
}

}  // namespace

std::pair<std::int64_t, std::int64_t> parseSize(const std::string& text, const char* flag,
                                                std::int64_t minimum, std::int64_t maximum) {
  const std::size_t x = text.find_first_of("xX");
  std::int64_t w = 0, h = 0;
  const bool ok = x == std::string::npos
                      ? parseInt64(text, w) && (h = w, true)
                      : parseInt64(text.substr(0, x), w) && parseInt64(text.substr(x + 1), h);
  if (!ok) usage(cat(flag, ": '", text, "' is not a size (expected N or WxH, e.g. 1025 or 1920x1080)"));
  if (w < minimum || h < minimum)
    usage(cat(flag, ": ", w, "x", h, " is too small (the minimum is ", minimum, "x", minimum, ")"));
  if (w > maximum || h > maximum)
    usage(cat(flag, ": ", w, "x", h, " is too large (the maximum is ", maximum, " per side)"));
  return {w, h};
}

std::uint64_t parseSeed(const std::string& text) {
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const std::string digits = hex ? text.substr(2) : text;
  bool ok = !digits.empty();
  for (char c : digits)
    ok = ok &&
         (hex ? std::isxdigit(static_cast<unsigned char>(c)) : std::isdigit(static_cast<unsigned char>(c)));
  errno = 0;
  const unsigned long long v = ok ? std::strtoull(digits.c_str(), nullptr, hex ? 16 : 10) : 0;
  if (!ok || errno == ERANGE)
    usage(cat("--seed: '", text, "' is not an unsigned 64-bit integer (0 … 18446744073709551615)"));
  return v;
}

std::vector<double> parseNumbers(const std::string& text, const char* flag, std::size_t count) {
  const auto parts = splitCommas(text);
  std::vector<double> values;
  for (const auto& p : parts) {
    char* end = nullptr;
    const double v = std::strtod(p.c_str(), &end);
    if (p.empty() || *end != '\0' || !std::isfinite(v))
      usage(cat(flag, ": '", p, "' is not a finite number"));
    values.push_back(v);
  }
  if (values.size() != count)
    usage(cat(flag, ": expected ", count, " comma-separated numbers, got '", text, "'"));
  return values;
}

std::vector<std::int64_t> parseIntegers(const std::string& text, const char* flag, std::size_t count) {
  const auto parts = splitCommas(text);
  std::vector<std::int64_t> values;
  for (const auto& p : parts) {
    std::int64_t v = 0;
    if (!parseInt64(p, v)) usage(cat(flag, ": '", p, "' is not an integer"));
    values.push_back(v);
  }
  if (values.size() != count)
    usage(cat(flag, ": expected ", count, " comma-separated integers, got '", text, "'"));
  return values;
}

namespace {

// What a path names: an existing file by device and inode (links, "./" and
// symlinks all lead there), a file yet to be created by its canonical folder
// and name.
struct FileIdentity {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string resolved;
  bool operator==(const FileIdentity& o) const {
    return exists == o.exists && (exists ? device == o.device && inode == o.inode : resolved == o.resolved);
  }
};

FileIdentity identify(const std::string& path) {
  FileIdentity id;
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.device = st.st_dev;
    id.inode = st.st_ino;
    return id;
  }
  const std::filesystem::path p(path);
  std::error_code ec;
  const std::filesystem::path parent =
      std::filesystem::weakly_canonical(p.parent_path().empty() ? "." : p.parent_path(), ec);
  id.resolved = ((ec ? p.parent_path() : parent) / p.filename()).lexically_normal().string();
  return id;
}

bool isImageFormatFree(const std::string& kind) {
  return kind == "json" || kind == "scene" || kind == "sidecar" || kind == "materials";
}

}  // namespace

void checkOutputs(std::vector<OutputPlan> outputs, const std::vector<std::string>& inputs,
                  const CommonOptions* common) {
  if (common && !common->compression.empty()) {
    // --compression is for the EXR and TIFF outputs: every one must take it,
    // and there must be one.
    bool any = false;
    for (const auto& o : outputs) {
      if (o.path.empty() || isImageFormatFree(o.kind) || o.kind == "mesh" || o.kind == "svg") continue;
      const auto format = io::imageFormatFromPath(o.path);
      if (format != io::ImageFormat::kExr && format != io::ImageFormat::kTiff) continue;
      io::checkCompression(*format, common->compression);
      const bool oneChannel = o.kind == "height" || o.kind == "bump" || o.kind == "slope" ||
                              o.kind == "curvature" || o.kind == "iterations" || o.kind == "depth" ||
                              o.kind == "id";
      if (oneChannel && format == io::ImageFormat::kExr && common->compression.starts_with("dwa"))
        usage(cat(o.path, ": --compression ", common->compression, ": DWA compresses colour (RGB) only; the ",
                  o.kind, " map has one channel (use zip, piz or pxr24)"));
      any = true;
    }
    if (!any) usage(cat("--compression ", common->compression, ": no .exr or .tif output to compress"));
  }
  if (common && !common->jsonFile.empty()) outputs.push_back({"json", common->jsonFile});
  // The files a write adds beside its output.
  const std::size_t given = outputs.size();
  for (std::size_t i = 0; i < given; ++i) {
    const OutputPlan o = outputs[i];
    if (o.path.empty() || isImageFormatFree(o.kind)) continue;
    if (o.kind == "mesh") {
      if (io::meshFormatFromPath(o.path) == io::MeshFormat::kObj) {
        const std::filesystem::path p(o.path);
        outputs.push_back({"materials", (p.parent_path() / (p.stem().string() + ".mtl")).string()});
      }
    } else if (o.kind != "svg" && io::imageFormatFromPath(o.path) == io::ImageFormat::kRaw16) {
      outputs.push_back({"sidecar", o.path + ".json"});
    }
  }
  std::vector<std::pair<const OutputPlan*, FileIdentity>> seen;
  for (const auto& o : outputs) {
    if (o.path.empty()) continue;
    if (std::filesystem::is_directory(o.path)) usage(cat(o.path, ": is a directory, expected a file name"));
    if (isImageFormatFree(o.kind)) {
    } else if (o.kind == "mesh") {
      if (!io::meshFormatFromPath(o.path))
        usage(cat(o.path, ": unknown mesh format (use ", io::meshExtensions(), ")"));
    } else if (o.kind == "svg") {
      const std::string ext = std::filesystem::path(o.path).extension().string();
      if (ext != ".svg" && ext != ".SVG")
        usage(cat(o.path, ": the drawing is written as SVG: use a .svg name"));
    } else if (!io::imageFormatFromPath(o.path)) {
      usage(cat(o.path, ": unknown image format for the ", o.kind, " map (use ", io::imageExtensions(), ")"));
    }
    io::checkWritable(o.path);
    const FileIdentity id = identify(o.path);
    for (const auto& [other, otherId] : seen)
      if (otherId == id)
        usage(cat(o.path, ": given for two outputs (the ", other->kind, " output ", other->path, " and the ",
                  o.kind, " output are the same file)"));
    for (const std::string& in : inputs)
      if (!in.empty() && identify(in) == id)
        usage(cat(o.path, ": the ", o.kind, " output would overwrite the input ", in));
    seen.emplace_back(&o, id);
  }
}

void checkStdout() {
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (failed) throwIo("stdout: cannot write: ", std::strerror(errno != 0 ? errno : EIO));
}

Report::Report(std::string command, const CommonOptions& options)
    : command_(std::move(command)), options_(options) {}

void Report::addOutput(const std::string& kind, const std::string& path, const std::string& detail,
                       std::int64_t width, std::int64_t height) {
  // Not committed yet: the size of its temporary.
  const std::uint64_t bytes = outputs_.size(path);
  nlohmann::ordered_json o;
  o["kind"] = kind;
  o["path"] = path;
  o["bytes"] = bytes;
  if (width > 0) {
    o["width"] = width;
    o["height"] = height;
  }
  o["detail"] = detail;
  outputList_.push_back(o);
  lines_.push_back(cat("  wrote ", path, " (", kind, ", ", detail, ", ", formatBytes(bytes), ")"));
}

void Report::note(const std::string& message) {
  if (!options_.quiet) std::cerr << "note: " << message << "\n";
}

void Report::warn(const std::string& message) {
  std::cerr << "proc " << command_ << ": warning: " << message << "\n";
  warnings_.push_back(message);
}

void Report::finish(double seconds) {
  if (options_.json) {
    nlohmann::ordered_json j;
    j["schema"] = Stats::kSchema;
    j["command"] = command_;
    j["version"] = kVersion;
    j["parameters"] = parameters_;
    j["outputs"] = outputList_;
    if (!results_.empty()) j["results"] = results_;
    if (!warnings_.empty()) j["warnings"] = warnings_;
    j["stats"] = nlohmann::ordered_json::parse(stats_.toJson());
    j["seconds"] = seconds;
    // Paths and metadata read from files need not be UTF-8: such bytes become U+FFFD.
    const std::string text = j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
    if (options_.jsonFile.empty()) {
      std::cout << text;
      checkStdout();
    } else {
      io::writeAll(outputs_.add(options_.jsonFile).fd(), text.data(), text.size(), options_.jsonFile);
    }
  }
  // Only now, with everything written, do the outputs replace earlier ones.
  outputs_.commit();
  if (!options_.quiet) {
    std::cerr << command_ << ": done in " << formatSeconds(seconds) << "\n";
    for (const auto& l : lines_) std::cerr << l << "\n";
    std::cerr << stats_.toText();
  }
}

namespace {

class StderrProgress : public ProgressSink {
  // ", ETA 12.3 s" from the rate so far, once there is a rate to go by.
  static std::string eta(double fraction, double elapsed) {
    if (!(fraction > 0.02 && fraction < 1.0) || elapsed < 0.5) return "";
    return ", ETA " + formatSeconds(elapsed * (1.0 - fraction) / fraction);
  }

 public:
  explicit StderrProgress(bool terminal) : terminal_(terminal) {}

  void update(std::string_view stage, double fraction) override {
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (stage != stage_) {
      stage_ = std::string(stage);
      start_ = now;
      lastDraw_ = now - std::chrono::seconds(1);
      lastTenth_ = 0;
    }
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (terminal_) {
      if (now - lastDraw_ < std::chrono::milliseconds(100) && fraction < 1.0) return;
      lastDraw_ = now;
      const int width = 30;
      const int filled = static_cast<int>(fraction * width);
      std::string bar(std::size_t(filled), '#');
      bar.resize(width, '.');
      std::fprintf(stderr, "\r  %-10s [%s] %3d%%  %s%s   ", stage_.c_str(), bar.c_str(),
                   static_cast<int>(fraction * 100), formatSeconds(elapsed).c_str(),
                   eta(fraction, elapsed).c_str());
      drawn_ = true;
    } else {
      const int tenth = static_cast<int>(fraction * 10);
      if (elapsed < 1.0 || tenth <= lastTenth_) return;
      lastTenth_ = tenth;
      std::fprintf(stderr, "progress: %s %d%%%s\n", stage_.c_str(), tenth * 10,
                   eta(fraction, elapsed).c_str());
    }
  }

  void finish(std::string_view) override {
    std::lock_guard lock(mutex_);
    if (terminal_ && drawn_) std::fprintf(stderr, "\r%*s\r", 70, "");
    drawn_ = false;
    stage_.clear();
  }

 private:
  bool terminal_;
  std::mutex mutex_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
  int lastTenth_ = 0;
  bool drawn_ = false;
};

}  // namespace

std::unique_ptr<ProgressSink> makeProgressSink(const CommonOptions& options) {
  if (options.quiet) return nullptr;
  return std::make_unique<StderrProgress>(::isatty(STDERR_FILENO) != 0);
}

io::Metadata baseMetadata(const std::string& command) {
  const RunProvenance& p = provenance();
  io::Metadata m = {{"proc:version", kVersion}, {"proc:command", command}};
  if (!p.commandLine.empty()) m.emplace_back("proc:command_line", p.commandLine);
  for (const auto& kv : p.attribs) m.push_back(kv);
  if (!p.compression.empty()) m.emplace_back("compression", p.compression);
  return m;
}

namespace {

std::string optionName(const CLI::Option& opt) {
  if (!opt.get_lnames().empty()) return "--" + opt.get_lnames().front();
  return opt.get_name();
}

void checkNumber(const CLI::Option& opt, const std::string& text) {
  const std::string type = opt.get_type_name();
  const bool isFloat = type.rfind("FLOAT", 0) == 0;
  const bool isInt = type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0;
  if (!isFloat && !isInt) return;
  const std::string name = optionName(opt);
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (text.empty()) throw Error(ErrorKind::kUsage, cat(name, ": an empty value is not a number"));
  if (isFloat) {
    double v = 0;
    const auto [stop, ec] = std::from_chars(begin, end, v);
    if (ec == std::errc::result_out_of_range)
      throw Error(ErrorKind::kUsage, cat(name, ": '", text, "' is out of the range of a double"));
    if (ec == std::errc() && stop == end && !std::isfinite(v))
      throw Error(ErrorKind::kUsage, cat(name, ": '", text, "' is not a finite number"));
    if (ec != std::errc() || stop != end)
      throw Error(ErrorKind::kUsage, cat(name, ": '", text, "' is not a number"));
    return;
  }
  if (text[0] == '-')
    throw Error(ErrorKind::kUsage, cat(name, ": '", text, "' is negative (a count or size, 0 or more)"));
  std::uint64_t v = 0;
  const auto [stop, ec] = std::from_chars(begin, end, v);
  if (ec == std::errc::result_out_of_range)
    throw Error(ErrorKind::kUsage,
                cat(name, ": '", text.size() > 40 ? text.substr(0, 40) + "…" : text,
                    "' is out of range (at most ", std::numeric_limits<std::uint64_t>::max(), ")"));
  if (ec != std::errc() || stop != end)
    throw Error(ErrorKind::kUsage, cat(name, ": '", text.size() > 40 ? text.substr(0, 40) + "…" : text,
                                       "' is not a whole number"));
}

}  // namespace

void checkNumericOptions(const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->count() == 0) continue;
    for (const std::string& text : opt->results()) checkNumber(*opt, text);
  }
  for (const CLI::App* sub : app.get_subcommands())
    if (sub->parsed()) checkNumericOptions(*sub);
}

}  // namespace proc::cli
