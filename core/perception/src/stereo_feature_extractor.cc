#include "nbv/core/stereo_feature_extractor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/internal/descriptor_distance.h"

namespace nbv {
namespace {

[[noreturn]] void BadOption(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream os;
  os << "StereoFeatureOptions." << field << " = " << value << " is invalid: " << allowed;
  throw std::invalid_argument(os.str());
}

std::string Describe(const cv::Mat& image) {
  std::ostringstream os;
  os << image.cols << "x" << image.rows << " with " << image.channels() << " channel(s) of depth "
     << image.depth();
  return os.str();
}

cv::Mat ToGrey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// Normalised cross-correlation of two equally sized CV_32F patches.
double Ncc(const cv::Mat& a, const cv::Mat& b) {
  const cv::Scalar mean_a = cv::mean(a), mean_b = cv::mean(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (int r = 0; r < a.rows; ++r) {
    const float* pa = a.ptr<float>(r);
    const float* pb = b.ptr<float>(r);
    for (int c = 0; c < a.cols; ++c) {
      const double da = pa[c] - mean_a[0], db = pb[c] - mean_b[0];
      sab += da * db;
      saa += da * da;
      sbb += db * db;
    }
  }
  if (saa <= 1e-9 || sbb <= 1e-9) return -1.0;
  return sab / std::sqrt(saa * sbb);
}

// Candidate right keypoint j for a left keypoint, with its descriptor distance.
struct Candidate {
  int right = -1;
  float distance = 0.0f;
};

}  // namespace

void StereoFeatureOptions::Validate() const {
  ThrowUnlessInBounds(*this, "StereoFeatureOptions.");
  if (!(max_disparity_px > min_disparity_px))
    BadOption("max_disparity_px", max_disparity_px, "must be > min_disparity_px");
}

StereoFeatureExtractor::StereoFeatureExtractor(const StereoFeatureOptions& options)
    : options_(options) {
  options_.Validate();
}

namespace {

void CheckStereoPair(const cv::Mat& left, const cv::Mat& right) {
  auto valid_type = [](const cv::Mat& m) {
    return !m.empty() && m.depth() == CV_8U && (m.channels() == 1 || m.channels() == 3);
  };
  if (!valid_type(left) || !valid_type(right) || left.size() != right.size() ||
      left.channels() != right.channels()) {
    throw std::invalid_argument(
        "stereo pair: left image is " + Describe(left) + ", right image is " + Describe(right) +
        "; both must be non-empty 8-bit grey or BGR images of the same size");
  }
}

// SIFT keypoints and descriptors of both images.
struct SiftPair {
  std::vector<cv::KeyPoint> kp_left, kp_right;
  cv::Mat desc_left, desc_right;
};

// OpenCV SIFT with the options' parameters (both detectors).
cv::Ptr<cv::SIFT> MakeSift(const StereoFeatureOptions& o) {
  return cv::SIFT::create(o.sift_max_features, o.sift_octave_layers, o.sift_contrast_threshold,
                          o.sift_edge_threshold, o.sift_sigma);
}

// SIFT keypoints and descriptors of `grey`, or of the part inside `rect` (StereoRegion:
// SIFT on the padded, aligned crop with a mask of `rect`, keypoints moved back into image
// coordinates).
void DetectAndCompute(cv::SIFT& sift, const cv::Mat& grey, const std::optional<cv::Rect>& rect,
                      int pad, int align, std::vector<cv::KeyPoint>* keypoints,
                      cv::Mat* descriptors) {
  if (!rect) {
    sift.detectAndCompute(grey, cv::noArray(), *keypoints, *descriptors);
    return;
  }
  const cv::Rect image(0, 0, grey.cols, grey.rows);
  const cv::Rect inside = *rect & image;
  keypoints->clear();
  *descriptors = cv::Mat(0, 128, CV_32F);
  if (inside.empty()) return;
  NBV_DEMAND(pad >= 0 && align >= 1, "StereoRegion needs pad_px >= 0 and align_px >= 1");
  pad = std::min(pad, grey.cols + grey.rows);
  const int x0 = std::max(0, (inside.x - pad) / align * align);
  const int y0 = std::max(0, (inside.y - pad) / align * align);
  const cv::Rect crop =
      cv::Rect(cv::Point(x0, y0), cv::Point(inside.br().x + pad, inside.br().y + pad)) & image;
  cv::Mat mask = cv::Mat::zeros(crop.size(), CV_8U);
  mask(inside - crop.tl()).setTo(255);
  sift.detectAndCompute(grey(crop), mask, *keypoints, *descriptors);
  for (cv::KeyPoint& k : *keypoints) {
    k.pt.x += static_cast<float>(crop.x);
    k.pt.y += static_cast<float>(crop.y);
  }
}

SiftPair DetectSift(const cv::Mat& grey_left, const cv::Mat& grey_right,
                    const StereoFeatureOptions& o, const std::optional<StereoRegion>& region) {
  const cv::Ptr<cv::SIFT> sift = MakeSift(o);
  SiftPair s;
  // Left and right as two parallel tasks when OpenCV has threads (each then runs SIFT
  // serially inside: nested parallel_for_ is serial); the results do not depend on it.
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& range) {
    for (int side = range.start; side < range.end; ++side) {
      if (side == 0) {
        DetectAndCompute(*sift, grey_left, region ? std::optional(region->left) : std::nullopt,
                         region ? region->pad_px : 0, region ? region->align_px : 1,
                         &s.kp_left, &s.desc_left);
      } else {
        DetectAndCompute(*sift, grey_right, region ? std::optional(region->right) : std::nullopt,
                         region ? region->pad_px : 0, region ? region->align_px : 1,
                         &s.kp_right, &s.desc_right);
      }
    }
  });
  return s;
}

// Per left keypoint, the right keypoints within the row tolerance, disparity range and
// scale ratio, with their descriptor distances; and, for the left-right check, the best
// left keypoint of each right keypoint.
struct EpipolarCandidates {
  std::vector<std::vector<Candidate>> of_left;
  std::vector<int> best_left_of_right;
};

EpipolarCandidates FindCandidates(const SiftPair& s, const StereoFeatureOptions& o) {
  // Right keypoints sorted by row, to find those within the row tolerance quickly.
  std::vector<int> right_by_row(s.kp_right.size());
  for (size_t j = 0; j < s.kp_right.size(); ++j) right_by_row[j] = static_cast<int>(j);
  std::stable_sort(right_by_row.begin(), right_by_row.end(),
                   [&](int a, int b) { return s.kp_right[a].pt.y < s.kp_right[b].pt.y; });
  std::vector<float> right_rows(right_by_row.size());
  for (size_t k = 0; k < right_by_row.size(); ++k) right_rows[k] = s.kp_right[right_by_row[k]].pt.y;

  EpipolarCandidates out;
  out.of_left.resize(s.kp_left.size());
  out.best_left_of_right.assign(s.kp_right.size(), -1);
  std::vector<float> best_left_distance(s.kp_right.size(), std::numeric_limits<float>::max());
  const float tol = static_cast<float>(o.row_tolerance_px);
  for (int i = 0; i < static_cast<int>(s.kp_left.size()); ++i) {
    const cv::KeyPoint& a = s.kp_left[i];
    const auto lo = std::lower_bound(right_rows.begin(), right_rows.end(), a.pt.y - tol);
    const auto hi = std::upper_bound(right_rows.begin(), right_rows.end(), a.pt.y + tol);
    const float* da = s.desc_left.ptr<float>(i);
    for (auto it = lo; it != hi; ++it) {
      const int j = right_by_row[it - right_rows.begin()];
      const cv::KeyPoint& b = s.kp_right[j];
      const double d = a.pt.x - b.pt.x;
      // Keypoint disparity may move by up to the correlation search under refinement.
      if (d < o.min_disparity_px - 1.0 || d > o.max_disparity_px + 1.0) continue;
      const double scale = std::max(a.size, b.size) / std::max(1e-6f, std::min(a.size, b.size));
      if (scale > o.max_scale_ratio) continue;
      const float dist =
          internal::DescriptorDistance(da, s.desc_right.ptr<float>(j), s.desc_left.cols);
      out.of_left[i].push_back({j, dist});
      if (dist < best_left_distance[j]) {
        best_left_distance[j] = dist;
        out.best_left_of_right[j] = i;
      }
    }
  }
  return out;
}

// Left keypoint i's match: its nearest candidate when it passes the distance, ratio and
// left-right tests; none otherwise.
std::optional<Candidate> AcceptedCandidate(int i, const EpipolarCandidates& c,
                                           const StereoFeatureOptions& o) {
  const std::vector<Candidate>& cands = c.of_left[i];
  if (cands.empty()) return std::nullopt;
  Candidate best{-1, std::numeric_limits<float>::max()};
  float second = std::numeric_limits<float>::max();
  for (const Candidate& k : cands) {
    if (k.distance < best.distance) {
      second = best.distance;
      best = k;
    } else if (k.distance < second) {
      second = k.distance;
    }
  }
  if (best.distance > o.max_descriptor_distance) return std::nullopt;
  if (second < std::numeric_limits<float>::max() && !(best.distance < o.ratio * second)) {
    return std::nullopt;
  }
  if (o.left_right_check && c.best_left_of_right[best.right] != i) return std::nullopt;
  return best;
}

// The disparity of a keypoint pair refined by normalised cross-correlation along the row
// (a parabola through the peak and its neighbours), or unchanged when the windows leave
// the images or the peak is on the search's edge or weak.
double RefineDisparity(const cv::Mat& grey_left_f, const cv::Mat& grey_right_f,
                       const cv::Point2f& uv, double disparity, const StereoFeatureOptions& o) {
  const int h = o.correlation_half_window_px;
  const int search = o.correlation_search_px;
  const cv::Size patch_size(2 * h + 1, 2 * h + 1);
  const double width = grey_left_f.cols, height = grey_left_f.rows;
  const double u = uv.x, v = uv.y;
  const double margin = h + 1.0;
  const double u_right_min = u - disparity - search - margin;
  const double u_right_max = u - disparity + search + margin;
  if (!(u - margin >= 0 && u + margin < width && v - margin >= 0 && v + margin < height &&
        u_right_min >= 0 && u_right_max < width)) {
    return disparity;
  }
  cv::Mat patch_left, patch_right;
  cv::getRectSubPix(grey_left_f, patch_size, uv, patch_left);
  std::vector<double> ncc(2 * search + 1);
  for (int s = -search; s <= search; ++s) {
    const float ur = static_cast<float>(u - (disparity + s));
    cv::getRectSubPix(grey_right_f, patch_size, cv::Point2f(ur, uv.y), patch_right);
    ncc[s + search] = Ncc(patch_left, patch_right);
  }
  const int peak = static_cast<int>(std::max_element(ncc.begin(), ncc.end()) - ncc.begin());
  if (peak > 0 && peak < 2 * search && ncc[peak] >= o.min_correlation) {
    const double cm = ncc[peak - 1], c0 = ncc[peak], cp = ncc[peak + 1];
    const double denom = cm - 2.0 * c0 + cp;
    const double offset = denom < 0 ? 0.5 * (cm - cp) / denom : 0.0;
    disparity += (peak - search) + offset;
  }
  return disparity;
}

// NCC of `patch` ((2h+1)^2, CV_32F) against every window of the row strip of `image_f`
// centred at x = u - d, d = d_hi, d_hi - 1, ..., d_lo, on row v: result[k] is for
// d = d_hi - k (-1 where the window is flat). The strip is sampled at u's sub-pixel
// position (cv::getRectSubPix); the window sums slide along its columns.
cv::Mat CorrelateAlongRow(const cv::Mat& image_f, const cv::Mat& patch, float u, float v, int d_lo,
                          int d_hi) {
  const int w = patch.rows;
  const int n = d_hi - d_lo + 1;
  cv::Mat strip;
  cv::getRectSubPix(image_f, cv::Size(w - 1 + n, w),
                    cv::Point2f(u - 0.5f * static_cast<float>(d_lo + d_hi), v), strip);
  // Zero-mean patch: sum (p - mean p) s = sum (p - mean p)(s - mean s).
  cv::Mat p0 = patch - cv::mean(patch)[0];
  const double spp = p0.dot(p0);
  // Column sums of s and s^2 along the strip.
  std::vector<double> col_s(strip.cols, 0.0), col_ss(strip.cols, 0.0);
  for (int r = 0; r < w; ++r) {
    const float* row = strip.ptr<float>(r);
    for (int c = 0; c < strip.cols; ++c) {
      col_s[c] += row[c];
      col_ss[c] += static_cast<double>(row[c]) * row[c];
    }
  }
  cv::Mat result(1, n, CV_32F);
  double ws = 0.0, wss = 0.0;
  for (int c = 0; c < w - 1; ++c) {
    ws += col_s[c];
    wss += col_ss[c];
  }
  const double area = static_cast<double>(w) * w;
  for (int k = 0; k < n; ++k) {
    ws += col_s[k + w - 1];
    wss += col_ss[k + w - 1];
    float sps = 0.0f;
    for (int r = 0; r < w; ++r) {
      const float* pr = p0.ptr<float>(r);
      const float* sr = strip.ptr<float>(r) + k;
      for (int c = 0; c < w; ++c) sps += pr[c] * sr[c];
    }
    const double sss = wss - ws * ws / area;
    result.at<float>(0, k) =
        spp > 1e-6 && sss > 1e-6 ? static_cast<float>(sps / std::sqrt(spp * sss)) : -1.0f;
    ws -= col_s[k];
    wss -= col_ss[k];
  }
  return result;
}

// Index of the maximum of a 1 x n CV_32F row.
int ArgMax(const cv::Mat& row) {
  const float* p = row.ptr<float>(0);
  return static_cast<int>(std::max_element(p, p + row.cols) - p);
}

// kFast's partner search: the sub-pixel disparity of left keypoint `uv` by normalised
// cross-correlation along its row of the right image, with the checks StereoDetector::kFast
// lists; nullopt when one fails.
std::optional<double> SearchRow(const cv::Mat& left_f, const cv::Mat& right_f,
                                        const cv::Point2f& uv, const StereoFeatureOptions& o) {
  const int h = o.search_half_window_px;
  const double margin = h + 1.0;
  if (!(uv.x - margin >= 0 && uv.x + margin < left_f.cols && uv.y - margin >= 0 &&
        uv.y + margin < left_f.rows)) {
    return std::nullopt;
  }
  // Whole-pixel disparities one beyond the range either side (a peak on the edge of the
  // searched span is rejected), no further than the right image reaches.
  const int d_lo = std::max(0, static_cast<int>(std::floor(o.min_disparity_px)) - 1);
  const int d_hi =
      std::min(static_cast<int>(std::ceil(o.max_disparity_px)) + 1, static_cast<int>(uv.x - margin));
  if (d_hi - d_lo < 2) return std::nullopt;
  const cv::Size patch_size(2 * h + 1, 2 * h + 1);
  cv::Mat patch;
  cv::getRectSubPix(left_f, patch_size, uv, patch);
  const cv::Mat ncc = CorrelateAlongRow(right_f, patch, uv.x, uv.y, d_lo, d_hi);
  const float* c = ncc.ptr<float>(0);
  const int k = ArgMax(ncc);
  if (k == 0 || k == ncc.cols - 1 || !(c[k] >= o.search_min_correlation)) return std::nullopt;
  for (int j = 0; j < ncc.cols; ++j) {
    if (std::abs(j - k) > 2 && !(c[j] < o.search_uniqueness * c[k])) return std::nullopt;
  }
  const int d = d_hi - k;
  // Left-right check: the right window's best match in the left image, searched over the
  // same range, is the keypoint (within 1 px).
  cv::Mat back_patch;
  cv::getRectSubPix(right_f, patch_size, cv::Point2f(uv.x - static_cast<float>(d), uv.y), back_patch);
  const int back_lo = d_lo, back_hi = std::min(d_hi, static_cast<int>(left_f.cols - 1 - margin - (uv.x - d)));
  if (back_hi - back_lo < 2) return std::nullopt;
  // back[k] is the left window at x = (u - d) + back_lo + k (the search mirrored).
  const cv::Mat back = CorrelateAlongRow(left_f, back_patch, uv.x - static_cast<float>(d),
                                         uv.y, -back_hi, -back_lo);
  const int e = back_lo + ArgMax(back);  // x offset of the best left window from u - d
  if (std::abs(e - d) > 1) return std::nullopt;
  // Every half of the window (left, right, top, bottom) matches on its own: near a depth
  // edge the half across it does not (the window's other half holds the peak).
  {
    const cv::Mat& window = back_patch;  // the right window at the disparity found
    const cv::Rect halves[4] = {cv::Rect(0, 0, h + 1, 2 * h + 1), cv::Rect(h, 0, h + 1, 2 * h + 1),
                                cv::Rect(0, 0, 2 * h + 1, h + 1), cv::Rect(0, h, 2 * h + 1, h + 1)};
    for (const cv::Rect& r : halves) {
      if (!(Ncc(patch(r), window(r)) >= o.search_min_half_correlation)) return std::nullopt;
    }
  }
  const double cm = c[k - 1], c0 = c[k], cp = c[k + 1];
  const double denom = cm - 2.0 * c0 + cp;
  // Along k the disparity falls: d(k) = d_hi - k.
  const double offset = denom < 0 ? 0.5 * (cm - cp) / denom : 0.0;
  return d - offset;
}

// StereoDetector::kFast: SIFT on the left image, correlation along the rows of the right.
StereoMatches MatchByCorrelation(const cv::Mat& grey_left, const cv::Mat& grey_right,
                                 const StereoFeatureOptions& o, StageTimes* times,
                                 const std::optional<StereoRegion>& region) {
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  {
    const ScopedStageTimer detection(times, "perception/detection");
    DetectAndCompute(*MakeSift(o), grey_left, region ? std::optional(region->left) : std::nullopt,
                     region ? region->pad_px : 0, region ? region->align_px : 1,
                         &kp, &desc);
  }
  const ScopedStageTimer matching(times, "perception/stereo_matching");
  StereoMatches out;
  out.left_keypoints = static_cast<int>(kp.size());
  out.descriptors = cv::Mat(0, 128, CV_32F);
  if (kp.empty()) return out;
  NBV_DEMAND(desc.type() == CV_32F, "SIFT descriptors are expected to be CV_32F");
  cv::Mat left_f, right_f;
  grey_left.convertTo(left_f, CV_32F);
  grey_right.convertTo(right_f, CV_32F);
  std::vector<std::optional<double>> found(kp.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(kp.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) found[i] = SearchRow(left_f, right_f, kp[i].pt, o);
  });
  std::vector<int> kept_rows;
  for (int i = 0; i < static_cast<int>(kp.size()); ++i) {
    if (!found[i]) continue;
    const double disparity = *found[i];
    if (disparity < o.min_disparity_px || disparity > o.max_disparity_px) continue;
    StereoMatch m;
    m.uv = Eigen::Vector2d(kp[i].pt.x, kp[i].pt.y);
    m.disparity_px = disparity;
    m.left_index = i;
    m.size_px = kp[i].size;
    out.matches.push_back(m);
    kept_rows.push_back(i);
  }
  out.descriptors = cv::Mat(static_cast<int>(kept_rows.size()), 128, CV_32F);
  for (size_t k = 0; k < kept_rows.size(); ++k) {
    desc.row(kept_rows[k]).copyTo(out.descriptors.row(static_cast<int>(k)));
  }
  return out;
}

}  // namespace

