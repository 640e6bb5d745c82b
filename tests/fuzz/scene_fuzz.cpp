// libFuzzer target for the scene loader: any text either parses or throws
// proc::Error; a scene that parses saves to TOML that parses again and saves
// to the same text (the --save-scene round trip). Nothing may crash or hang.
// The memory limit is 512 MiB, below libFuzzer's -rss_limit_mb.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool limited = [] {
    proc::setMemoryLimit(std::uint64_t{512} << 20);
    return true;
  }();
  (void)limited;
  const std::string text(reinterpret_cast<const char*>(data), size);
  proc::scene::SceneDesc scene;
  try {
    scene = proc::scene::parseScene(text, "fuzz.toml");
  } catch (const proc::Error&) {
    return 0;
  }
  const std::string saved = proc::scene::saveScene(scene);
  try {
    const proc::scene::SceneDesc again = proc::scene::parseScene(saved, "fuzz.toml");
    if (proc::scene::saveScene(again) != saved) std::abort();
  } catch (const proc::Error&) {
    std::abort();  // what we write must read back
  }
  return 0;
}
