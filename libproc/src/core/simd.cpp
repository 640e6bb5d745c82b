#include "proc/core/simd.hpp"

#include <atomic>

namespace proc {

namespace {
std::atomic<SimdMode> g_mode{SimdMode::kAuto};
}

SimdMode simdMode() { return g_mode.load(std::memory_order_relaxed); }
void setSimdMode(SimdMode mode) { g_mode.store(mode, std::memory_order_relaxed); }

}  // namespace proc
