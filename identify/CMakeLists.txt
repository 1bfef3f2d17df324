# identify: the plant's parameters from recorded runs (issue 11): recordings read for the fit, their
# replay on a candidate plant, and the output-error fit with Ceres. Host-only (Ceres, nlohmann).
# A library of its own so that only what identifies links Ceres (and its glog, SuiteSparse, BLAS).
add_library(smc_identify STATIC commission.cpp recorded_run.cpp replay.cpp identify.cpp identify_io.cpp information_bound.cpp validate.cpp)
smc_layer_library(smc_identify)
target_link_libraries(smc_identify PRIVATE Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json smc_warnings)
