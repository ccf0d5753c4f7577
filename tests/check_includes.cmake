# Fails when a folder includes a header that DESIGN.md's dependency graph does not allow:
#   algorithms → Eigen, OpenCV, Ceres, OpenMesh (nothing of ours)
#   model      → Eigen, std (xxHash for the content hash)
#   ops        → model, algorithms
#   format     → model, ops, Cap'n Proto, zstd, OpenMesh IO, JSON
#   dataset    → ops, format, algorithms' image composition (spec/dataset.md, DS-1)
#   cli, app   → ops, format (app also wxWidgets; cli also dataset)
#   python     → ops, format (pybind11)
# Only ops/ and format/ may use model/document_editor.hpp (the document's mutators).
set(rules
  "algorithms|^(model|ops|format|cli|app|python)/|^wx/|^capnp/|^kj/|^zstd|^nlohmann/"
  "model|^(ops|format|algorithms|cli|app|python)/|^OpenMesh/|^capnp/|^kj/|^opencv2/|^ceres/|^zstd|^nlohmann/|^wx/"
  "ops|^(format|cli|app|python)/|^OpenMesh/|^capnp/|^kj/|^opencv2/|^zstd|^nlohmann/|^wx/"
  "format|^(cli|app|dataset|python)/|^wx/"
  "dataset|^(cli|app|python)/|^model/document_editor|^OpenMesh/|^capnp/|^kj/|^opencv2/|^ceres/|^zstd|^nlohmann/|^wx/"
  "cli|^algorithms/|^python/|^model/document_editor|^OpenMesh/|^capnp/|^kj/|^opencv2/|^ceres/|^zstd|^wx/"
  "app|^algorithms/|^python/|^model/document_editor|^OpenMesh/|^capnp/|^kj/|^opencv2/|^ceres/|^zstd"
  "python|^algorithms/|^(cli|app|dataset)/|^model/document_editor|^OpenMesh/|^capnp/|^kj/|^opencv2/|^ceres/|^zstd|^nlohmann/|^wx/"
)
set(violations "")
foreach(rule IN LISTS rules)
  string(REPLACE "|" ";" parts "${rule}")
  list(POP_FRONT parts folder)
  list(JOIN parts "|" forbidden)
  file(GLOB_RECURSE sources "${SOURCE_DIR}/${folder}/*.hpp" "${SOURCE_DIR}/${folder}/*.cpp" "${SOURCE_DIR}/${folder}/*.h")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" header "${line}")
      if(header MATCHES "${forbidden}")
        file(RELATIVE_PATH rel "${SOURCE_DIR}" "${source}")
        string(APPEND violations "  ${rel} includes ${header}, which ${folder}/ may not use\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "dependency rules broken (see DESIGN.md):\n${violations}")
endif()
message(STATUS "every folder includes only what the dependency graph allows")
