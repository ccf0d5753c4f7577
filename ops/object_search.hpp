#pragma once
// Object search over a document (paper §7): the surface sampled once, each sample in the region
// of its vertex; a template of regions; proposals of region groups that match it, which an
// annotator accepts (each merged into one region, labelled like the template) or rejects.
// Guided merge grows one region the user picks. spec/search.md SRC-1 … SRC-30.

#include <Eigen/Geometry>

#include <functional>
#include <span>
#include <vector>

#include "algorithms/object_search.hpp"
#include "algorithms/surface_samples.hpp"
#include "ops/change_builder.hpp"

namespace sm::ops {

struct SamplingOptions {
  std::size_t count = 20'000;  // §7.1: at least this many
  // SRC-50: the scene is sampled densely enough for the template to get about this many
  // samples (up to 1,000,000 in all; 0: never more than `count`): §7.1's 20,000 give an object
  // 100–200 samples in the paper's rooms, but a stool of a real scan only 34.
  std::size_t template_points = 150;
  std::uint64_t seed = 1;
  std::string validate() const;
};

// The samples of a document's current hierarchy, reusable for many searches of one state.
struct RegionSamples {
  algo::SurfaceSamples samples;
  std::vector<Eigen::Vector3f> colors;       // of each sample's vertex (0 … 255), empty without mesh colours
  std::vector<std::uint32_t> part_of_point;  // index into `regions`
  std::vector<RegionId> regions;             // sorted: part index → region
  std::vector<std::uint32_t> points_of_part;
  std::vector<std::uint32_t> supervertex_of_point;  // the pieces of SRC-48
  std::size_t supervertex_count = 0;

  algo::SearchScene scene() const;
  std::optional<std::uint32_t> part_of(RegionId region) const;
};

// Needs a segmented document.
Result<RegionSamples> sample_regions(const model::Document& doc, const SamplingOptions& options = {});

// SRC-50: the samples for one template. `template_samples` says how many samples of a sampling
// fall in the template; when that is fewer than options.template_points the document is sampled
// again, densely enough.
Result<RegionSamples> sample_for_template(const model::Document& doc, const SamplingOptions& options,
                                          const std::function<std::size_t(const RegionSamples&)>& template_samples);
// The samples of `regions` (unknown ones count none).
std::size_t samples_in(const RegionSamples& samples, std::span<const RegionId> regions);

struct SearchRequest {
  std::vector<RegionId> template_regions;
  algo::ObjectSearchOptions options;
  std::string validate() const;
};

struct Proposal {
  std::vector<RegionId> regions;  // ascending
  // Supervertices of regions too large to take whole (a region joining the object to its
  // support, SRC-48), ascending; accepting extracts them from their regions.
  std::vector<model::SupervertexIndex> supervertices;
  double cost = 0, error = 0;     // C, E
  double overlap = 0, color_distance = 0;  // the verification's (SRC-47)
  double score = 0;                        // proposals are listed lowest first (SRC-46)
  Eigen::AlignedBox3f bounds;     // of its samples
  std::uint64_t vertices = 0;
};

struct SearchReport {
  std::vector<Proposal> proposals;  // lowest score first (SRC-46, SRC-27)
  std::size_t template_points = 0, windows = 0, windows_examined = 0, evaluations = 0;
  bool cancelled = false;
};

// Errors: an empty template, a region that does not exist, a template with too few samples to
// describe (fewer than three).
Result<SearchReport> search_objects(const model::Document& doc, const RegionSamples& samples,
                                    const SearchRequest& request, const algo::SearchControl& control = {});

// A search whose template is a set of the samples rather than regions (SRC-43): the object an
// annotator refined and labelled while the rest of the document is still the automatic
// segmentation. Those samples are the template's shape and belong to no region during the
// search (the regions they came from keep the rest). Errors: fewer than three template samples.
Result<SearchReport> search_with_samples(const model::Document& doc, const RegionSamples& samples,
                                         std::span<const std::uint32_t> template_samples,
                                         const algo::ObjectSearchOptions& options, const algo::SearchControl& control = {});

struct GuidedReport {
  Proposal proposal;  // holds the seed
  bool matched = false;
  std::size_t evaluations = 0;
};
Result<GuidedReport> guided_merge(const model::Document& doc, const RegionSamples& samples,
                                  const SearchRequest& request, RegionId seed);

// The label a found object takes: the template regions' first label (in the given order), none
// when none is labelled.
LabelId template_label(const model::Document& doc, std::span<const RegionId> template_regions);

// SRC-25: every proposal becomes one region (its supervertices extracted from their regions,
// then everything merged) labelled `label` (none: left as they are). Proposals must not share
// regions or supervertices.
Result<std::vector<RegionId>> accept_proposals(ChangeBuilder& b, std::span<const Proposal> proposals, LabelId label);

}  // namespace sm::ops
