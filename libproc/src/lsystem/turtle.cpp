#include "proc/lsystem/turtle.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"

namespace proc::lsystem {

namespace {

constexpr double kDegree = 0.017453292519943295;

enum class Action : std::uint8_t {
  kNone,
  kForward,
  kMove,
  kForwardNoVertex,
  kMoveNoVertex,
  kYawLeft,
  kYawRight,
  kPitchDown,
  kPitchUp,
  kRollLeft,
  kRollRight,
  kTurnAround,
  kVertical,
  kPush,
  kPop,
  kPolygonBegin,
  kPolygonVertex,
  kPolygonEnd,
  kWidth,
  kColor,
  kSurface,
};

Action actionOf(const std::string& name) {
  if (name.size() != 1) return Action::kNone;
  switch (name[0]) {
    case 'F': return Action::kForward;
    case 'f': return Action::kMove;
    case 'G': return Action::kForwardNoVertex;
    case 'g': return Action::kMoveNoVertex;
    case '+': return Action::kYawLeft;
    case '-': return Action::kYawRight;
    case '&': return Action::kPitchDown;
    case '^': return Action::kPitchUp;
    case '\\': return Action::kRollLeft;
    case '/': return Action::kRollRight;
    case '|': return Action::kTurnAround;
    case '$': return Action::kVertical;
    case '[': return Action::kPush;
    case ']': return Action::kPop;
    case '{': return Action::kPolygonBegin;
    case '.': return Action::kPolygonVertex;
    case '}': return Action::kPolygonEnd;
    case '!': return Action::kWidth;
    case '\'': return Action::kColor;
    case '~': return Action::kSurface;
    default: return Action::kNone;
  }
}

void orthonormalise(TurtleState& t) {
  t.heading = glm::normalize(t.heading);
  t.left = glm::normalize(t.left - glm::dot(t.left, t.heading) * t.heading);
  t.up = glm::cross(t.heading, t.left);
}

// Rotation of the frame by angle θ (radians) about an arbitrary unit axis (Rodrigues).
dvec3 rotate(const dvec3& v, const dvec3& axis, double c, double s) {
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
}

double number(const Grammar& g, const char* key, double fallback) {
  const auto it = g.settings.find(key);
  if (it == g.settings.end()) return fallback;
  std::istringstream in(it->second.first);
  double v = 0;
  std::string rest;
  if (!(in >> v) || (in >> rest) || !std::isfinite(v))
    throw Error(ErrorKind::kInput, it->second.second, cat("'", key, ":' expects one number"));
  return v;
}

}  // namespace

TurtleSettings TurtleSettings::from(const Grammar& g) {
  TurtleSettings s;
  s.angle = g.angle;
  s.step = number(g, "step", 1.0);
  s.width = number(g, "width", 0.1);
  s.widthScale = number(g, "width-scale", 0.7);
  s.widthFactor = number(g, "width-factor", 1.0);
  if (!(s.widthFactor > 0))
    throw Error(ErrorKind::kInput, g.settings.at("width-factor").second, "'width-factor:' must be > 0");
  s.stepScale = number(g, "step-scale", 1.0);
  s.elasticity = number(g, "elasticity", 0.0);
  if (const auto it = g.settings.find("tropism"); it != g.settings.end()) {
    std::istringstream in(it->second.first);
    std::string rest;
    if (!(in >> s.tropism.x >> s.tropism.y >> s.tropism.z) || (in >> rest) || !std::isfinite(s.tropism.x) ||
        !std::isfinite(s.tropism.y) || !std::isfinite(s.tropism.z))
      throw Error(ErrorKind::kInput, it->second.second, "'tropism:' expects three numbers x y z");
  }
  if (s.width < 0) throw Error(ErrorKind::kInput, g.settings.at("width").second, "'width:' must be >= 0");
  if (s.widthScale < 0)
    throw Error(ErrorKind::kInput, g.settings.at("width-scale").second, "'width-scale:' must be >= 0");
  const double sides = number(g, "sides", 8.0);
  if (!(sides >= 3 && sides <= 256 && sides == std::floor(sides)))
    throw Error(ErrorKind::kInput, g.settings.at("sides").second, "'sides:' must be an integer 3 … 256");
  s.sides = int(sides);
  for (auto it = g.settings.lower_bound("color ");
       it != g.settings.end() && it->first.rfind("color ", 0) == 0; ++it) {
    std::istringstream in(it->second.first);
    vec3 c;
    std::string rest;
    if (!(in >> c.r >> c.g >> c.b) || (in >> rest) ||
        !(c.r >= 0 && c.r <= 1 && c.g >= 0 && c.g <= 1 && c.b >= 0 && c.b <= 1))
      throw Error(ErrorKind::kInput, it->second.second,
                  "'color:' expects INDEX R G B with R G B in 0 … 1 (sRGB)");
    s.colors.emplace_back(std::stoi(it->first.substr(6)), c);
  }
  return s;
}

namespace {

// Rotation by (cos, sin) about one of the frame's axes.
inline void rotateCS(TurtleState& t, char axis, double c, double s) {
  const dvec3 h = t.heading, l = t.left, u = t.up;
  switch (axis) {
    case 'U':  // yaw: + turns H towards L (left, counter-clockwise seen from U)
      t.heading = h * c + l * s;
      t.left = l * c - h * s;
      break;
    case 'L':  // pitch: + turns H towards −U (down)
      t.heading = h * c - u * s;
      t.up = u * c + h * s;
      break;
    case 'H':  // roll: + turns L towards U (left)
      t.left = l * c + u * s;
      t.up = u * c - l * s;
      break;
    default: break;
  }
  orthonormalise(t);
}

// cos and sin of a turn in degrees; exact at multiples of 90° (so that
// lattice grammars stay on the lattice) and memoised for repeated angles.
struct TurnCache {
  double degrees = 0, c = 1, s = 0;
  void set(double d) {
    degrees = d;
    const double r = std::remainder(d, 360.0);
    if (r == 0) {
      c = 1, s = 0;
    } else if (r == 90) {
      c = 0, s = 1;
    } else if (r == -90) {
      c = 0, s = -1;
    } else if (r == 180 || r == -180) {
      c = -1, s = 0;
    } else {
      c = std::cos(r * kDegree), s = std::sin(r * kDegree);
    }
  }
  void get(double d, double& cOut, double& sOut) {
    if (d != degrees) set(d);
    cOut = c, sOut = s;
  }
};

}  // namespace

void rotateFrame(TurtleState& t, char axis, double degrees) {
  TurnCache cache;
  cache.set(degrees);
  rotateCS(t, axis, cache.c, cache.s);
}

double orthonormalityError(const TurtleState& t) {
  const dvec3 v[3] = {t.heading, t.left, t.up};
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      worst = std::max(worst, std::fabs(glm::dot(v[i], v[j]) - (i == j ? 1.0 : 0.0)));
  // Right-handedness: H × L = U.
  const dvec3 d = glm::cross(t.heading, t.left) - t.up;
  return std::max({worst, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
}

TurtleResult interpretTurtle(const Grammar& g, const ModuleString& s, const TurtleSettings& settings,
                             Stats* stats) {
  StageTimer timer(stats, "turtle");
  std::vector<Action> actions(g.symbols.size());
  for (SymbolId id = 0; id < g.symbols.size(); ++id) actions[id] = actionOf(g.name(id));

  TurtleResult out;
  TurtleState t;
  t.width = settings.width;
  struct Saved {
    TurtleState state;
    std::int64_t strandEnd, strandDepth, strandSegment;
  };
  std::vector<Saved> stack;
  std::vector<TurtlePolygon> openPolygons;
  // The point the next drawn segment may continue from (the end of the last
  // one), −1 if none, and the bracket depth it was drawn at; `started` marks
  // points a segment already starts from (their radius is fixed).
  std::int64_t strandEnd = -1, strandDepth = 0, strandSegment = -1;
  std::vector<std::uint8_t> started;
  dvec3 lo = t.position, hi = t.position;
  const dvec3 vertical(0.0, 1.0, 0.0);
  const double tropismLength = glm::length(settings.tropism);
  const bool tropism = settings.elasticity != 0 && tropismLength > 0;
  auto& sk = out.skeleton;
  const bool parametric = s.parametric();
  bool surfaceNext = false;
  double surfaceScale = 1.0;
  bool warnedPop = false;
  TurnCache turnDefault, turnParam;
  turnDefault.set(settings.angle);

  auto param = [&](std::size_t i, double fallback) {
    return parametric && s.count(i) > 0 ? s.paramsOf(i)[0] : fallback;
  };
  auto turn = [&](std::size_t i, char axis, double sign) {
    double c, sn;
    if (parametric && s.count(i) > 0)
      turnParam.get(s.paramsOf(i)[0], c, sn);
    else
      c = turnDefault.c, sn = turnDefault.s;
    rotateCS(t, axis, c, sign * sn);
  };
  auto addVertex = [](TurtlePolygon& p, const dvec3& v) {
    if (p.vertices.empty() || p.vertices.back() != v) p.vertices.push_back(v);
  };

  const std::size_t n = s.size();
  {
    // Reserve the skeleton at once: one pass counting drawing modules.
    std::vector<std::uint8_t> draws(actions.size());
    for (std::size_t id = 0; id < actions.size(); ++id)
      draws[id] = actions[id] == Action::kForward || actions[id] == Action::kForwardNoVertex;
    std::size_t segments = 0;
    for (std::size_t i = 0; i < n; ++i) segments += draws[s.symbol(i)];
    sk.points.reserve(2 * segments);
    sk.radii.reserve(2 * segments);
    started.reserve(2 * segments);
    sk.segmentStart.reserve(segments);
    sk.materialIds.reserve(segments);
    sk.parents.reserve(segments);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const SymbolId sym = s.symbol(i);
    if (surfaceNext) {
      surfaceNext = false;
      TurtleInstance inst;
      inst.surface = g.name(sym);
      inst.frame = t;
      inst.scale = surfaceScale;
      if (!(inst.scale > 0) || !std::isfinite(inst.scale)) {
        ++out.skippedInstances;
      } else {
        out.instances.push_back(std::move(inst));
      }
      continue;
    }
    switch (actions[sym]) {
      case Action::kNone: break;
      case Action::kForward:
      case Action::kForwardNoVertex:
      case Action::kMove:
      case Action::kMoveNoVertex: {
        const Action a = actions[sym];
        const double length = param(i, settings.step);
        const dvec3 from = t.position;
        t.position += t.heading * length;
        if (!std::isfinite(t.position.x + t.position.y + t.position.z))
          throwInput("the turtle left the range of double at module ", i, " (a step of ", length, ")");
        lo = glm::min(lo, t.position);
        hi = glm::max(hi, t.position);
        const bool drawing = a == Action::kForward || a == Action::kForwardNoVertex;
        if (!openPolygons.empty()) {
          if (a == Action::kForward || a == Action::kMove) addVertex(openPolygons.back(), t.position);
        } else if (drawing) {
          const vec3 p0(from), p1(t.position);
          if (p0 == p1) {
            ++out.skippedZeroLength;
          } else if (!(t.width > 0) || !(float(t.width * settings.widthFactor) > 0)) {
            ++out.skippedZeroWidth;
            strandEnd = -1;
          } else {
            const auto radius = float(t.width * settings.widthFactor * 0.5);
            // Continue the strand the turtle is on (same bracket depth, same
            // point): a new width tapers the previous segment towards it
            // unless something already starts there. Branches get their own
            // start point (the mesher joins tubes by position and radius).
            const auto depth = std::int64_t(stack.size());
            const bool joined = strandEnd >= 0 && sk.points[std::size_t(strandEnd)] == p0;
            const bool same = joined && strandDepth == depth;
            if (same && sk.radii[std::size_t(strandEnd)] != radius && !started[std::size_t(strandEnd)])
              sk.radii[std::size_t(strandEnd)] = radius;
            if (same) started[std::size_t(strandEnd)] = 1;
            const bool contiguous = same && std::size_t(strandEnd) + 1 == sk.points.size() &&
                                    sk.radii[std::size_t(strandEnd)] == radius;
            if (!contiguous) {
              sk.points.push_back(p0);
              sk.radii.push_back(radius);
              started.push_back(1);
            }
            sk.segmentStart.push_back(std::uint32_t(sk.points.size() - 1));
            sk.parents.push_back(joined ? std::uint32_t(strandSegment) : mesh::CurveSet::kNoParent);
            strandSegment = std::int64_t(sk.segmentStart.size()) - 1;
            sk.materialIds.push_back(std::uint32_t(std::max(t.color, 0)));
            sk.points.push_back(p1);
            sk.radii.push_back(radius);
            started.push_back(0);
            strandEnd = std::int64_t(sk.points.size()) - 1;
            strandDepth = depth;
            ++out.segments;
          }
        } else {
          strandEnd = -1;
        }
        if (drawing && tropism) {
          // ABOP eq. 2.4: turn H towards T by α = e·|H × T| about H × T.
          const dvec3 axis = glm::cross(t.heading, settings.tropism);
          const double len = glm::length(axis);
          if (len > 1e-12 * tropismLength) {
            const double alpha = settings.elasticity * len;
            const dvec3 k = axis / len;
            const double c = std::cos(alpha), sn = std::sin(alpha);
            t.heading = rotate(t.heading, k, c, sn);
            t.left = rotate(t.left, k, c, sn);
            orthonormalise(t);
          }
        }
        break;
      }
      case Action::kYawLeft: turn(i, 'U', 1.0); break;
      case Action::kYawRight: turn(i, 'U', -1.0); break;
      case Action::kPitchDown: turn(i, 'L', 1.0); break;
      case Action::kPitchUp: turn(i, 'L', -1.0); break;
      case Action::kRollLeft: turn(i, 'H', 1.0); break;
      case Action::kRollRight: turn(i, 'H', -1.0); break;
      case Action::kTurnAround: rotateCS(t, 'U', -1.0, 0.0); break;
      case Action::kVertical: {
        const dvec3 l = glm::cross(vertical, t.heading);
        const double len = glm::length(l);
        if (len > 1e-12) {
          t.left = l / len;
          t.up = glm::cross(t.heading, t.left);
          orthonormalise(t);
        }
        break;
      }
      case Action::kPush:
        stack.push_back({t, strandEnd, strandDepth, strandSegment});
        out.maxDepth = std::max(out.maxDepth, std::int64_t(stack.size()));
        break;
      case Action::kPop:
        if (stack.empty()) {
          if (!warnedPop) out.warnings.push_back("']' without '[' in the derived string: ignored");
          warnedPop = true;
          break;
        }
        t = stack.back().state;
        strandEnd = stack.back().strandEnd;
        strandDepth = stack.back().strandDepth;
        strandSegment = stack.back().strandSegment;
        stack.pop_back();
        break;
      case Action::kPolygonBegin: {
        TurtlePolygon p;
        p.color = t.color;
        p.vertices.push_back(t.position);
        openPolygons.push_back(std::move(p));
        break;
      }
      case Action::kPolygonVertex:
        if (!openPolygons.empty()) addVertex(openPolygons.back(), t.position);
        break;
      case Action::kPolygonEnd:
        if (!openPolygons.empty()) {
          TurtlePolygon p = std::move(openPolygons.back());
          openPolygons.pop_back();
          if (p.vertices.size() > 1 && p.vertices.back() == p.vertices.front()) p.vertices.pop_back();
          if (p.vertices.size() >= 3)
            out.polygons.push_back(std::move(p));
          else
            ++out.skippedPolygons;
        }
        break;
      case Action::kWidth:
        t.width = parametric && s.count(i) ? s.paramsOf(i)[0] : t.width * settings.widthScale;
        if (!std::isfinite(t.width) || t.width < 0) t.width = 0;
        break;
      case Action::kColor:
        if (parametric && s.count(i)) {
          const double c = s.paramsOf(i)[0];
          t.color = std::isfinite(c) ? int(std::clamp(std::round(c), 0.0, double(kMaxColor))) : 0;
        } else {
          t.color = std::min(t.color + 1, kMaxColor);
        }
        break;
      case Action::kSurface:
        surfaceNext = true;
        surfaceScale = param(i, 1.0);
        break;
    }
  }
  if (!openPolygons.empty())
    out.warnings.push_back(cat(openPolygons.size(), " polygon(s) not closed by '}': dropped"));
  if (!stack.empty()) out.warnings.push_back(cat(stack.size(), " '[' without ']' at the end of the string"));
  out.boundsMin = lo;
  out.boundsMax = hi;
  out.final = t;
  if (stats) {
    stats->setCount("segments", out.segments);
    stats->setCount("polygons", std::int64_t(out.polygons.size()));
    stats->setCount("instances", std::int64_t(out.instances.size()));
    stats->setCount("skipped_zero_length", out.skippedZeroLength);
    stats->setCount("skipped_zero_width", out.skippedZeroWidth);
    stats->setCount("max_depth", out.maxDepth);
  }
  return out;
}

}  // namespace proc::lsystem
