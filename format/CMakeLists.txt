# format: files — the native .smk document, its journal, interchange formats, the text op log.
add_library(sm_format INTERFACE)
target_link_libraries(sm_format INTERFACE sm_model sm_ops)
