# model: desktop-side physics (plant, loads, inverter, sensors) and experiments. Qt-free.
add_library(smc_model STATIC
  plant_params.cpp
  plant_sim.cpp
  experiments.cpp
  inverter.cpp
  sensors.cpp
  load.cpp
)
target_include_directories(smc_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smc_model PRIVATE smc_control smc_warnings)
