// Trains the detector's model at build time and writes it as C++ (the detector stays pure: no
// model file to find at run time). Usage: train_detector OUT.cpp
//
// Everything comes from the project's own renderer, drawing fields of the development family
// (field::development_variety) only, each field with its looks strayed from the family's
// (evaluation::strayed): the forests learn from the candidates of frames of one set of seeds,
// labelled by the truth part they lie in (or none); the confidence is calibrated on the
// detections of frames of another set, scored as the tests score them (tests/detector). The
// held-out family is never drawn here. Seeds are fixed and cv::ml::RTrees seeds itself, so the
// same sources always give the same model.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <string>
#include <vector>

#include "sunfleet/detector/evaluation.hpp"
#include "sunfleet/detector/stages.hpp"

namespace {

using namespace sunfleet;
namespace evaluation = sunfleet::detector::evaluation;
using field::AnomalyClass;

/// Development seeds of the fields trained on, and of those calibrated on; the reports
/// (evaluation::report_families) use seeds apart from both.
constexpr std::uint64_t kTrainSeed = 1001, kCalibrationSeed = 2001;
constexpr int kTrainFields = 20, kCleanFields = 20, kCalibrationFields = 5;
constexpr int kTrees = 48;
/// The weight of a candidate that is nothing, against 1 for an anomaly's, in training.
constexpr double kNothingWeight = 3.0;

const std::vector<AnomalyClass> kVisibleLabels{AnomalyClass::other, AnomalyClass::soiling, AnomalyClass::crack, AnomalyClass::bird};
const std::vector<AnomalyClass> kThermalLabels{AnomalyClass::other, AnomalyClass::hot_spot};

struct Samples {
  std::vector<std::array<float, detector::kFeatures>> x;
  std::vector<int> y;
};

/// The label of a candidate: the class of the truth part (of a class `labels` has) whose
/// rectangle, grown as the scoring grows it, holds its centre and that overlaps its box the most
/// (sand around a dropping on it is sand: its box is the sand's, though its centre is under the
/// dropping); 0 (none) when there is none.
int label_of(const detector::Candidate& c, const std::vector<evaluation::Projected>& parts, const std::vector<AnomalyClass>& labels) {
  int label = 0;
  double best = -1.0;
  for (const auto& t : parts) {
    const auto at = std::find(labels.begin(), labels.end(), t.anomaly->anomaly_class);
    if (at == labels.end()) continue;
    const detector::Detection d{.anomaly_class = t.anomaly->anomaly_class, .box = c.box, .centre_px = c.centre, .area_px = c.area, .confidence = 1.0};
    if (!evaluation::names(d, t)) continue;
    const double overlap = static_cast<double>((c.box & t.box).area()) / static_cast<double>((c.box | t.box).area());
    if (overlap > best) {
      best = overlap;
      label = static_cast<int>(at - labels.begin());
    }
  }
  return label;
}

detector::Forest train(const Samples& s, const std::vector<AnomalyClass>& labels, const char* name) {
  const int n = static_cast<int>(s.x.size());
  cv::Mat samples(n, static_cast<int>(detector::kFeatures), CV_32F), responses(n, 1, CV_32S);
  std::vector<int> per_label(labels.size(), 0);
  for (int i = 0; i < n; ++i) {
    std::copy(s.x[static_cast<std::size_t>(i)].begin(), s.x[static_cast<std::size_t>(i)].end(), samples.ptr<float>(i));
    responses.at<int>(i) = s.y[static_cast<std::size_t>(i)];
    ++per_label[static_cast<std::size_t>(s.y[static_cast<std::size_t>(i)])];
  }
  const cv::Ptr<cv::ml::RTrees> trees = cv::ml::RTrees::create();
  trees->setMaxDepth(12);
  trees->setMinSampleCount(4);
  if (std::all_of(per_label.begin(), per_label.end(), [](int k) { return k > 0; })) {
    // Few candidates are nothing (a frame, a glint, ground at a corner): 4 % of the visible
    // ones. Weighed as they come, the forest names the doubtful ones anomalies.
    cv::Mat priors(1, static_cast<int>(labels.size()), CV_64F, cv::Scalar(1.0));
    priors.at<double>(0) = kNothingWeight;
    trees->setPriors(priors);
  }
  trees->setUseSurrogates(false);
  trees->setCalculateVarImportance(true);
  trees->setTermCriteria({cv::TermCriteria::MAX_ITER, kTrees, 0.0});
  trees->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses));

  std::printf("train_detector: %s forest: %d candidates (", name, n);
  for (std::size_t k = 0; k < labels.size(); ++k) {
    std::printf("%s%s %d", k ? ", " : "", labels[k] == AnomalyClass::other ? "none" : std::string(field::to_string(labels[k])).c_str(), per_label[k]);
  }
  std::printf("), %zu nodes; importance:", trees->getNodes().size());
  const cv::Mat importance = trees->getVarImportance();
  for (int k = 0; k < importance.rows * importance.cols; ++k) std::printf(" %.3f", importance.at<float>(k));
  std::printf("\n");

  detector::Forest forest;
  forest.labels = labels;
  forest.roots = trees->getRoots();
  const auto& splits = trees->getSplits();
  for (const cv::ml::DTrees::Node& node : trees->getNodes()) {
    detector::Forest::Node out;
    if (node.split >= 0) {
      const cv::ml::DTrees::Split& split = splits[static_cast<std::size_t>(node.split)];
      out.feature = split.varIdx;
      out.threshold = split.c;
      out.left = split.inversed ? node.right : node.left;
      out.right = split.inversed ? node.left : node.right;
    } else {
      out.label = static_cast<int>(std::lround(node.value));
    }
    forest.nodes.push_back(out);
  }
  return forest;
}

