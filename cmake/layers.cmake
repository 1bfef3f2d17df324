# The libraries and their layering, one line per library, each below the lines that use it:
#   "TARGET  PATH  [DEPENDS...]"
# PATH is the folder (or single header) under the source root that TARGET's headers live in, included as
# "PATH/...". DEPENDS are the libraries TARGET's sources and headers may include; they are linked PUBLIC,
# so a library sees its dependencies' dependencies too. Direction: app -> ui -> {identify, model,
# hardware} -> {control, io}; identify (the fit, host-only) -> model. A new library is one line here plus
# smc_layer_library(TARGET) after its add_library().
#
# Read by the build (smc_layer_library below: each library's PUBLIC include directory holds only its own
# PATH, so including a header of a library that is not a dependency is a compile error) and by the
# ctest `layering` (cmake/check_layers.cmake: every #include of every source file, tests and firmware
# included, against this table). app/ and tests/ are on top: they are in no line and may include all.
set(SMC_LAYERS
  "smc_control      control"
  "smc_protocol     hardware/protocol     smc_control"
  "smc_target_core  hardware/target       smc_protocol smc_control"
  "smc_key_auth     hardware/key_auth.h   smc_protocol"
  "smc_io           io"
  "smc_model        model                 smc_control smc_io"
  "smc_identify     identify              smc_model smc_control smc_io"
  "smc_hardware     hardware              smc_protocol smc_key_auth smc_control smc_io"
  "smc_ident_plan   hardware/ident_plan   smc_hardware smc_identify smc_model smc_protocol smc_control"
  "smc_ui           ui                    smc_model smc_identify smc_hardware smc_ident_plan smc_control smc_io"
  # The firmware (cross-compiled, hardware/firmware/CMakeLists.txt; no target of this build): the target
  # code, and model/embedded_plant.h for the plant it simulates on the MCU.
  "smc_firmware     hardware/firmware     smc_target_core smc_protocol smc_model smc_control"
)

# smc_layer_entry(TARGET PATH_VAR DEPENDS_VAR): TARGET's line of SMC_LAYERS; empty PATH if none.
function(smc_layer_entry target path_var deps_var)
  set(${path_var} "" PARENT_SCOPE)
  set(${deps_var} "" PARENT_SCOPE)
  foreach(line IN LISTS SMC_LAYERS)
    separate_arguments(fields UNIX_COMMAND "${line}")
    list(POP_FRONT fields name path)
    if(name STREQUAL target)
      set(${path_var} "${path}" PARENT_SCOPE)
      set(${deps_var} "${fields}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

# smc_layer_library(TARGET): TARGET's public include directory ${CMAKE_BINARY_DIR}/include/TARGET, holding
# symbolic links to its PATH only (not to sub-folders that are libraries of their own), and its
# DEPENDS linked PUBLIC.
function(smc_layer_library target)
  smc_layer_entry(${target} path deps)
  if(path STREQUAL "")
    message(FATAL_ERROR "${target} has no line in SMC_LAYERS (cmake/layers.cmake): add one")
  endif()
  set(root "${CMAKE_BINARY_DIR}/include/${target}")
  set(src "${PROJECT_SOURCE_DIR}/${path}")
  file(REMOVE_RECURSE "${root}")
  get_filename_component(parent "${root}/${path}" DIRECTORY)
  file(MAKE_DIRECTORY "${parent}")
  # Sub-folders of PATH owned by other lines (hardware/protocol in hardware) are left out.
  set(owned_elsewhere "")
  foreach(line IN LISTS SMC_LAYERS)
    separate_arguments(fields UNIX_COMMAND "${line}")
    list(GET fields 1 other)
    string(FIND "${other}" "${path}/" at)
    if(at EQUAL 0)
      list(APPEND owned_elsewhere "${PROJECT_SOURCE_DIR}/${other}")
    endif()
  endforeach()
  if(owned_elsewhere STREQUAL "")
    file(CREATE_LINK "${src}" "${root}/${path}" SYMBOLIC)
  else()
    # Link entry by entry; CONFIGURE_DEPENDS re-runs the configure step when a file is added.
    file(MAKE_DIRECTORY "${root}/${path}")
    file(GLOB entries LIST_DIRECTORIES true CONFIGURE_DEPENDS "${src}/*")
    foreach(entry IN LISTS entries)
      if(NOT entry IN_LIST owned_elsewhere)
        get_filename_component(leaf "${entry}" NAME)
        file(CREATE_LINK "${entry}" "${root}/${path}/${leaf}" SYMBOLIC)
      endif()
    endforeach()
  endif()
  target_include_directories(${target} PUBLIC "${root}")
  if(deps)
    target_link_libraries(${target} PUBLIC ${deps})
  endif()
endfunction()

# smc_top_headers(TARGET PATH): an executable of app/ or tests/ (on top, in no line) includes its own
# folder's headers as "PATH/..." through ${CMAKE_BINARY_DIR}/include/top-PATH, which holds PATH only.
function(smc_top_headers target path)
  set(root "${CMAKE_BINARY_DIR}/include/top-${path}")
  if(NOT EXISTS "${root}/${path}")
    file(MAKE_DIRECTORY "${root}")
    file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${path}" "${root}/${path}" SYMBOLIC)
  endif()
  target_include_directories(${target} PRIVATE "${root}")
endfunction()
