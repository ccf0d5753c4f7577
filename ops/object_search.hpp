#pragma once
// Object search over a document (paper §7): the surface sampled once, each sample in the region
// of its vertex; a template of regions; proposals of region groups that match it, which an
// annotator accepts (each merged into one region, labelled like the template) or rejects.
// Guided merge grows one region the user picks. spec/search.md SRC-1 … SRC-30.

#include <Eigen/Geometry>

#include <span>
#include <vector>

#include "algorithms/object_search.hpp"
#include "algorithms/surface_samples.hpp"
#include "ops/change_builder.hpp"

namespace sm::ops {

struct SamplingOptions {
  std::size_t count = 20'000;  // §7.1
  std::uint64_t seed = 1;
  std::string validate() const;
};

// The samples of a document's current hierarchy, reusable for many searches of one state.
struct RegionSamples {
  algo::SurfaceSamples samples;
  std::vector<std::uint32_t> part_of_point;  // index into `regions`
  std::vector<RegionId> regions;             // sorted: part index → region
  std::vector<std::uint32_t> points_of_part;

  algo::SearchScene scene() const;
  std::optional<std::uint32_t> part_of(RegionId region) const;
};

// Needs a segmented document.
Result<RegionSamples> sample_regions(const model::Document& doc, const SamplingOptions& options = {});

struct SearchRequest {
  std::vector<RegionId> template_regions;
  algo::ObjectSearchOptions options;
  std::string validate() const;
};

struct Proposal {
  std::vector<RegionId> regions;  // ascending
  double cost = 0, error = 0;     // C, E
  Eigen::AlignedBox3f bounds;     // of its samples
  std::uint64_t vertices = 0;
};

struct SearchReport {
  std::vector<Proposal> proposals;  // by C, lowest first (SRC-27)
  std::size_t template_points = 0, windows = 0, windows_examined = 0, evaluations = 0;
  bool cancelled = false;
};

// Errors: an empty template, a region that does not exist, a template with too few samples to
// describe (fewer than three).
Result<SearchReport> search_objects(const model::Document& doc, const RegionSamples& samples,
                                    const SearchRequest& request, const algo::SearchControl& control = {});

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

// SRC-25: every proposal becomes one region (merged when it has several) labelled `label`
// (none: left as they are). Proposals must not share regions.
Result<std::vector<RegionId>> accept_proposals(ChangeBuilder& b, std::span<const Proposal> proposals, LabelId label);

}  // namespace sm::ops