StereoMatches StereoFeatureExtractor::Match(const cv::Mat& left, const cv::Mat& right,
                                            StageTimes* times,
                                            const std::optional<StereoRegion>& region) const {
  CheckStereoPair(left, right);
  if (options_.detector == StereoDetector::kFast) {
    return MatchByCorrelation(ToGrey(left), ToGrey(right), options_, times, region);
  }
  cv::Mat grey_left, grey_right;
  SiftPair sift;
  {
    const ScopedStageTimer detection(times, "perception/detection");
    grey_left = ToGrey(left);
    grey_right = ToGrey(right);
    sift = DetectSift(grey_left, grey_right, options_, region);
  }
  const ScopedStageTimer matching(times, "perception/stereo_matching");
  StereoMatches out;
  out.left_keypoints = static_cast<int>(sift.kp_left.size());
  out.right_keypoints = static_cast<int>(sift.kp_right.size());
  out.descriptors = cv::Mat(0, 128, CV_32F);
  if (sift.kp_left.empty() || sift.kp_right.empty()) return out;
  NBV_DEMAND(sift.desc_left.type() == CV_32F && sift.desc_right.type() == CV_32F,
             "SIFT descriptors are expected to be CV_32F");
  const EpipolarCandidates candidates = FindCandidates(sift, options_);
  cv::Mat grey_left_f, grey_right_f;
  const bool refine = options_.subpixel == SubpixelMethod::kCorrelation;
  if (refine) {
    grey_left.convertTo(grey_left_f, CV_32F);
    grey_right.convertTo(grey_right_f, CV_32F);
  }
  std::vector<int> kept_rows;
  for (int i = 0; i < static_cast<int>(sift.kp_left.size()); ++i) {
    const std::optional<Candidate> best = AcceptedCandidate(i, candidates, options_);
    if (!best) continue;
    const cv::KeyPoint& a = sift.kp_left[i];
    double disparity = a.pt.x - sift.kp_right[best->right].pt.x;
    if (refine) disparity = RefineDisparity(grey_left_f, grey_right_f, a.pt, disparity, options_);
    if (disparity < options_.min_disparity_px || disparity > options_.max_disparity_px) continue;
    StereoMatch m;
    m.uv = Eigen::Vector2d(a.pt.x, a.pt.y);
    m.disparity_px = disparity;
    m.left_index = i;
    m.right_index = best->right;
    m.size_px = a.size;
    m.descriptor_distance = best->distance;
    out.matches.push_back(m);
    kept_rows.push_back(i);
  }
  out.descriptors = cv::Mat(static_cast<int>(kept_rows.size()), 128, CV_32F);
  for (size_t k = 0; k < kept_rows.size(); ++k) {
    sift.desc_left.row(kept_rows[k]).copyTo(out.descriptors.row(static_cast<int>(k)));
  }
  return out;
}

