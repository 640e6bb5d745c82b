// The 3D turtle: interprets a derived L-system string (after interpret:
// rules) with the symbol set of "The Algorithmic Beauty of Plants":
//
//   F(l)  move forward l (default `step:`), drawing a segment
//   f(l)  move forward without drawing
//   G(l)  like F, but inside a polygon it does not record a vertex
//   g(l)  like f, but inside a polygon it does not record a vertex
//   +(a)  turn left by a (default `angle:`), about U      −(a) turn right
//   &(a)  pitch down, about L                             ^(a) pitch up
//   \(a)  roll left, about H                              /(a) roll right
//   |     turn around (180° about U)
//   $     roll so that L is horizontal: L = V × H / |V × H| (V = +Y, up)
//   [ ]   push / pop the turtle state (explicit stack: any depth)
//   {  .  }  start a polygon, record a vertex, end it (F and f inside a
//         polygon record their end points; the polygon is triangulated)
//   !(w)  set the width to w; ! alone multiplies it by `width-scale:` (0.7)
//   '(c)  set the colour index to c (0 … 255); ' alone adds 1
//   ~     the next module names a predefined surface (leaf, flower; declare
//         them with `module: leaf flower`); its parameter, if any, scales it
//   %     cut (handled by the derivation)
//
// Conventions. The turtle starts at the origin heading H = +Y with L = −X,
// U = +Z (right-handed, H × L = U), so planar grammars draw in the XY plane
// and '+' turns counter-clockwise, as ABOP's figures; 3D plants grow up the
// +Y axis of our Y-up meshes. Width is '!' as in ABOP and L-Py (cpfg writes
// '#'; here '#' starts a comment). '\' rolls left and '/' right, as ABOP and
// cpfg (L-Py swaps them). The frame is kept in double and re-orthonormalised
// after every rotation.
//
// Tropism (`tropism: x y z`, `elasticity: e`): after every F the heading
// turns towards T by α = e·|H × T| about H × T (ABOP eq. 2.4); when H ∥ T
// there is nothing to bend and the frame is left as it is. '$' with H ∥ V
// likewise leaves the frame unchanged.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "proc/core/stats.hpp"
#include "proc/core/types.hpp"
#include "proc/lsystem/grammar.hpp"
#include "proc/lsystem/module_string.hpp"
#include "proc/mesh/curve_set.hpp"

namespace proc::lsystem {

/// Colour indices run 0 … kMaxColor ('(c) clamps).
constexpr int kMaxColor = 255;

struct TurtleSettings {
  double angle = 90.0;      ///< degrees, from `angle:`
  double step = 1.0;        ///< `step:`
  double width = 0.1;       ///< `width:`, initial segment width (diameter)
  double widthScale = 0.7;  ///< `width-scale:`, factor of a bare '!'
  double widthFactor =
      1.0;                 ///< `width-factor:`, multiplies every width (ABOP's figures give widths in pixels)
  double stepScale = 1.0;  ///< reserved: factor of a bare '"' (not in ABOP's set)
  dvec3 tropism{0.0, 0.0, 0.0};
  double elasticity = 0.0;
  int sides = 8;  ///< `sides:`, branch mesh default
  /// `color: INDEX R G B` lines (sRGB, 0 … 1) overriding the default palette.
  std::vector<std::pair<int, vec3>> colors;
  /// From the grammar's settings (Error(kInput) at the setting for bad values).
  static TurtleSettings from(const Grammar& g);
};

struct TurtleState {
  dvec3 position{0.0, 0.0, 0.0};
  dvec3 heading{0.0, 1.0, 0.0};  ///< H
  dvec3 left{-1.0, 0.0, 0.0};    ///< L
  dvec3 up{0.0, 0.0, 1.0};       ///< U
  double width = 0.1;
  int color = 0;
};

struct TurtlePolygon {
  std::vector<dvec3> vertices;
  int color = 0;
};

struct TurtleInstance {
  std::string surface;
  TurtleState frame;
  double scale = 1.0;
};

struct TurtleResult {
  mesh::CurveSet skeleton;  ///< drawn segments: radius = width·width-factor / 2, material = colour index
  std::vector<TurtlePolygon> polygons;
  std::vector<TurtleInstance> instances;
  dvec3 boundsMin{0.0}, boundsMax{0.0};  ///< over every position the turtle visited
  TurtleState final;                     ///< the state after the last module
  std::int64_t segments = 0;
  std::int64_t skippedZeroLength = 0;
  std::int64_t skippedZeroWidth = 0;
  std::int64_t skippedPolygons = 0;   ///< fewer than 3 distinct vertices
  std::int64_t skippedInstances = 0;  ///< scale <= 0
  std::int64_t maxDepth = 0;
  std::vector<std::string> warnings;  ///< unbalanced ']' at the top level, unknown surfaces …
};

/// Interprets `s`. Stats: time "turtle", counts "segments", "polygons",
/// "instances", "skipped_zero_length", "skipped_zero_width".
TurtleResult interpretTurtle(const Grammar& g, const ModuleString& s, const TurtleSettings& settings,
                             Stats* stats = nullptr);

/// Worst |HᵀH − I| entry of a frame (orthonormality error).
double orthonormalityError(const TurtleState& t);

/// Applies a rotation by `degrees` about one of the frame's axes, as the
/// symbols do: 'U' (yaw, + = left), 'L' (pitch, + = down), 'H' (roll, + = left).
void rotateFrame(TurtleState& t, char axis, double degrees);

}  // namespace proc::lsystem
