# ops: the only way a document changes — ops, changes, history, and the commands that turn an
# algorithm's result into a change.
add_library(sm_ops STATIC
  apply.cpp
  change.cpp
  change_builder.cpp
  generate.cpp
  evaluate.cpp
  history.cpp
  inverse.cpp
  op.cpp
  render.cpp
  scannet_categories.cpp
  segment.cpp
  summary.cpp
  uuid_generator.cpp
  validate.cpp
  vertex_colors.cpp
)
target_link_libraries(sm_ops PUBLIC sm_model sm_algorithms)
sm_target_warnings(sm_ops)