StereoFeature StereoFeatureExtractor::Triangulate(const Eigen::Vector2d& uv, double disparity_px,
                                                  const StereoCalibration& c) const {
  NBV_DEMAND(disparity_px > 0, "Triangulate needs a positive disparity");
  const double d = disparity_px;
  const double Z = c.fx() * c.baseline_m / d;
  const double X = (uv.x() - c.cx()) * Z / c.fx();
  const double Y = (uv.y() - c.cy()) * Z / c.fy();
  StereoFeature f;
  f.p_C = Eigen::Vector3d(X, Y, Z);
  f.uv = uv;
  f.disparity_px = d;
  // J = d(X, Y, Z) / d(u, v, d).
  Eigen::Matrix3d J;
  J << Z / c.fx(), 0.0, -X / d,
       0.0, Z / c.fy(), -Y / d,
       0.0, 0.0, -Z / d;
  const Eigen::Vector3d var(options_.pixel_sigma_px * options_.pixel_sigma_px,
                            options_.pixel_sigma_px * options_.pixel_sigma_px,
                            options_.disparity_sigma_px * options_.disparity_sigma_px);
  f.cov_C = J * var.asDiagonal() * J.transpose();
  return f;
}

Measurement StereoFeatureExtractor::Extract(const StereoFrame& frame,
                                            const StereoCalibration& calibration,
                                            StageTimes* times,
                                            const std::optional<StereoRegion>& region) const {
  if (frame.left.size() != calibration.size || frame.right.size() != calibration.size) {
    std::ostringstream os;
    os << "stereo frame: left image " << frame.left.cols << "x" << frame.left.rows
       << ", right image " << frame.right.cols << "x" << frame.right.rows
       << " do not match the calibration's " << calibration.size.width << "x"
       << calibration.size.height;
    throw std::invalid_argument(os.str());
  }
  const StereoMatches matches = Match(frame.left, frame.right, times, region);
  Measurement m;
  m.stamp_s = frame.stamp_s;
  m.features.reserve(matches.matches.size());
  for (const StereoMatch& s : matches.matches) {
    m.features.push_back(Triangulate(s.uv, s.disparity_px, calibration));
  }
  m.descriptors = matches.descriptors;
  return m;
}

}  // namespace nbv
