// Memory limit: every generator estimates its peak allocation and checks it
// against the limit *before* allocating, so an impossible request is a clear
// error instead of an out-of-memory kill.
#pragma once

#include <cstdint>
#include <string_view>

namespace proc {

/// The machine's RAM in bytes.
std::uint64_t physicalMemory();

/// What this process may use: the machine's RAM, or less where its cgroup
/// (memory.max, v1 memory.limit_in_bytes, ancestors included) or ulimit
/// (RLIMIT_AS less the address space already mapped, RLIMIT_DATA) says so.
std::uint64_t defaultMemoryLimit();

/// The process-wide limit (default: defaultMemoryLimit()).
std::uint64_t memoryLimit();
void setMemoryLimit(std::uint64_t bytes);

/// Throws Error(kInput) "<what> needs 37.3 GiB, more than the memory limit of
/// 23.4 GiB (--memory-limit)" if bytes exceeds the limit.
void checkMemory(std::uint64_t bytes, std::string_view what);

/// Parses "8G", "512MiB", "1.5GB", "1e9", "4096" (binary multiples for K/M/G/T
/// with or without "iB"/"B"). Throws Error(kUsage) on anything else or zero.
std::uint64_t parseByteSize(std::string_view text);

/// Saturating a * b for size estimates (UINT64_MAX on overflow).
std::uint64_t mulSat(std::uint64_t a, std::uint64_t b);
std::uint64_t addSat(std::uint64_t a, std::uint64_t b);

}  // namespace proc
