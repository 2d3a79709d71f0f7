# cmake -DSOURCE_DIR=<repo> -P cmake/CheckLayers.cmake
#
# Checks the dependency direction of faultbench's layers on every source
# file: a file in a layer's folder may include faultbench headers only of
# that layer and of the layers it may use (the table below, the same as the
# targets' link dependencies in the CMakeLists). Every faultbench header is
# included with its layer, as "faultbench/<layer>/<file>.h". Run as the CTest
# test `layers` (unit tier); it fails naming the file, the line and the rule.
#
#   common                                  (errors, formats, hashes, data paths, trace)
#   model       -> common                   (robot description and model, Controller)
#   sim         -> model common             (Bullet world, run loop)
#   task        -> sim model common         (cell, task, faults interface, scenario)
#   gate        -> common                   (checks, verdicts, goldens; no simulation)
#   report      -> gate common              (compliance report of a finished output folder)
#   run         -> task sim model common gate report
#   sdk                                     (plugin SDK: the C ABI and its C++ layer; nothing else)
#   controllers -> sdk model common
#   testing     -> gate common              (test-framework adapters: run the CLI, read results)
#   examples    -> sdk testing              (controllers/examples: other repositories' view)
#   faults      -> task sim model common
# bench/cli and integration/ sit on top and may include everything.
cmake_policy(VERSION 3.25)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "CheckLayers.cmake: pass -DSOURCE_DIR=<repository root>")
endif()

set(allowed_common "")
set(allowed_model common)
set(allowed_sim model common)
set(allowed_task sim model common)
set(allowed_gate common)
set(allowed_report gate common)
set(allowed_run task sim model common gate report)
set(allowed_sdk "")
set(allowed_controllers sdk model common)
set(allowed_testing gate common)
set(allowed_examples sdk testing)
set(allowed_faults task sim model common)
set(all_layers common model sim task gate report run controllers faults sdk testing)

set(folders
  common bench/common
  model bench/model
  sim bench/sim
  task bench/task
  gate bench/gate
  report bench/report
  run bench/run
  sdk controllers/sdk
  examples controllers/examples
  controllers controllers
  testing bench/testing
  faults faults)

set(problems "")
set(checked 0)
while(folders)
  list(POP_FRONT folders layer folder)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${folder}/*.h" "${SOURCE_DIR}/${folder}/*.hpp"
                          "${SOURCE_DIR}/${folder}/*.c" "${SOURCE_DIR}/${folder}/*.cpp")
  set(allowed ${layer} ${allowed_${layer}})
  foreach(file IN LISTS files)
    file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
    if(rel MATCHES "^build/" OR rel MATCHES "/build/")
      continue()
    endif()
    # The SDK's and the examples' folders lie inside controllers/ but are
    # layers of their own.
    if(layer STREQUAL "controllers" AND rel MATCHES "^controllers/(sdk|examples)/")
      continue()
    endif()
    math(EXPR checked "${checked} + 1")
    file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]faultbench/")
    foreach(line IN LISTS lines)
      if(line MATCHES "faultbench/([a-z_0-9]+)/[a-z_0-9]+\\.h")
        set(target_layer "${CMAKE_MATCH_1}")
        if(NOT target_layer IN_LIST all_layers)
          string(APPEND problems "${rel}: ${line}: unknown layer '${target_layer}'\n")
        elseif(NOT target_layer IN_LIST allowed)
          string(APPEND problems
                 "${rel}: ${line}: layer '${layer}' may include only: ${allowed}\n")
        endif()
      else()
        string(APPEND problems
               "${rel}: ${line}: include faultbench headers as \"faultbench/<layer>/<file>.h\"\n")
      endif()
    endforeach()
  endforeach()
endwhile()

if(NOT MIN_FILES)
  set(MIN_FILES 50)
endif()
if(checked LESS MIN_FILES)
  message(FATAL_ERROR "CheckLayers.cmake: only ${checked} files found under ${SOURCE_DIR}; "
                      "wrong SOURCE_DIR?")
endif()
if(problems)
  message(FATAL_ERROR "layer rule broken:\n${problems}")
endif()
message(STATUS "layers: ${checked} files follow the dependency direction")
