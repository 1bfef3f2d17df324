# hardware: placeholder target so the dependency direction (app -> ui -> {model, hardware} -> control)
# exists from the start. It holds no code yet; the link to a target arrives with issue 5.
add_library(smc_hardware INTERFACE)
