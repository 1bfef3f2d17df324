# io: the file formats' common ground below model/ and hardware/: one CSV reader and writer for every
# tabular file (io/csv.h). Host-only, std only (no Qt).
add_library(smc_io STATIC csv.cpp file.cpp)
smc_layer_library(smc_io)
target_link_libraries(smc_io PRIVATE smc_warnings)
