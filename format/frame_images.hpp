#pragma once
// A document's frame images and ground-truth masks as files (spec/frames2d.md FR2D-5, FR2D-31):
// what ops' projection and 2D evaluation read through their source callbacks.

#include <filesystem>

#include "model/document.hpp"
#include "ops/evaluate_2d.hpp"
#include "ops/project_masks.hpp"

namespace sm::format {

// The file a frame's image path names under `root` (the document's folder, or the image root the
// user gave): an error naming the path when it is absolute or leads out of `root` (IO-56), which
// a document written by an older version or by hand may hold. Symbolic links inside `root` are
// followed as they are (a dataset task links its input's color/ and depth/ in, DS-23).
Result<std::filesystem::path> frame_image_file(const std::filesystem::path& root, const std::string& image);

// Reads frame images by their paths relative to `root` (frame_image_file); the error names the
// frame's file. `doc` must outlive the source.
ops::FrameImageSource frame_image_source(const std::filesystem::path& root, const model::Document& doc);

// Ground-truth instance masks in `dir`, per frame position i, the first that exists of
// instance/NNNNNN.png, instance/<i>.png, NNNNNN.png, <i>.png (scenemark generate's and
// ScanNet's layouts); 8- or 16-bit, value 0 = void, k > 0 = object k.
ops::TruthSource truth_mask_source(const std::filesystem::path& dir);

}  // namespace sm::format
