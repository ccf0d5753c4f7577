#pragma once
// A document's frame images and ground-truth masks as files (spec/frames2d.md FR2D-5, FR2D-31):
// what ops' projection and 2D evaluation read through their source callbacks.

#include <filesystem>

#include "model/document.hpp"
#include "ops/evaluate.hpp"
#include "ops/evaluate_2d.hpp"
#include "ops/project_masks.hpp"

namespace sm::format {

// Reads frame images by their paths relative to `folder` (the document's folder); the error
// names the frame's file. `doc` must outlive the source.
ops::FrameImageSource frame_image_source(const std::filesystem::path& folder, const model::Document& doc);

// Ground-truth instance masks in `dir`, per frame position i, the first that exists of
// instance/NNNNNN.png, instance/<i>.png, NNNNNN.png, <i>.png (scenemark generate's and
// ScanNet's layouts); 8- or 16-bit, value 0 = void, k > 0 = object k. Under the void rule
// (SEG-35), when the instance image is instance/X.png and label/X.png exists, a pixel of class 0
// there (unannotated) is void too; Unlabelled::object ignores label/.
ops::TruthSource truth_mask_source(const std::filesystem::path& dir, ops::Unlabelled unlabelled = ops::Unlabelled::void_);

}  // namespace sm::format
