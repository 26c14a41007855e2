# ---- goalbench_reference --------------------------------------------------------------------
# The Gymnasium-Robotics Fetch and Shadow-hand tasks on their original MJCF models in MuJoCo
# (Debian libmujoco 2.2.2), with the Python env's logic in C++: the reference for `goalbench bench
# physics` and the parity tests, and as tasks::Env the `reference` backend of train, eval, rollout
# and sweeps (reference_env.hpp, registered by the command line). MuJoCo stays private; the public headers need Eigen and the
# Fetch tasks' parameters (goalbench/tasks/fetch_params.hpp), which our tasks share.
add_library(goalbench_reference
  reference/fetch_reference.cpp
  reference/hand_reference.cpp
  reference/mujoco_model.cpp
  reference/reference_env.cpp)
target_include_directories(goalbench_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(goalbench_reference SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
# From the tasks also rotations.hpp: gym's rotations.py, which the references and our tasks both port.
target_link_libraries(goalbench_reference
  PUBLIC Eigen3::Eigen goalbench_tasks
  PRIVATE ${MUJOCO_LIBRARY})
target_compile_features(goalbench_reference PUBLIC cxx_std_20)
# Default location of the reference-assets folder, for the apps (FetchReferenceConfig::reference_dir).
target_compile_definitions(goalbench_reference
  PUBLIC GOALBENCH_REFERENCE_DIR_DEFAULT="${GOALBENCH_REFERENCE_DIR}")

# One control step of a HandManipulate task from another backend's traced state (issue 22, item 4;
# the header says how). Uses the hand task's class, so the tasks' private headers.
add_executable(goalbench_hand_transplant hand_transplant.cpp)
target_include_directories(goalbench_hand_transplant PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(goalbench_hand_transplant PRIVATE goalbench_tasks)

# The Fetch gripper's tilt from down under random actions, per backend and on the reference model.
add_executable(goalbench_fetch_gripper_tilt fetch_gripper_tilt.cpp)
target_link_libraries(goalbench_fetch_gripper_tilt PRIVATE goalbench_tasks goalbench_reference)

# libmujoco's contact depth against the true overlap, per shape pair: its box-box collider reports
# half of it (docs/backends.md, "Box on box").
add_executable(goalbench_mujoco_box_depth mujoco_box_depth.cpp)
target_include_directories(goalbench_mujoco_box_depth SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(goalbench_mujoco_box_depth PRIVATE ${MUJOCO_LIBRARY})
target_compile_features(goalbench_mujoco_box_depth PRIVATE cxx_std_20)

# A task's scene as the MJCF our MuJoCo backend loads (for bench/fetch_scene_as_reference.py).
add_executable(goalbench_scene_mjcf scene_mjcf.cpp)
target_link_libraries(goalbench_scene_mjcf PRIVATE goalbench_tasks)

# ---- Microbenchmarks (Google Benchmark, GOALBENCH_BENCH) ------------------------------------
# Reserved for the lead; add the benchmark targets below this line.
if(GOALBENCH_BENCH)
  find_package(benchmark REQUIRED)
  # Env steps of our tasks beside MuJoCo stepping the reference MJCF, in one binary and one run.
  # And one SAC update, serial and with the twin critics in parallel.
  add_executable(goalbench_microbench physics_step_bench.cpp learner_bench.cpp)
  target_link_libraries(goalbench_microbench PRIVATE goalbench_tasks goalbench_learner goalbench_reference benchmark::benchmark)
endif()
