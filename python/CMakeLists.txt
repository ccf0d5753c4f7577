# python: the scenemark module (pybind11) — documents as numpy arrays over their own memory, and
# the CLI's commands through the same ops, format and journal. Links ops and format only.
#
# Built for Debian's python3 (where apt puts numpy and pytest) unless -DPython3_EXECUTABLE=… says
# otherwise: a python3 earlier on PATH (pyenv, conda) may lack numpy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

# The package as Python imports it: build/python/scenemark/ (PYTHONPATH=build/python).
set(SM_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/scenemark)
pybind11_add_module(scenemark_python MODULE
  module.cpp
  arrays.cpp
  document_view.cpp
  edit_session.cpp
  errors.cpp
  pipeline.cpp
  progress.cpp
)
set_target_properties(scenemark_python PROPERTIES OUTPUT_NAME _scenemark LIBRARY_OUTPUT_DIRECTORY ${SM_PYTHON_PACKAGE_DIR})
target_include_directories(scenemark_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(scenemark_python PRIVATE sm_ops sm_format)
sm_target_warnings(scenemark_python)

# The pure-Python part of the package, copied beside the extension on every build.
set(SM_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(file IN LISTS SM_PYTHON_FILES)
  add_custom_command(TARGET scenemark_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/scenemark/${file}
                             ${SM_PYTHON_PACKAGE_DIR}/${file})
endforeach()
set(SM_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
