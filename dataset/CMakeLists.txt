# dataset: whole datasets as batch work (spec/dataset.md) — plans of independent, idempotent
# tasks, a stage registry, a task run in-process, a local -j N runner over child processes, an
# sbatch job-array script for Slurm, and the collected summary. Sits between format and cli.
add_library(sm_dataset STATIC
  child_process.cpp
  task_workers.cpp
  collect.cpp
  frame_links.cpp
  layouts.cpp
  local_runner.cpp
  plan.cpp
  slurm.cpp
  stages.cpp
  task.cpp
  task_key.cpp
  task_lock.cpp
)
target_link_libraries(sm_dataset PUBLIC sm_ops sm_format PRIVATE PkgConfig::XXHASH)
target_compile_definitions(sm_dataset PRIVATE SM_TOOL_VERSION="scenemark ${PROJECT_VERSION}")
sm_target_warnings(sm_dataset)
