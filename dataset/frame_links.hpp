#pragma once
// A task's document keeps its frames' image paths relative to the scene's input folder, where the
// import found them, but it is saved in the task's folder (WORK/scenes/<scene>/). So that the
// document finds its images wherever it is opened from (the app's 2D panel, `project --align`),
// what those paths begin with (color/, depth/, or an image in the input folder's top) is linked
// into the task's folder: symbolic links to the input, no image copied (spec/dataset.md DS-23).

#include <filesystem>

#include "model/document.hpp"
#include "model/error.hpp"

namespace sm::dataset {

// Links into `folder` the first component of every relative frame image path of `doc` that
// exists in `source` and not yet in `folder`. Absolute paths and paths that leave the input
// folder ("../") are left as they are.
Status link_frame_images(const model::Document& doc, const std::filesystem::path& source, const std::filesystem::path& folder);

}  // namespace sm::dataset