/// An increasing step function through (share, right) by pool-adjacent-violators; each step's
/// probability is (right + 1) / (count + 2), so that a few right answers never make a certainty.
detector::Calibration calibrate(std::vector<std::pair<double, bool>> seen) {
  std::sort(seen.begin(), seen.end());
  struct Block {
    double upper;
    double right, count;
  };
  std::vector<Block> blocks;
  for (const auto& [share, right] : seen) {
    if (!blocks.empty() && blocks.back().upper == share) {
      blocks.back().right += right;
      blocks.back().count += 1.0;
    } else {
      blocks.push_back({share, right ? 1.0 : 0.0, 1.0});
    }
    while (blocks.size() > 1) {
      const Block& b = blocks.back();
      Block& a = blocks[blocks.size() - 2];
      if (a.right / a.count < b.right / b.count) break;
      a = {b.upper, a.right + b.right, a.count + b.count};
      blocks.pop_back();
    }
  }
  detector::Calibration c;
  for (const Block& b : blocks) {
    c.upper.push_back(static_cast<float>(b.upper));
    c.probability.push_back(static_cast<float>((b.right + 1.0) / (b.count + 2.0)));
  }
  return c;
}

std::string enumerator(AnomalyClass c) {
  switch (c) {
    case AnomalyClass::soiling: return "soiling";
    case AnomalyClass::crack: return "crack";
    case AnomalyClass::bird: return "bird";
    case AnomalyClass::hot_spot: return "hot_spot";
    case AnomalyClass::other: break;
  }
  return "other";
}

void write_forest(std::ostream& out, const char* name, const detector::Forest& f) {
  out << "const Forest::Node " << name << "_nodes[] = {\n";
  char buffer[96];
  for (const auto& n : f.nodes) {
    std::snprintf(buffer, sizeof buffer, "{%d,%aF,%d,%d,%d},\n", n.feature, static_cast<double>(n.threshold), n.left, n.right, n.label);
    out << buffer;
  }
  out << "};\nconst int " << name << "_roots[] = {";
  for (std::size_t k = 0; k < f.roots.size(); ++k) out << (k ? "," : "") << f.roots[k];
  out << "};\n\nForest " << name << "() {\n  Forest f;\n  f.labels = {";
  for (std::size_t k = 0; k < f.labels.size(); ++k) out << (k ? ", " : "") << "field::AnomalyClass::" << enumerator(f.labels[k]);
  out << "};\n  f.roots.assign(std::begin(" << name << "_roots), std::end(" << name << "_roots));\n"
      << "  f.nodes.assign(std::begin(" << name << "_nodes), std::end(" << name << "_nodes));\n  return f;\n}\n\n";
}

