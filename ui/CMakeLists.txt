# ui: the Qt6 Widgets workbench (issue 4) as one library; app/workbench_main.cpp is its thin shell.
set(CMAKE_AUTOMOC ON)
add_library(smc_ui STATIC
  param_rows.cpp
  param_form.cpp
  wheel_guard.cpp
  scenario_panel.cpp
  run.cpp
  sample_source.h
  run_feed.cpp
  sim_worker.cpp
  sim_queue.cpp
  recording_source.cpp
  stacked_plot.cpp
  decimation.cpp
  run_list_model.cpp
  cursors.cpp
  metrics_table.cpp
  display_units.cpp
  result_table.cpp
  spectrum_view.cpp
  freq_response_view.cpp
  plot_panels.cpp
  small_multiples.cpp
  exporter.cpp
  session_io.cpp
  presets.cpp
  main_window.cpp
  main_window_runs.cpp
  main_window_edit.cpp
  main_window_analysis.cpp
  main_window_sweep.cpp
  sweep_runner.cpp
  sweep_plots.cpp
  sweep_dock.cpp
  tune_runner.cpp
  tune_dock.cpp
  ident_source.cpp
  ident_runner.cpp
  ident_dock.cpp
  ident_dock_results.cpp
  telemetry_samples.cpp
  target_run_source.cpp
  target_panel.cpp
  target_panel_runs.cpp
  target_ident_source.cpp
  target_capture_box.cpp
  target_stats_view.cpp
)
smc_layer_library(smc_ui)
target_link_libraries(smc_ui
  PRIVATE Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6 nlohmann_json::nlohmann_json Qt6::Svg Qt6::PrintSupport PkgConfig::MATIO smc_warnings)
# Development: the Presets menu finds the source tree's scenarios when not installed (ui/presets.h).
target_compile_definitions(smc_ui PRIVATE SMC_SOURCE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios"
                           SMC_SOURCE_SWEEPS_DIR="${PROJECT_SOURCE_DIR}/resources/sweeps"
                           SMC_SOURCE_TUNES_DIR="${PROJECT_SOURCE_DIR}/resources/tunes")
# Help > About names the version and the build.
target_compile_definitions(smc_ui PRIVATE SMC_VERSION="${PROJECT_VERSION}" SMC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
