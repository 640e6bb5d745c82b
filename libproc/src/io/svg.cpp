#include "proc/io/svg.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include <glm/common.hpp>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/utf8.hpp"
#include "proc/io/atomic_file.hpp"
#include "proc/io/fd_stream.hpp"
#include "proc/io/output_set.hpp"

namespace proc::io {

namespace {

std::string hex(const vec3& c) {
  char buf[8];
  auto byte = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void writeSvg(const std::string& path, const std::vector<SvgPath>& paths, const SvgOptions& o,
              const Metadata& metadata, OutputSet* outputs) {
  checkWritable(path);
  dvec2 lo(0), hi(0);
  bool any = false;
  for (const SvgPath& p : paths)
    for (const dvec2& q : p.points) {
      if (!std::isfinite(q.x) || !std::isfinite(q.y)) throwInput("SVG: a coordinate is not finite");
      lo = any ? glm::min(lo, q) : q;
      hi = any ? glm::max(hi, q) : q;
      any = true;
    }
  double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  if (!(extent > 0)) extent = 1;
  const double hairline = o.hairline > 0 ? o.hairline : extent / 800;
  double maxWidth = hairline;
  for (const SvgPath& p : paths) maxWidth = std::max(maxWidth, p.width);
  const double pad = o.margin * extent + maxWidth;
  const double x0 = lo.x - pad, y0 = lo.y - pad, w = hi.x - lo.x + 2 * pad, h = hi.y - lo.y + 2 * pad;
  // Coordinates to 1e-6 of the extent (relative to the drawing's corner, y flipped).
  const double quantum = extent * 1e-6;
  const int digits = std::max(0, int(std::ceil(-std::log10(quantum))));
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    std::string s = buf;
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    return s == "-0" ? std::string("0") : s;
  };
  const double scale = o.pixels / std::max(w, h);
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(w * scale) + "\" height=\"" +
         num(h * scale) + "\" viewBox=\"0 0 " + num(w) + " " + num(h) + "\">\n";
  if (!metadata.empty()) {
    out += "<metadata><proc";
    std::set<std::string> written;
    for (const auto& [k, v] : metadata) {
      if (k == "compression") continue;  // an image writer's setting, not metadata
      // An XML name: letters, digits, - and _ (':' would be a namespace),
      // not starting with a digit or '-'; the first of two keys that map
      // to the same name is kept (an attribute may appear once).
      std::string key;
      for (char c : k) key += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
      if (key.empty() || std::isdigit(static_cast<unsigned char>(key[0])) || key[0] == '-') key = "_" + key;
      if (!written.insert(key).second) continue;
      out += " " + key + "=\"" + escape(validUtf8(v)) + "\"";
    }
    out += "/></metadata>\n";
  }
  out += "<rect width=\"100%\" height=\"100%\" fill=\"" + hex(o.background) + "\"/>\n";
  out += "<g fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const SvgPath& p : paths) {
    if (p.points.size() < 2) continue;
    out += p.filled ? "<polygon points=\"" : "<polyline points=\"";
    for (std::size_t i = 0; i < p.points.size(); ++i) {
      if (i) out += ' ';
      out += num(p.points[i].x - x0);
      out += ',';
      out += num(h - (p.points[i].y - y0));
    }
    if (p.filled)
      out += "\" fill=\"" + hex(p.color) + "\"/>\n";
    else
      out += "\" stroke=\"" + hex(p.color) + "\" stroke-width=\"" + num(p.width > 0 ? p.width : hairline) +
             "\"/>\n";
  }
  out += "</g>\n</svg>\n";
  OutputSet local;
  OutputSet& set = outputSetOr(outputs, local);
  writeAll(set.add(path).fd(), out.data(), out.size(), path);
  if (!outputs) local.commit();
}

}  // namespace proc::io