void write(const std::string& path, const detector::Model& m) {
  std::ofstream out(path);
  out << "// Generated at build time by station/detector/train/train_detector.cpp: do not edit.\n"
         "#include <iterator>\n\n#include \"sunfleet/detector/stages.hpp\"\n\nnamespace sunfleet::detector {\n\nnamespace {\n\n";
  write_forest(out, "visible", m.visible);
  write_forest(out, "thermal", m.thermal);
  out << "}  // namespace\n\nconst Model& trained_model() {\n  static const Model m{visible(), thermal(), {\n";
  char buffer[64];
  for (const auto& [c, cal] : m.calibration) {
    out << "    {field::AnomalyClass::" << enumerator(c) << ", {{";
    for (std::size_t k = 0; k < cal.upper.size(); ++k) {
      std::snprintf(buffer, sizeof buffer, "%s%aF", k ? "," : "", static_cast<double>(cal.upper[k]));
      out << buffer;
    }
    out << "}, {";
    for (std::size_t k = 0; k < cal.probability.size(); ++k) {
      std::snprintf(buffer, sizeof buffer, "%s%aF", k ? "," : "", static_cast<double>(cal.probability[k]));
      out << buffer;
    }
    out << "}}},\n";
  }
  out << "  }};\n  return m;\n}\n\n}  // namespace sunfleet::detector\n";
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the model");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: train_detector OUT.cpp\n";
    return 2;
  }
  cv::setNumThreads(1);
  try {
    const detector::DetectorConfig config;
    Samples visible, thermal;
    const auto learn = [&](const evaluation::Sample& s) {
      const auto parts = evaluation::project_truth(s.generated.field, s.generated.truth, s.intrinsics, s.shot.pose);
      for (const detector::Candidate& c : detector::candidates(s.image, config)) {
        const bool hot = c.kind == detector::Kind::hot;
        Samples& to = hot ? thermal : visible;
        to.x.push_back(c.features);
        to.y.push_back(label_of(c, parts, hot ? kThermalLabels : kVisibleLabels));
      }
    };
    const evaluation::Looks looks{field::development_variety(), true};
    evaluation::for_each_frame(looks, kTrainSeed, kTrainFields, {0.02, 0.025, 0.03}, 40, learn);
    // Frames centred on anomalies show few clean panel corners and edges; the same views of
    // clean fields teach the forest what those look like.
    evaluation::for_each_frame(looks, kTrainSeed, kCleanFields, {0.02, 0.025, 0.03}, 40, learn, evaluation::Drawn::nothing);
    detector::Model model{train(visible, kVisibleLabels, "visible"), train(thermal, kThermalLabels, "thermal"), {}};

    detector::DetectorConfig all = config;
    all.min_confidence = 0.0;
    const evaluation::Evaluation e = evaluation::evaluate([&](const detector::Image& image) { return detector::detect_with(image, all, model); },
                                              field::development_variety(), kCalibrationSeed, kCalibrationFields, {0.02, 0.03});
    for (const auto& [c, seen] : e.confidences_by_class) {
      model.calibration[c] = calibrate(seen);
      const evaluation::Tally& t = e.all.at(c);
      std::printf("train_detector: calibration %s: %zu detections in %zu steps; before it P %.3f R %.3f\n",
                  std::string(field::to_string(c)).c_str(), seen.size(), model.calibration[c].upper.size(), t.precision(), t.recall());
    }
    write(argv[1], model);
  } catch (const std::exception& e) {
    std::cerr << "train_detector: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
