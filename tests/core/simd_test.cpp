#include "proc/core/simd.hpp"

#include <gtest/gtest.h>

namespace proc {
namespace {

TEST(Simd, ModeIsSetProcessWide) {
  const SimdMode saved = simdMode();
  setSimdMode(SimdMode::kScalar);
  EXPECT_EQ(simdMode(), SimdMode::kScalar);
  setSimdMode(SimdMode::kAuto);
  EXPECT_EQ(simdMode(), SimdMode::kAuto);
  setSimdMode(saved);
}

}  // namespace
}  // namespace proc
