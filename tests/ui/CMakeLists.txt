# ui: the workbench GUI driven headless (QT_QPA_PLATFORM=offscreen), and its lock-free ring.
set(SMC_UI_TEST_LIBS smc_ui Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6 smc_model smc_control PkgConfig::MATIO)
smc_add_test(test_ui_spsc_ring SOURCES test_spsc_ring.cpp LIBS smc_ui)
smc_add_test(test_ui_workbench SOURCES test_workbench.cpp LIBS ${SMC_UI_TEST_LIBS})
