# io: the file formats' common ground below model/ and hardware/: one CSV reader and writer for every
# tabular file (io/csv.h). Host-only, std only (no Qt).
add_library(smc_io STATIC csv.cpp)
target_include_directories(smc_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smc_io PRIVATE smc_warnings)
