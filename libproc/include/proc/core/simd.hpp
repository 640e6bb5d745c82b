// Process-wide SIMD choice. kAuto lets SIMD kernels (Highway, runtime
// dispatch) pick the best target; kScalar forces the portable path, whose
// output is byte-identical on every x86-64 machine. Set by `--simd scalar`
// or PROC_SIMD=scalar.
#pragma once

namespace proc {

enum class SimdMode { kAuto, kScalar };

SimdMode simdMode();
void setSimdMode(SimdMode mode);

}  // namespace proc
