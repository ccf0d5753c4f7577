# model: the document as values. Links Eigen and std only (xxHash for the content hash).
add_library(sm_model STATIC
  content_hasher.cpp
  document.cpp
  document_editor.cpp
  error.cpp
  huge_allocator.cpp
  ids.cpp
  mask.cpp
  mesh.cpp
  segmentation.cpp
)
target_include_directories(sm_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm_model PUBLIC Eigen3::Eigen PRIVATE PkgConfig::XXHASH)
sm_target_warnings(sm_model)
