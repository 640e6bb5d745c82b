// proc noise sample: evaluates noise at points read from stdin.
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "common.hpp"
#include "noise_options.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"

namespace proc::cli {

const char* const kSampleFooter =
    R"(Reads one point per line from stdin: "x y", "x y z" or "x y z w" (2D, 3D or 4D
noise), and prints "value dx dy [dz [dw]]" (analytic gradient) in shortest
round-trip form. With no options: Perlin's reference permutation, improved
Perlin noise, one octave, frequency 1 — Perlin's reference implementation.
--json prints one object with every sample instead (results.samples: point,
value, gradient; at most 2^20 points); --json=FILE keeps the text on stdout.

Examples:
  echo "3.14 42 7" | proc noise sample
  printf "0.5 0.5\n1.5 2.5\n" | proc noise sample --type fbm --octaves 4)";

constexpr std::int64_t kMaxJsonSamples = std::int64_t(1) << 20;

int runSample(SampleOptions& o) {
  applyCommonOptions(o.common);
  Timer total;
  noise::FractalParams base = toParams(o.fractal);
  // --json alone: the samples are in the object ("results.samples"), not
  // text; --json=FILE: text on stdout as always, the counts in the file.
  const bool jsonOnStdout = o.common.json && o.common.jsonFile.empty();
  CommonOptions quiet = o.common;
  quiet.quiet = true;  // a filter: no summary on stderr
  Report report("noise sample", quiet);
  auto& samples = report.results()["samples"] = nlohmann::ordered_json::array();
  if (!jsonOnStdout) report.results().erase("samples");
  std::int64_t count = 0;
  std::map<int, std::unique_ptr<noise::Fractal>> byDimension;
  std::string line, out;
  int lineNumber = 0;
  while (std::getline(std::cin, line)) {
    ++lineNumber;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream in(line);
    std::vector<double> p;
    std::string token;
    while (in >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (*end != '\0' || token.empty())
        throw Error(ErrorKind::kInput, FileLoc{"<stdin>", lineNumber, 0},
                    cat("'", token, "' is not a number (expected x y, x y z or x y z w)"));
      p.push_back(v);
    }
    if (p.size() < 2 || p.size() > 4)
      throw Error(ErrorKind::kInput, FileLoc{"<stdin>", lineNumber, 0},
                  cat("expected 2, 3 or 4 coordinates, got ", p.size()));
    const int d = int(p.size());
    auto& f = byDimension[d];
    if (!f) {
      noise::FractalParams params = base;
      params.dimensions = d;
      try {
        f = std::make_unique<noise::Fractal>(params);
      } catch (const Error& e) {
        throw Error(ErrorKind::kInput, FileLoc{"<stdin>", lineNumber, 0}, e.message());
      }
    }
    p.resize(4, 0.0);
    const noise::Sample s = f->sample(p[0], p[1], p[2], p[3]);
    ++count;
    if (jsonOnStdout) {
      // The object is built in memory: a stream of points is text's job.
      if (count > kMaxJsonSamples)
        throw Error(
            ErrorKind::kLimit,
            cat("--json holds at most ", kMaxJsonSamples,
                " samples: for more, read the text on stdout and give --json=FILE for the statistics"));
      nlohmann::ordered_json j;
      j["point"] = std::vector<double>(p.begin(), p.begin() + d);
      j["value"] = s.value;
      j["gradient"] = std::vector<double>(s.gradient, s.gradient + d);
      samples.push_back(std::move(j));
      continue;
    }
    out = shortest(s.value);
    for (int i = 0; i < d; ++i) out += " " + shortest(s.gradient[i]);
    std::cout << out << "\n";
    if (!std::cout) checkStdout();  // stop at the first failed write
  }
  checkStdout();
  auto& par = report.parameters();
  par["type"] = std::string(noise::fractalTypeName(base.type));
  par["octaves"] = base.octaves;
  par["frequency"] = base.frequency;
  par["lacunarity"] = base.lacunarity;
  par["gain"] = base.gain;
  par["seed"] = base.referencePermutation ? "reference" : std::to_string(base.seed);
  report.stats().addCount("samples", count);
  report.finish(total.seconds());
  return 0;
}

}  // namespace proc::cli
