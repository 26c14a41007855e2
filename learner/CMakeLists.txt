# learner: MLP + Adam on Eigen, normalisers, the HER replay buffer, SAC, the trainer and checkpoints.
add_library(goalbench_learner
  src/mlp.cpp
  src/serialize.cpp
  src/normalizer.cpp
  src/replay_buffer.cpp
  src/critic_view.cpp
  src/sac.cpp
  src/options.cpp
  src/train_options.cpp
  src/trainer.cpp)
target_include_directories(goalbench_learner PUBLIC include)
target_link_libraries(goalbench_learner
  PUBLIC goalbench_tasks Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE goalbench_io Threads::Threads)
target_compile_features(goalbench_learner PUBLIC cxx_std_20)
