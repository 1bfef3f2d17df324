# The Slurm sharding of sweeps on a private single-node cluster (tests/slurm/local_cluster.sh). Release
# builds only: the test runs smc-sim as a cluster would, and the sanitizer passes add nothing to it.
# It skips (exit 77) without root or without Debian's slurm-wlm and munge, which scripts/deps.sh installs.
if(SMC_SANITIZE)
  return()
endif()
add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_sweep.sh
                                  $<TARGET_FILE:smc-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_sweep PROPERTIES LABELS "slurm" SKIP_RETURN_CODE 77 TIMEOUT 900)
