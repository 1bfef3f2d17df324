# smc_source_list(PREFIX TARGET files... [HOST files...]): the one list of a target-code folder's sources,
# read by the desktop build and by the firmware build (hardware/firmware/), so both compile the same files.
# Called from FOLDER/sources.cmake; sets PREFIX_SOURCES (target code, compiled everywhere) and
# PREFIX_HOST_SOURCES (desktop only, e.g. text formatting with snprintf) as absolute paths in the caller's
# scope. Every *.cpp of the folder must be in exactly one of the two lists and every listed file must
# exist: a new file that is forgotten stops the configure step instead of silently missing from one build.
function(smc_source_list prefix)
  cmake_parse_arguments(S "" "" "TARGET;HOST" ${ARGN})
  set(dir "${CMAKE_CURRENT_LIST_DIR}")  # the sources.cmake that called us
  file(RELATIVE_PATH where "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/.." "${dir}")
  file(GLOB present RELATIVE "${dir}" CONFIGURE_DEPENDS "${dir}/*.cpp")
  set(listed ${S_TARGET} ${S_HOST})
  foreach(f IN LISTS present)
    list(FIND listed "${f}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${where}/${f} is in no list of ${where}/sources.cmake: add it to TARGET "
                          "(compiled for the firmware too) or HOST (desktop only)")
    endif()
  endforeach()
  foreach(f IN LISTS listed)
    if(NOT EXISTS "${dir}/${f}")
      message(FATAL_ERROR "${where}/sources.cmake lists ${f}, which does not exist")
    endif()
  endforeach()
  list(TRANSFORM S_TARGET PREPEND "${dir}/")
  list(TRANSFORM S_HOST PREPEND "${dir}/")
  set(${prefix}_SOURCES ${S_TARGET} PARENT_SCOPE)
  set(${prefix}_HOST_SOURCES ${S_HOST} PARENT_SCOPE)
endfunction()
