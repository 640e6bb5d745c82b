// Textures of a scene, made once per spec and use (internal to the scene
// module): "checker", a noise preset behind render's Texture interface, or
// an image file decoded into linear texels.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "proc/render/texture.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene::detail {

class TextureCache {
 public:
  /// The texture of `d` (null if d is empty), made on first use; errors are
  /// prefixed with d.where. `height`: a bump map (one channel, not sRGB);
  /// `alpha`: an image's alpha channel is kept (a texture layer).
  std::shared_ptr<const render::Texture> get(const TextureDesc& d, std::uint64_t seed, bool height,
                                             bool alpha = false);

 private:
  static std::shared_ptr<const render::Texture> make(const TextureDesc& d, std::uint64_t seed, bool height,
                                                     bool alpha);
  std::map<std::string, std::shared_ptr<const render::Texture>> cache_;
};

}  // namespace proc::scene::detail
