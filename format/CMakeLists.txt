# format: files — the native .smk document, its journal, interchange formats, the text op log.
# The only library that sees generated Cap'n Proto types, JSON, PLY or image codecs.
set(CAPNPC_SRC_PREFIX ${PROJECT_SOURCE_DIR}/spec)
set(CAPNPC_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${CAPNPC_OUTPUT_DIR})
capnp_generate_cpp(SM_CAPNP_SOURCES SM_CAPNP_HEADERS ${PROJECT_SOURCE_DIR}/spec/scenemark.capnp)

add_library(sm_format STATIC
  atomic_file.cpp
  ${SM_CAPNP_SOURCES}
  # -- native document file and journal --
  # -- mesh interchange (PLY, OBJ) --
  # -- text op log (JSON lines) --
)
target_link_libraries(sm_format
  PUBLIC sm_model sm_ops
  PRIVATE CapnProto::capnp PkgConfig::ZSTD PkgConfig::XXHASH OpenMeshCore nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(sm_format PRIVATE ${CAPNPC_OUTPUT_DIR})
sm_target_warnings(sm_format)
