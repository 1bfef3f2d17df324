# model: desktop-side physics (plant, loads, inverter, sensors) and experiments. Qt-free.
add_library(smc_model STATIC
  plant_params.cpp
  plant_sim.cpp
  experiments.cpp
  exp_stepper.cpp
  scenario.cpp
  closed_loop.cpp
  metrics.cpp
  freq_response.cpp
  spectrum.cpp
  sinks.cpp
  scenario_io.cpp
  json_check.cpp
  scenario_schema.cpp
  runner.cpp
  gain_bounds.cpp
  inverter.cpp
  sensors.cpp
  load.cpp
  reference_table.cpp
  worker_pool.cpp
  cmaes.cpp
  tune_spec.cpp
  tune.cpp
  scenario_keys.cpp
  sweep_spec.cpp
  sweep_schema.cpp
  sweep_points.cpp
  sweep.cpp
  sweep_merge.cpp
  sweep_report.cpp
)
smc_layer_library(smc_model)
target_link_libraries(smc_model PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::NLOPT smc_warnings)
# WorkerPool: std::thread
find_package(Threads REQUIRED)
target_link_libraries(smc_model PUBLIC Threads::Threads)
# The closed loop's tick inlines the current loop (control/vector_control.h): GCC's SLP vectoriser
# pairs its d and q halves into vector lanes and then recomputes some of them: without it the same
# results in fewer instructions (README "Sweeps", Performance).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(closed_loop.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
