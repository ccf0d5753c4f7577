# ops: the only way a document changes — ops, changes, history, and the commands that turn an
# algorithm's result into a change.
add_library(sm_ops STATIC
  apply.cpp
  author.cpp
  blame.cpp
  change.cpp
  carry_labels.cpp
  change_builder.cpp
  command_requests.cpp
  generate.cpp
  diff.cpp
  effort.cpp
  evaluate.cpp
  history.cpp
  label_set.cpp
  merge.cpp
  merge_history.cpp
  merge_review.cpp
  vote.cpp
  agreement.cpp
  object_search.cpp
  search_evaluation.cpp
  inverse.cpp
  op.cpp
  refine.cpp
  refine_commands.cpp
  region_palette.cpp
  stroke_command.cpp
  reconstruct.cpp
  correspondences.cpp
  region_table.cpp
  render.cpp
  scannet_categories.cpp
  scannet_label_map.cpp
  segment.cpp
  stroke.cpp
  summary.cpp
  transition.cpp
  uuid_generator.cpp
  validate.cpp
  vertex_colors.cpp
  # -- 2D segmentation of the frames (spec/frames2d.md) --
  project_masks.cpp
  mask_edit.cpp
  evaluate_2d.cpp
  evaluate_alignment.cpp
  mask_overlay.cpp
)
target_link_libraries(sm_ops PUBLIC sm_model sm_algorithms PRIVATE PkgConfig::XXHASH)
sm_target_warnings(sm_ops)
