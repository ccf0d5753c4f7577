#pragma once
// The native document file (.smk, spec/format.md): mesh, segmentations, current state and
// history, each a Cap'n Proto message compressed with zstd. Opening needs no replay: the
// current state is stored, and its content hash is checked against the one recorded.

#include <filesystem>
#include <span>
#include <vector>

#include "format/container.hpp"
#include "format/stored_sections.hpp"
#include "ops/history.hpp"

namespace sm::format {

struct SaveOptions {
  int compression_level = 3;
  int threads = 2;
};

struct ReadOptions {
  // Leave the mesh undecoded until its arrays are used (FMT-81): for edits that need no geometry.
  bool defer_mesh = false;
};

// A document as reading a file gives it: the history and what its sections were stored as.
struct StoredDocument {
  ops::History history;
  StoredSections stored;
};

// The file image of a history (its base, changes and current state). Sections `stored` holds
// for this very mesh and these segmentations are written as stored (FMT-22, FMT-23).
Result<std::vector<std::byte>> encode_document(const ops::History& history, const SaveOptions& options = {},
                                               const StoredSections* stored = nullptr);
// Parses a file image; any damage is an Error naming the section and offset (FMT-4).
Result<ops::History> decode_document(std::span<const std::byte> file);
// The same over an image it keeps: the result's stored sections point into it (FMT-80).
Result<StoredDocument> decode_document(std::shared_ptr<const FileImage> image, const ReadOptions& options = {});

// Atomic save (FMT-20) and open, by path. Journals are the caller's (format/journal.hpp).
Status save_document(const std::filesystem::path& path, const ops::History& history, const SaveOptions& options = {},
                     const StoredSections* stored = nullptr);
Result<ops::History> load_document(const std::filesystem::path& path);
// Reads the file into huge-page memory and decodes it, keeping the image (FMT-80).
Result<StoredDocument> read_document(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace sm::format
