// proc terrain: its options and help.
#include "terrain_options.hpp"

namespace proc::cli {

const char* const kTerrainFooter =
    R"(Roughness: --roughness is the Hurst exponent H in [0, 1], and HIGHER H IS SMOOTHER:
  H = 1 rolling hills, H = 0.5 Brownian relief, H near 0 rough and noisy.
  Displacements follow the fBm law sigma(d) = amplitude * (d / L)^H.

The world: samples are addressed by integer world coordinates. --size sets the
coarse lattice (the covering 2^n + 1; other sizes are generated on it and cropped);
--window X0,Y0,W,H cuts any part of that unbounded world, bit-identical to the same
crop of a larger run. Output formats follow the extension: .png (16-bit), .exr
(float), .tif, .r16/.raw (16-bit little-endian + JSON sidecar); meshes .obj .ply
.stl .off .glb. Integer height maps are normalised to the height range (stored in
the metadata as proc:height_min / proc:height_max); EXR keeps world heights.

Examples:
  proc terrain --size 1025 --roughness 0.8 --seed 7 --height out/h.png --normal out/n.png
  proc terrain --size 1025 --seed 7 --mesh out/t.obj --decimate 0.5
  proc terrain --size 1024 --wrap --method square-square -o tile.exr
  proc terrain --size 4097 --window 1000000,0,512,512 -o far.png --json)";

void addTerrainOptions(CLI::App& cmd, TerrainOptions& o) {
  const auto* g = "Terrain";
  cmd.add_option("--size", o.size, "Lattice size N or WxH (any size; 2^n+1 avoids cropping)")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--roughness,--hurst", o.roughness, "Hurst exponent H in [0,1]; HIGHER IS SMOOTHER")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--amplitude", o.amplitude, "Std. deviation of the coarse lattice heights (world units)")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--cell-size", o.cellSize, "Distance between samples (world units, metres)")
      ->capture_default_str()
      ->group(g);
  cmd.add_option("--seed", o.seed, "Unsigned 64-bit seed")->capture_default_str()->group(g);
  cmd.add_option("--method", o.method,
                 "diamond-square (classic; creases along early subdivision lines) or "
                 "square-square (Miller 1986, crease-free)")
      ->capture_default_str()
      ->check(CLI::IsMember({"diamond-square", "ds", "square-square", "ss"}))
      ->group(g);
  cmd.add_option("--corners", o.corners,
                 "A,B,C,D: heights at world (0,0), (L,0), (0,L), (L,L) (diamond-square)")
      ->group(g);
  cmd.add_flag("--wrap", o.wrap, "Periodic world: the terrain tiles (size 2^n or 2^n+1)")->group(g);
  cmd.add_option("--window", o.window, "X0,Y0,W,H: produce only this window of the world")->group(g);

  const auto* out = "Outputs";
  cmd.add_option("-o,--height", o.height, "Height map")->group(out);
  cmd.add_option("--normal", o.normal, "Tangent-space normal map, encoded (n+1)/2, linear")->group(out);
  cmd.add_option("--normal-convention", o.convention, "opengl (green up, Y+) or directx (Y-)")
      ->capture_default_str()
      ->check(CLI::IsMember({"opengl", "directx"}))
      ->group(out);
  cmd.add_option("--bump", o.bump, "Bump map: height normalised to [0,1]")->group(out);
  cmd.add_option("--slope", o.slope, "Slope map in degrees (EXR/TIFF float: degrees; PNG: degrees/90)")
      ->group(out);
  cmd.add_option("--curvature", o.curvature, "Mean curvature map in 1/world units (EXR/TIFF float)")
      ->group(out);
  cmd.add_option("--mesh", o.mesh, "Triangle mesh (Y up, metres)")->group(out);
  cmd.add_option("--decimate", o.decimate,
                 "Adaptive mesh: every grid point within this vertical distance (world units) of the "
                 "surface; window edges depend only on their own samples, so tiles meet")
      ->group(out);
  cmd.add_option("--triangles", o.triangles,
                 "Adaptive mesh with this many triangles (the worst points first); reports its error")
      ->group(out);
  addMeshPrecisionOption(cmd, o.precision, out);
  cmd.add_option("--height-range", o.heightRange,
                 "LO,HI: fixed range for integer height/bump maps (default: the terrain's min,max)")
      ->group(out);
  cmd.add_option("--height-scale", o.heightScale, "Vertical scale applied to maps and mesh")
      ->capture_default_str()
      ->group(out);
  o.bitsOption =
      cmd.add_option("--bits", o.bits,
                     "Bits per channel: PNG/TIFF 8 or 16, or 32 (float TIFF); EXR 16 (half) or 32 (float, "
                     "the default)")
          ->capture_default_str()
          ->check(CLI::IsMember({8, 16, 32}))
          ->group(out);
  cmd.add_flag("--raw-flip", o.rawFlip, "Write RAW rows bottom-up (Unity's orientation)")->group(out);
  cmd.add_flag("--analyze", o.analyze,
               "Measure the result: Hurst exponent (structure function, spectrum), crease score")
      ->group(out);
  addCommonOptions(cmd, o.common);
  addOutputOptions(cmd, o.common);
}

}  // namespace proc::cli
