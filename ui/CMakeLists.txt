# ui: the Qt6 Widgets workbench (issue 4) as one library; app/workbench_main.cpp is its thin shell.
# While the GUI is being built up, it compiles only with -DSMC_GUI_DEV=ON (keeps the tree building).
option(SMC_GUI_DEV "Build the work-in-progress GUI" OFF)
if(NOT SMC_GUI_DEV)
  add_library(smc_ui INTERFACE)
  return()
endif()
set(CMAKE_AUTOMOC ON)
add_library(smc_ui STATIC
  param_rows.cpp
  param_form.cpp
  scenario_panel.cpp
  run.cpp
  sim_worker.cpp
  stacked_plot.cpp
  run_list_model.cpp
  cursors.cpp
  metrics_table.cpp
  plot_panels.cpp
  exporter.cpp
)
target_include_directories(smc_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smc_ui
  PUBLIC Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6 smc_model smc_control
  PRIVATE Qt6::Svg Qt6::PrintSupport PkgConfig::MATIO smc_warnings)
