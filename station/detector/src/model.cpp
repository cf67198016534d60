// The second stage: the trained model names each candidate, and pieces of one anomaly are joined.

#include <algorithm>
#include <utility>

#include "sunfleet/detector/stages.hpp"

namespace sunfleet::detector {

std::vector<double> Forest::votes(const std::array<float, kFeatures>& x) const {
  std::vector<double> out(labels.size(), 0.0);
  for (const int root : roots) {
    const Node* node = &nodes[static_cast<std::size_t>(root)];
    while (node->feature >= 0) {
      node = &nodes[static_cast<std::size_t>(x[static_cast<std::size_t>(node->feature)] <= node->threshold ? node->left : node->right)];
    }
    out[static_cast<std::size_t>(node->label)] += 1.0;
  }
  if (!roots.empty()) {
    for (double& v : out) v /= static_cast<double>(roots.size());
  }
  return out;
}

double Calibration::operator()(double share) const {
  if (upper.empty()) return share;
  const auto step = std::lower_bound(upper.begin(), upper.end(), static_cast<float>(share));
  return probability[static_cast<std::size_t>(step == upper.end() ? upper.size() - 1 : step - upper.begin())];
}

namespace {

/// A detection and the kind of candidate it was.
struct Named {
  Detection detection;
  Kind kind;
};

/// Joins detections of one visible class whose boxes come within `gap` px: pieces of one anomaly
/// (droppings with their splashes, a crack broken by blur). The joined one is as sure as its
/// surest piece. But a nest (a warm candidate) and a dropping (a white one) beside it are two
/// findings, though both are birds'. Hot spots are not joined: a hot region is whole already, and
/// the boxes of two hot substrings on neighbouring panels, seen askew, overlap.
std::vector<Detection> merge(std::vector<Named> in, int gap) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < in.size() && !merged; ++i) {
      const cv::Rect& box = in[i].detection.box;
      const cv::Rect grown(box.x - gap, box.y - gap, box.width + 2 * gap, box.height + 2 * gap);
      for (std::size_t j = i + 1; j < in.size(); ++j) {
        Detection& a = in[i].detection;
        const Detection& b = in[j].detection;
        const bool nest_and_dropping = a.anomaly_class == field::AnomalyClass::bird && in[j].kind != in[i].kind;
        if (b.anomaly_class != a.anomaly_class || nest_and_dropping || a.anomaly_class == field::AnomalyClass::hot_spot ||
            (grown & b.box).empty()) {
          continue;
        }
        const double area = a.area_px + b.area_px;
        a.centre_px = (a.centre_px * a.area_px + b.centre_px * b.area_px) / area;
        a.area_px = area;
        a.box |= b.box;
        a.confidence = std::max(a.confidence, b.confidence);
        in.erase(in.begin() + static_cast<std::ptrdiff_t>(j));
        merged = true;
        break;
      }
    }
  }
  std::vector<Detection> out;
  for (Named& n : in) out.push_back(std::move(n.detection));
  return out;
}

}  // namespace

std::vector<Detection> detect_with(const Image& image, const DetectorConfig& config, const Model& model) {
  std::vector<Named> named;
  for (const Candidate& c : candidates(image, config)) {
    const Forest& forest = c.kind == Kind::hot ? model.thermal : model.visible;
    const std::vector<double> votes = forest.votes(c.features);
    const auto best = static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    if (best >= forest.labels.size() || forest.labels[best] == field::AnomalyClass::other) continue;
    // A hot region's peak level is its hottest pixel above its panel's reference (candidates()), in °C.
    const double delta_t_c = c.kind == Kind::hot ? static_cast<double>(c.features[f_level_peak]) : 0.0;
    named.push_back({{.anomaly_class = forest.labels[best],
                      .box = c.box,
                      .centre_px = c.centre,
                      .area_px = c.area,
                      .confidence = votes[best],
                      .delta_t_c = delta_t_c},
                     c.kind});
  }
  std::vector<Detection> out = merge(std::move(named), config.merge_gap_px);
  for (Detection& d : out) {
    const auto k = model.calibration.find(d.anomaly_class);
    if (k != model.calibration.end()) d.confidence = k->second(d.confidence);
  }
  std::erase_if(out, [&](const Detection& d) { return d.confidence < config.min_confidence; });
  std::sort(out.begin(), out.end(), [](const Detection& x, const Detection& y) { return x.confidence > y.confidence; });
  return out;
}

}  // namespace sunfleet::detector
