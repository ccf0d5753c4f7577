#include "ops/agreement.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "algorithms/fleiss_kappa.hpp"
#include "algorithms/oce.hpp"

namespace sm::ops {

Result<AgreementReport> agreement(std::span<const model::Document* const> docs) {
  if (docs.size() < 2) return Error(ErrorCode::invalid_argument, "agreement needs two or more annotators' documents");
  const auto seg = [](const model::Document& d) { return d.is_segmented() ? d.segmentation()->content_hash() : 0; };
  for (const auto* d : docs) {
    if (d->mesh().content_hash() != docs[0]->mesh().content_hash())
      return Error(ErrorCode::invalid_argument, "the documents are not over the same mesh");
    if (!d->is_segmented() || seg(*d) != seg(*docs[0]))
      return Error(ErrorCode::invalid_argument, "the documents are not over one segmentation: agreement compares "
                                                "annotations of the same supervertices",
                   "MRG-70");
  }
  const std::size_t n = docs[0]->supervertex_count();
  // Each supervertex weighs its vertices, so supervertex-level sums are vertex counts.
  std::vector<double> weight(n, 0.0);
  const auto& segmentation = *docs[0]->segmentation();
  for (std::size_t v = 0; v < docs[0]->mesh().vertex_count(); ++v)
    weight[segmentation.supervertex_of(static_cast<model::VertexIndex>(v))] += 1.0;
  // Per annotator: a dense region index and a label name index per supervertex (−1 unlabelled).
  std::map<std::string, int> class_index;
  std::vector<std::string> class_names;
  std::vector<std::vector<std::int32_t>> regions(docs.size(), std::vector<std::int32_t>(n)),
      classes(docs.size(), std::vector<std::int32_t>(n, -1));
  for (std::size_t k = 0; k < docs.size(); ++k) {
    std::map<model::RegionId, std::int32_t> dense;
    for (std::size_t s = 0; s < n; ++s) {
      const model::RegionId r = docs[k]->region_of_supervertex()[s];
      regions[k][s] = dense.emplace(r, static_cast<std::int32_t>(dense.size())).first->second;
      const auto* e = docs[k]->region(r);
      const model::Label* l = e ? docs[k]->label(e->annotation.label) : nullptr;
      if (!l) continue;
      auto [it, fresh] = class_index.emplace(l->name, static_cast<int>(class_names.size()));
      if (fresh) class_names.push_back(l->name);
      classes[k][s] = it->second;
    }
  }
  AgreementReport out;
  for (std::size_t a = 0; a < docs.size(); ++a)
    for (std::size_t b = a + 1; b < docs.size(); ++b) {
      const auto r = algo::oce(regions[a], regions[b], weight);
      out.pairs.push_back({a, b, r.oce});
      out.mean_oce += r.oce;
    }
  out.mean_oce /= static_cast<double>(out.pairs.size());
  // MRG-71: per class, mean pairwise intersection over union among the annotators that used it.
  for (const auto& [name, c] : class_index) {
    std::vector<std::size_t> users;
    for (std::size_t k = 0; k < docs.size(); ++k)
      if (std::find(classes[k].begin(), classes[k].end(), c) != classes[k].end()) users.push_back(k);
    double sum = 0;
    std::size_t pairs = 0;
    for (std::size_t a = 0; a < docs.size(); ++a)
      for (std::size_t b = a + 1; b < docs.size(); ++b) {
        double both = 0, either = 0;
        for (std::size_t s = 0; s < n; ++s) {
          const bool x = classes[a][s] == c, y = classes[b][s] == c;
          both += (x && y) ? weight[s] : 0.0;
          either += (x || y) ? weight[s] : 0.0;
        }
        if (either == 0) continue;  // neither used it: no evidence either way
        sum += both / either;
        ++pairs;
      }
    out.classes.push_back({name, users.size(), pairs ? sum / static_cast<double>(pairs) : 1.0});
  }
  // MRG-72: items are the supervertices some annotator labelled; "unlabelled" is a category.
  const std::size_t categories = class_names.size() + 1;
  std::vector<std::size_t> counts;
  for (std::size_t s = 0; s < n; ++s) {
    bool labelled = false;
    for (std::size_t k = 0; k < docs.size(); ++k) labelled = labelled || classes[k][s] >= 0;
    if (!labelled) continue;
    const std::size_t row = counts.size();
    counts.resize(row + categories, 0);
    for (std::size_t k = 0; k < docs.size(); ++k) ++counts[row + static_cast<std::size_t>(classes[k][s] + 1)];
  }
  const auto kappa = algo::fleiss_kappa(counts, categories);
  out.fleiss_kappa = kappa.kappa;
  out.observed = kappa.observed;
  out.expected = kappa.expected;
  out.items = kappa.items;
  return out;
}

}  // namespace sm::ops
