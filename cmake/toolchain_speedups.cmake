# ccache and mold when present: a rebuild after a small edit should take seconds.
find_program(SM_CCACHE ccache)
if(SM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SM_CCACHE})
endif()
find_program(SM_MOLD mold)
if(SM_MOLD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_link_options(-fuse-ld=mold)
endif()
