// Image similarity IS between an estimated and the true occupancy map (eqs. 27–28, spec §7):
//   IS(m̂, m) = Σ_{c∈{0,1}} d(m̂, m, c) + d(m, m̂, c),
// d(m1, m2, c) = mean over the cells of class c in m1 of the Manhattan distance (in cells) to
// the nearest class-c cell of m2; 0 if m1 has no class-c cell; if m2 has none, each such
// distance is width + height [choice]. Lower is better; IS(m, m) = 0.
//
// The nearest-cell distances come from an exact L1 distance transform (two raster passes with
// unit 4-neighbour steps, exact for the Manhattan metric), linear in the number of cells.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "drnsim/grid/navigation_grid.h"

namespace drnsim::mapping {

/// Cell classes of a map: 0 free, 1 occupied, 2 undetermined (in neither class). The ground
/// truth grid::NavigationGrid::occupancy() is a class map as it stands.
inline constexpr uint8_t kClassFree = 0;
inline constexpr uint8_t kClassOccupied = 1;
inline constexpr uint8_t kClassUndetermined = 2;

/// Thresholds of the estimated map (spec §7, eq. 27): b ≤ free_max → 0, b > occupied_min → 1,
/// otherwise undetermined.
struct ImageSimilarityParams {
  double free_max = 0.4;
  double occupied_min = 0.6;
  /// Throws InputError ("image_similarity.free_max", …) unless 0 ≤ free_max ≤ occupied_min ≤ 1.
  void Validate() const;
};

/// The four terms of eq. 27 and their sums.
struct ImageSimilarity {
  double free_est_to_true = 0.0;      ///< d(m̂, m, 0)
  double free_true_to_est = 0.0;      ///< d(m, m̂, 0)
  double occupied_est_to_true = 0.0;  ///< d(m̂, m, 1)
  double occupied_true_to_est = 0.0;  ///< d(m, m̂, 1)
  double free() const { return free_est_to_true + free_true_to_est; }
  double occupied() const { return occupied_est_to_true + occupied_true_to_est; }
  double total() const { return free() + occupied(); }
};

/// Classes of probabilities (NaN → undetermined). `out` has the size of `probability`.
void ClassifyProbabilities(std::span<const double> probability, std::span<uint8_t> out,
                           const ImageSimilarityParams& params = {});
/// Classes of log-odds (the same thresholds, compared in log-odds: no exp per cell).
void ClassifyLogOdds(std::span<const double> log_odds, std::span<uint8_t> out,
                     const ImageSimilarityParams& params = {});

/// Exact Manhattan distance (cells) from every cell of a width × height row-major map to the
/// nearest cell of class `c`; every entry is `kNoSource` when the map has none. `out` has
/// width·height entries. Two passes, O(cells).
inline constexpr int32_t kNoSource = INT32_MAX;
void ManhattanDistanceTransform(int width, int height, std::span<const uint8_t> classes, uint8_t c,
                                std::span<int32_t> out);

/// d(m1, m2, c) of eq. 28 given the distance transform of m2 for class c.
double MeanDistanceToClass(int width, int height, std::span<const uint8_t> m1, uint8_t c,
                           std::span<const int32_t> m2_distance);

/// IS of an estimated class map against the true one (eq. 27), both width × height,
/// row-major (CellId order). Allocates its scratch; see ImageSimilarityEvaluator to reuse it.
ImageSimilarity ComputeImageSimilarity(int width, int height, std::span<const uint8_t> estimated,
                                       std::span<const uint8_t> truth);

/// IS against a fixed ground truth, many times (IS vs time, spec §7): keeps the truth's
/// distance transforms and the scratch, so Evaluate* allocate nothing.
class ImageSimilarityEvaluator {
 public:
  /// The truth is the grid's ground truth m_j.
  explicit ImageSimilarityEvaluator(const grid::NavigationGrid& grid,
                                    const ImageSimilarityParams& params = {});
  ImageSimilarityEvaluator(int width, int height, std::span<const uint8_t> truth,
                           const ImageSimilarityParams& params = {});

  ImageSimilarity EvaluateClasses(std::span<const uint8_t> estimated);
  ImageSimilarity EvaluateProbabilities(std::span<const double> probability);
  ImageSimilarity EvaluateLogOdds(std::span<const double> log_odds);

 private:
  int width_, height_;
  ImageSimilarityParams params_;
  std::vector<uint8_t> truth_;
  std::vector<int32_t> truth_dt_[2];
  std::vector<uint8_t> estimated_;
  std::vector<int32_t> estimated_dt_;
};

}  // namespace drnsim::mapping
