# curriculum: goal samplers (uniform, VDS, VDIFF) and resampling rules (never, every R, selective),
# plugged into the trainer through learner::GoalSelector.
add_library(goalbench_curriculum src/curriculum.cpp)
target_include_directories(goalbench_curriculum PUBLIC include)
target_link_libraries(goalbench_curriculum PUBLIC goalbench_learner goalbench_tasks)
target_compile_features(goalbench_curriculum PUBLIC cxx_std_20)
