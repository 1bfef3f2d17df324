# model: desktop-side physics (plant, loads, inverter, sensors) and experiments. Qt-free.
add_library(smc_model STATIC
  plant_params.cpp
  plant_sim.cpp
  experiments.cpp
  exp_stepper.cpp
  scenario.cpp
  closed_loop.cpp
  metrics.cpp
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
)
smc_layer_library(smc_model)
target_link_libraries(smc_model PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json smc_warnings)
