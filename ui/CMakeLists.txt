# ui: placeholder target so the dependency direction (app -> ui -> {model, hardware} -> control)
# exists from the start. It holds no code yet; the GUI arrives with issue 4.
add_library(smc_ui INTERFACE)
