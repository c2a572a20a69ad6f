#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace nbv::sim::tools {

/// box4's texture style: a high-contrast collage of shapes and glyphs at scales from ~6 to
/// ~150 px on a width x height canvas (the paper used magazine cut-outs), so that SIFT
/// finds many features at 320x240 from a ring of 1 m. A non-empty `caption` is drawn as a
/// big outlined numeral in the middle (box4's distinguishing faces). Deterministic in
/// `seed`.
cv::Mat CollageTexture(std::uint64_t seed, int width, int height, const std::string& caption);

}  // namespace nbv::sim::tools
