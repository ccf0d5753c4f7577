#pragma once
// A document's frame images and ground-truth masks as files (spec/frames2d.md FR2D-5, FR2D-31):
// what ops' projection and 2D evaluation read through their source callbacks.

#include <filesystem>
#include <optional>
#include <string>

#include "model/document.hpp"
#include "ops/evaluate.hpp"
#include "ops/evaluate_2d.hpp"
#include "ops/project_masks.hpp"

namespace sm::format {

// The metadata key a relink records (FR2D-51): the folder frame image paths are relative to,
// itself relative to the document's folder (or absolute). Absent: the document's folder.
inline constexpr const char* kImageRootKey = "image_root";

// Where `doc`'s frame image paths start, for a document in `document_folder` (FR2D-51).
std::filesystem::path frame_image_folder(const std::filesystem::path& document_folder, const model::Document& doc);

// FR2D-51 `frames relink`: the image root to record so that `doc`'s frames find their images in
// `images` again (a document copied or moved away from its scan): `images` relative to
// `document_folder`, or nullopt when that is the document's own folder. Every frame's colour and
// depth image must be a file under `images`; the first that is not is an error naming the frame
// and the path, and nothing is to be recorded.
Result<std::optional<std::string>> relinked_image_root(const std::filesystem::path& document_folder,
                                                       const std::filesystem::path& images, const model::Document& doc);

// The file a frame's image path names under `root` (the document's folder, or the image root the
// user gave): an error naming the path when it is absolute or leads out of `root` (IO-56), which
// a document written by an older version or by hand may hold. Symbolic links inside `root` are
// followed as they are (a dataset task links its input's color/ and depth/ in, DS-23).
Result<std::filesystem::path> frame_image_file(const std::filesystem::path& root, const std::string& image);

// Reads frame images by their paths relative to the frame image folder of a document in `folder`
// (`folder` itself, which may be an --image-root the user gave, or the root a relink recorded
// under it), each through frame_image_file; the error names the frame's file. `doc` must outlive
// the source.
ops::FrameImageSource frame_image_source(const std::filesystem::path& folder, const model::Document& doc);

// Ground-truth instance masks in `dir`, per frame position i, the first that exists of
// instance/NNNNNN.png, instance/<i>.png, NNNNNN.png, <i>.png (scenemark generate's and
// ScanNet's layouts); 8- or 16-bit, value 0 = void, k > 0 = object k. Under the void rule
// (SEG-35), when the instance image is instance/X.png and label/X.png exists, a pixel of class 0
// there (unannotated) is void too; Unlabelled::object ignores label/.
ops::TruthSource truth_mask_source(const std::filesystem::path& dir, ops::Unlabelled unlabelled = ops::Unlabelled::void_);

}  // namespace sm::format
