#include "model/segmentation.hpp"


#include <algorithm>
#include <string>

#include "model/content_hasher.hpp"

namespace sm::model {

Result<std::shared_ptr<const Segmentation>> Segmentation::create(HugeVector<SupervertexIndex> sv_of_vertex) {
  const std::size_t nv = sv_of_vertex.size();
  SupervertexIndex max_sv = 0;
  for (SupervertexIndex s : sv_of_vertex) max_sv = std::max(max_sv, s);
  if (nv > 0 && max_sv >= nv)
    return Error(ErrorCode::out_of_range, "supervertex index " + std::to_string(max_sv) + " exceeds the vertex count " +
                                              std::to_string(nv));
  const std::size_t ns = nv == 0 ? 0 : std::size_t{max_sv} + 1;

  // Counting sort: offsets from the histogram, then vertices in ascending order per supervertex.
  HugeVector<std::uint32_t> offsets(ns + 1, 0);
  for (SupervertexIndex s : sv_of_vertex) ++offsets[s + 1];
  for (std::size_t s = 0; s < ns; ++s) {
    if (offsets[s + 1] == 0)
      return Error(ErrorCode::invalid_argument, "supervertex " + std::to_string(s) + " has no vertex (indices must be dense)");
    offsets[s + 1] += offsets[s];
  }
  HugeVector<VertexIndex> vertices(nv);
  {
    HugeVector<std::uint32_t> cursor(offsets.begin(), offsets.end() - (ns ? 1 : 0));
    for (std::size_t v = 0; v < nv; ++v) vertices[cursor[sv_of_vertex[v]]++] = static_cast<VertexIndex>(v);
  }
  ContentHasher h;
  h.array(sv_of_vertex);
  const std::uint64_t hash = h.digest();
  return std::shared_ptr<const Segmentation>(
      std::make_shared<Segmentation>(std::move(sv_of_vertex), std::move(offsets), std::move(vertices), hash));
}

std::size_t Segmentation::memory_bytes() const {
  return (supervertex_of_vertex_.size() + offsets_.size() + vertices_.size()) * sizeof(std::uint32_t);
}

}  // namespace sm::model
