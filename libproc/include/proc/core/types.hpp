// Basic vocabulary types shared by every module: GLM vector aliases and
// fixed-width integers. Light on purpose: included nearly everywhere.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace proc {

using glm::dvec2;
using glm::dvec3;
using glm::ivec2;
using glm::vec2;
using glm::vec3;
using glm::vec4;
using u8vec4 = glm::vec<4, std::uint8_t>;

/// Library version, as written into output metadata.
inline constexpr const char* kVersion = "0.1.0";

}  // namespace proc
