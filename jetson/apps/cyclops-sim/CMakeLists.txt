find_package(CLI11 REQUIRED)
add_executable(cyclops-sim main.cpp progress.cpp sweep_command.cpp live_platoon.cpp)
find_package(Threads REQUIRED)
target_link_libraries(cyclops-sim PRIVATE cyclops_sim_runner cyclops_platoon CLI11::CLI11
  Threads::Threads)
# Where `cyclops-sim list` looks when not told: the scenarios shipped in this tree.
target_compile_definitions(cyclops-sim PRIVATE
  CYCLOPS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
cyclops_set_warnings(cyclops-sim)
