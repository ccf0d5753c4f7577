#pragma once
// The native document file (.smk, spec/format.md): mesh, segmentations, current state and
// history, each a Cap'n Proto message compressed with zstd. Opening needs no replay: the
// current state is stored, and its content hash is checked against the one recorded.

#include <filesystem>
#include <span>
#include <vector>

#include "format/container.hpp"
#include "ops/history.hpp"

namespace sm::format {

struct SaveOptions {
  int compression_level = 3;
  int threads = 2;
};

// The file image of a history (its base, changes and current state).
Result<std::vector<std::byte>> encode_document(const ops::History& history, const SaveOptions& options = {});
// Parses a file image; any damage is an Error naming the section and offset (FMT-4).
Result<ops::History> decode_document(std::span<const std::byte> file);

// Atomic save (FMT-20) and open, by path. Journals are the caller's (format/journal.hpp).
Status save_document(const std::filesystem::path& path, const ops::History& history, const SaveOptions& options = {});
Result<ops::History> load_document(const std::filesystem::path& path);

}  // namespace sm::format
