# The layering check (ctest `layering`): cmake -DSRC=<source root> -P cmake/check_layers.cmake
# Input: every C/C++ source and header of the tree (build/ and third-party folders aside) and the CMake
# files. Output: exit status 0, or one line per violation and a failure:
#  - an #include "..." of a file owned by a library (cmake/layers.cmake) that is neither the includer's
#    own library nor one of its (transitive) dependencies, or of app/ or tests/ from a library;
#  - an OPTIONAL include() of a project file, which would drop code silently when the file is missing;
#  - the source root as an include directory of a library (it would expose every folder);
#  - a line of SMC_LAYERS depending on a library that is not on an earlier line (a cycle).
# The build refuses most of these by itself (each library sees only its own headers); this check covers
# what it cannot see: headers included by nothing that compiles them, the firmware (built elsewhere), and
# the table itself.
cmake_minimum_required(VERSION 3.25)
if(NOT SRC)
  message(FATAL_ERROR "usage: cmake -DSRC=<source root> -P check_layers.cmake")
endif()
include("${CMAKE_CURRENT_LIST_DIR}/layers.cmake")
set(problems "")

# The table: paths, dependencies, and their order (a dependency must be on an earlier line).
set(names "")
foreach(line IN LISTS SMC_LAYERS)
  separate_arguments(fields UNIX_COMMAND "${line}")
  list(POP_FRONT fields name path)
  foreach(dep IN LISTS fields)
    if(NOT dep IN_LIST names)
      list(APPEND problems "cmake/layers.cmake: ${name} depends on ${dep}, which is not on an earlier line")
    endif()
  endforeach()
  set(path_${name} "${path}")
  set(closure_${name} "${name}")
  foreach(dep IN LISTS fields)
    list(APPEND closure_${name} ${closure_${dep}})
  endforeach()
  list(REMOVE_DUPLICATES closure_${name})
  list(APPEND names ${name})
endforeach()

# owner_of(PATH OUT): the library whose PATH is the longest prefix of PATH (relative to SRC); "" if none.
function(owner_of file out)
  set(best "")
  set(best_length 0)
  foreach(name IN LISTS names)
    set(p "${path_${name}}")
    string(LENGTH "${p}" n)
    if((file STREQUAL p OR file MATCHES "^${p}/") AND n GREATER best_length)
      set(best "${name}")
      set(best_length ${n})
    endif()
  endforeach()
  set(${out} "${best}" PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE sources RELATIVE "${SRC}" "${SRC}/*.h" "${SRC}/*.hpp" "${SRC}/*.c" "${SRC}/*.cpp")
list(FILTER sources EXCLUDE REGEX "^(build|\\.|[^/]*/\\.)")
foreach(file IN LISTS sources)
  owner_of("${file}" owner)
  if(owner STREQUAL "")
    continue()  # app/, tests/: on top of every library
  endif()
  get_filename_component(dir "${file}" DIRECTORY)
  file(STRINGS "${SRC}/${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" inc "${line}")
    # As the compiler looks: next to the includer first, then from the source root.
    if(EXISTS "${SRC}/${dir}/${inc}")
      get_filename_component(target "${SRC}/${dir}/${inc}" ABSOLUTE)
    elseif(EXISTS "${SRC}/${inc}")
      get_filename_component(target "${SRC}/${inc}" ABSOLUTE)
    else()
      continue()  # generated or third-party
    endif()
    file(RELATIVE_PATH target "${SRC}" "${target}")
    owner_of("${target}" target_owner)
    if(target_owner STREQUAL "")
      list(APPEND problems "${file}: includes \"${inc}\" (${target}), which no library owns")
    elseif(NOT target_owner IN_LIST closure_${owner})
      list(APPEND problems "${file} (${owner}): includes \"${inc}\" of ${target_owner}, not a dependency")
    endif()
  endforeach()
endforeach()

# OPTIONAL includes of the project's own CMake files.
file(GLOB_RECURSE cmake_files RELATIVE "${SRC}" "${SRC}/CMakeLists.txt" "${SRC}/*.cmake")
list(FILTER cmake_files EXCLUDE REGEX "^(build|\\.|[^/]*/\\.)")
foreach(file IN LISTS cmake_files)
  file(STRINGS "${SRC}/${file}" lines REGEX "^[ \t]*include[ \t]*\\([^)]*OPTIONAL")
  foreach(line IN LISTS lines)
    list(APPEND problems "${file}: '${line}' would skip a missing file silently: include it plainly")
  endforeach()
  # The whole source tree as an include directory would undo the layering (tests and the firmware,
  # on top and built apart, may).
  if(NOT file MATCHES "^(tests|hardware/firmware)/")
    file(STRINGS "${SRC}/${file}" lines REGEX "include_directories\\([^)]*\\$\\{(PROJECT|CMAKE)_SOURCE_DIR\\}[ )/]*$")
    foreach(line IN LISTS lines)
      list(APPEND problems "${file}: '${line}' exposes the whole source tree: use smc_layer_library")
    endforeach()
  endif()
endforeach()

list(LENGTH sources checked)
if(problems)
  list(JOIN problems "\n" text)
  message(FATAL_ERROR "Layering violations (see cmake/layers.cmake):\n${text}")
endif()
message(STATUS "layering: ${checked} source files and the CMake files follow cmake/layers.cmake")
