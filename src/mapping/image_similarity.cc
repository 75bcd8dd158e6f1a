#include "drnsim/mapping/image_similarity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "drnsim/core/error.h"
#include "drnsim/mapping/occupancy_belief.h"

namespace drnsim::mapping {

void ImageSimilarityParams::Validate() const {
  if (!(free_max >= 0.0 && free_max <= 1.0))
    ThrowInputError("", 0, "image_similarity.free_max", fmt::format("{}", free_max),
                    "a probability in [0, 1]");
  if (!(occupied_min >= free_max && occupied_min <= 1.0))
    ThrowInputError("", 0, "image_similarity.occupied_min", fmt::format("{}", occupied_min),
                    fmt::format("a probability in [free_max = {}, 1]", free_max));
}

void ClassifyProbabilities(std::span<const double> probability, std::span<uint8_t> out,
                           const ImageSimilarityParams& params) {
  DRNSIM_DEMAND(out.size() == probability.size());
  for (size_t i = 0; i < probability.size(); ++i) {
    const double b = probability[i];
    out[i] = b <= params.free_max      ? kClassFree
             : b > params.occupied_min ? kClassOccupied
                                       : kClassUndetermined;  // NaN lands here
  }
}

void ClassifyLogOdds(std::span<const double> log_odds, std::span<uint8_t> out,
                     const ImageSimilarityParams& params) {
  DRNSIM_DEMAND(out.size() == log_odds.size());
  // b ≤ t ⇔ ℓ ≤ logit(t) (logit is increasing; logit(0) = −∞, logit(1) = +∞).
  const double free_max = LogOdds(params.free_max);
  const double occupied_min = LogOdds(params.occupied_min);
  for (size_t i = 0; i < log_odds.size(); ++i) {
    const double l = log_odds[i];
    out[i] = l <= free_max ? kClassFree : l > occupied_min ? kClassOccupied : kClassUndetermined;
  }
}

void ManhattanDistanceTransform(int width, int height, std::span<const uint8_t> classes, uint8_t c,
                                std::span<int32_t> out) {
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  DRNSIM_DEMAND(width > 0 && height > 0 && classes.size() == n && out.size() == n);
  // Distances never exceed width + height − 2, so "infinity" + 1 cannot overflow.
  const int32_t inf = width + height;
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    const bool src = classes[i] == c;
    out[i] = src ? 0 : inf;
    any = any || src;
  }
  if (!any) {
    std::fill(out.begin(), out.end(), kNoSource);
    return;
  }
  // Forward pass (from the left and from below), then backward (from the right and above):
  // exact for the L1 metric, since a shortest 4-connected path can be split into a monotone
  // part covered by each pass (Rosenfeld & Pfaltz 1966).
  for (int y = 0; y < height; ++y) {
    int32_t* row = out.data() + static_cast<size_t>(y) * width;
    const int32_t* below = y > 0 ? row - width : nullptr;
    for (int x = 0; x < width; ++x) {
      int32_t d = row[x];
      if (x > 0) d = std::min(d, row[x - 1] + 1);
      if (below) d = std::min(d, below[x] + 1);
      row[x] = d;
    }
  }
  for (int y = height - 1; y >= 0; --y) {
    int32_t* row = out.data() + static_cast<size_t>(y) * width;
    const int32_t* above = y + 1 < height ? row + width : nullptr;
    for (int x = width - 1; x >= 0; --x) {
      int32_t d = row[x];
      if (x + 1 < width) d = std::min(d, row[x + 1] + 1);
      if (above) d = std::min(d, above[x] + 1);
      row[x] = d;
    }
  }
}

double MeanDistanceToClass(int width, int height, std::span<const uint8_t> m1, uint8_t c,
                           std::span<const int32_t> m2_distance) {
  DRNSIM_DEMAND(m1.size() == m2_distance.size());
  int64_t count = 0, sum = 0;
  const int64_t missing = static_cast<int64_t>(width) + height;  // m2 has no class c [choice]
  for (size_t i = 0; i < m1.size(); ++i) {
    if (m1[i] != c) continue;
    ++count;
    sum += m2_distance[i] == kNoSource ? missing : m2_distance[i];
  }
  return count == 0 ? 0.0 : static_cast<double>(sum) / static_cast<double>(count);
}

ImageSimilarity ComputeImageSimilarity(int width, int height, std::span<const uint8_t> estimated,
                                       std::span<const uint8_t> truth) {
  ImageSimilarityEvaluator eval(width, height, truth);
  return eval.EvaluateClasses(estimated);
}

ImageSimilarityEvaluator::ImageSimilarityEvaluator(const grid::NavigationGrid& grid,
                                                   const ImageSimilarityParams& params)
    : ImageSimilarityEvaluator(grid.width(), grid.height(), grid.occupancy(), params) {}

ImageSimilarityEvaluator::ImageSimilarityEvaluator(int width, int height,
                                                   std::span<const uint8_t> truth,
                                                   const ImageSimilarityParams& params)
    : width_(width), height_(height), params_(params), truth_(truth.begin(), truth.end()) {
  params_.Validate();
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  DRNSIM_DEMAND(width > 0 && height > 0 && truth.size() == n);
  for (uint8_t c : truth_) DRNSIM_DEMAND(c <= kClassUndetermined);
  for (uint8_t c = kClassFree; c <= kClassOccupied; ++c) {
    truth_dt_[c].resize(n);
    ManhattanDistanceTransform(width, height, truth_, c, truth_dt_[c]);
  }
  estimated_.resize(n);
  estimated_dt_.resize(n);
}

ImageSimilarity ImageSimilarityEvaluator::EvaluateClasses(std::span<const uint8_t> est) {
  DRNSIM_DEMAND(est.size() == truth_.size());
  double d[2][2];  // [class][0: est→true, 1: true→est]
  for (uint8_t c = kClassFree; c <= kClassOccupied; ++c) {
    d[c][0] = MeanDistanceToClass(width_, height_, est, c, truth_dt_[c]);
    ManhattanDistanceTransform(width_, height_, est, c, estimated_dt_);
    d[c][1] = MeanDistanceToClass(width_, height_, truth_, c, estimated_dt_);
  }
  ImageSimilarity is;
  is.free_est_to_true = d[kClassFree][0];
  is.free_true_to_est = d[kClassFree][1];
  is.occupied_est_to_true = d[kClassOccupied][0];
  is.occupied_true_to_est = d[kClassOccupied][1];
  return is;
}

ImageSimilarity ImageSimilarityEvaluator::EvaluateProbabilities(std::span<const double> p) {
  ClassifyProbabilities(p, estimated_, params_);
  return EvaluateClasses(estimated_);
}

ImageSimilarity ImageSimilarityEvaluator::EvaluateLogOdds(std::span<const double> l) {
  ClassifyLogOdds(l, estimated_, params_);
  return EvaluateClasses(estimated_);
}

}  // namespace drnsim::mapping
