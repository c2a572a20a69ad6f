#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace nbv::sim::tools {

/// Photographic-looking surfaces built from multi-octave value noise, gradients, blobs
/// and stripes (unlike box4's flat-colour collages): soft shading, uneven lighting, grain.
/// Every style carries detail from ~16 to ~250 texture px (3 to 50 image px seen from
/// 1 m at 320x240 and 1280 px/m), where SIFT finds its features.
enum class TextureStyle {
  kPebbles,   ///< shaded stones of many sizes in a dark bed
  kTerrazzo,  ///< chips of stone in a mottled binder
  kBark,      ///< noise-warped vertical stripes with cracks and knots
  kLichen,    ///< irregular rimmed patches on weathered stone
  kMarble,    ///< warped veins on a clouded ground, with speckles
};

/// Three colours (BGR, 0-1) a texture is drawn from: dark, mid and light.
struct Palette {
  cv::Vec3f dark, mid, light;
};
inline const Palette kStonePalette{{0.18f, 0.20f, 0.22f}, {0.50f, 0.52f, 0.55f}, {0.86f, 0.88f, 0.90f}};
inline const Palette kEarthPalette{{0.08f, 0.16f, 0.26f}, {0.30f, 0.45f, 0.62f}, {0.70f, 0.82f, 0.92f}};
inline const Palette kMossPalette{{0.06f, 0.20f, 0.10f}, {0.20f, 0.55f, 0.40f}, {0.60f, 0.90f, 0.80f}};
inline const Palette kRustPalette{{0.05f, 0.10f, 0.30f}, {0.15f, 0.35f, 0.75f}, {0.55f, 0.80f, 0.98f}};
inline const Palette kSlatePalette{{0.25f, 0.12f, 0.08f}, {0.62f, 0.42f, 0.30f}, {0.95f, 0.85f, 0.78f}};
inline const Palette kPlumPalette{{0.20f, 0.06f, 0.18f}, {0.55f, 0.25f, 0.50f}, {0.92f, 0.75f, 0.90f}};

/// Every style and every palette, for generators that cycle through them.
inline constexpr TextureStyle kTextureStyles[] = {TextureStyle::kPebbles, TextureStyle::kTerrazzo,
                                                  TextureStyle::kBark, TextureStyle::kLichen,
                                                  TextureStyle::kMarble};
inline const Palette* const kPalettes[] = {&kStonePalette, &kEarthPalette, &kMossPalette,
                                           &kRustPalette,  &kSlatePalette, &kPlumPalette};

/// A `size` texture (CV_8UC3, BGR) of `style` in `palette`. Deterministic in `seed`.
cv::Mat ProceduralTexture(std::uint64_t seed, cv::Size size, TextureStyle style,
                          const Palette& palette);

}  // namespace nbv::sim::tools
