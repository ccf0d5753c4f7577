#pragma once
// Inter-annotator agreement over documents of one mesh and segmentation (spec/merge.md MRG-70 …
// MRG-73): pairwise OCE of their regions, per class the agreement on which surface carries it,
// and Fleiss' κ over the labelled supervertices — the figures dataset papers report.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "model/document.hpp"

namespace sm::ops {

struct PairAgreement {
  std::size_t a = 0, b = 0;  // annotator positions
  double oce = 0;            // of their region partitions, vertices counted (MRG-70)
};

struct ClassAgreement {
  std::string label;           // a label name some annotator used
  std::size_t annotators = 0;  // how many used it
  double agreement = 0;        // mean over pairs of |A∩B| / |A∪B| of the vertices labelled so (MRG-71)
};

struct AgreementReport {
  std::vector<PairAgreement> pairs;
  double mean_oce = 0;
  std::vector<ClassAgreement> classes;  // by name
  std::optional<double> fleiss_kappa;   // over supervertices any annotator labelled (MRG-72)
  double observed = 0, expected = 0;
  std::size_t items = 0;
};

Result<AgreementReport> agreement(std::span<const model::Document* const> annotators);

}  // namespace sm::ops
