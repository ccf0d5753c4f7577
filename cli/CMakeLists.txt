# cli: the scenemark command — parse, call ops and format, show.
add_executable(scenemark
  cli_support.cpp
  interop_support.cpp
  main.cpp
  stroke_options.cpp
  terminal_text.cpp
  verb_apply.cpp
  verb_dataset.cpp
  verb_diff.cpp
  verb_export.cpp
  verb_frames.cpp
  verb_frames2d.cpp
  verb_generate.cpp
  verb_history.cpp
  verb_import.cpp
  verb_info.cpp
  verb_labels.cpp
  verb_merge.cpp
  verb_vote.cpp
  verb_reconstruct.cpp
  verb_refine.cpp
  verb_render.cpp
  verb_scannet.cpp
  verb_scenenn.cpp
  verb_search.cpp
  verb_segment.cpp
  verb_verify.cpp
)
target_link_libraries(scenemark PRIVATE sm_ops sm_format CLI11::CLI11)
target_link_libraries(scenemark PRIVATE sm_dataset)  # the dataset verbs (spec/dataset.md)
sm_target_warnings(scenemark)
