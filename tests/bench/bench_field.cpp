// Field lookups on a 100 MW-class field (5000 rows × 50 panels = 250 000 panels): the grid
// index against the scan of every row it replaces, measured in the same run.

#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/index.hpp"

namespace {

using namespace sunfleet::field;

const Field& big_field() {
  static const Field field = generate(5000, 50, 0, 1).field;
  return field;
}

std::vector<Eigen::Vector2d> query_points(const Field& field, std::size_t n) {
  Eigen::AlignedBox2d extent;
  for (const Row& row : field.rows) {
    for (const auto& p : row_footprint(row)) extent.extend(p);
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(extent.min().x(), extent.max().x());
  std::uniform_real_distribution<double> uy(extent.min().y(), extent.max().y());
  std::vector<Eigen::Vector2d> points(n);
  for (auto& p : points) p = {ux(rng), uy(rng)};
  return points;
}

/// The baseline: the same row arithmetic as the index, tried on every row.
std::optional<PanelId> scan_rows(const Field& field, const Eigen::Vector2d& xy) {
  for (std::size_t i = 0; i < field.rows.size(); ++i) {
    const Row& row = field.rows[i];
    const Eigen::Vector2d axis = row_axis(row).head<2>();
    const Eigen::Vector2d d = xy - row.origin;
    const double s = d.dot(axis);
    const double v = (axis.x() * d.y() - axis.y() * d.x()) / std::cos(row.tilt);
    if (s < 0.0 || v < 0.0 || v > row.panel_length || s > row_length(row)) continue;
    const int k = std::min(static_cast<int>(s / panel_pitch(row)), row.panels - 1);
    if (s - k * panel_pitch(row) <= row.panel_width) return PanelId{static_cast<int>(i) + 1, k + 1};
  }
  return std::nullopt;
}

void BM_IndexBuild(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(FieldIndex(big_field()));
}
BENCHMARK(BM_IndexBuild)->Unit(benchmark::kMillisecond);

void BM_PointLookupIndex(benchmark::State& state) {
  const FieldIndex index(big_field());
  const auto points = query_points(big_field(), 4096);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(index.at(points[i++ % points.size()]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PointLookupIndex);

void BM_PointLookupScanBaseline(benchmark::State& state) {
  const auto points = query_points(big_field(), 4096);
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(scan_rows(big_field(), points[i++ % points.size()]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PointLookupScanBaseline)->Unit(benchmark::kMicrosecond);

void BM_RayCastIndex(benchmark::State& state) {
  const FieldIndex index(big_field());
  const auto points = query_points(big_field(), 4096);
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector2d& p = points[i++ % points.size()];
    benchmark::DoNotOptimize(index.cast({p.x(), p.y(), 30.0}, {0.05, -0.03, -1.0}));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RayCastIndex);

void BM_Validate(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(validate(big_field()));
}
BENCHMARK(BM_Validate)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
