# ctest's install_and_consume: `cmake --install` into a scratch prefix, then build examples/consumer
# against the installed package alone and run it on the built-in pair; it must print best_error.
# Usage: cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DPREFIX=... -P install_and_consume.cmake
file(REMOVE_RECURSE ${PREFIX})
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()
step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
foreach(installed lib/cmake/isoring/isoringConfig.cmake include/isoring/isoring.h include/isoring/engine/graph.h
                  share/isoring/graphs/paper.yaml bin/isoring)
  if(NOT EXISTS ${PREFIX}/${installed})
    message(FATAL_ERROR "cmake --install left out ${installed}")
  endif()
endforeach()
# The consumer sees only the prefix (and the system), never the source tree.
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${PREFIX}/consumer-build -DCMAKE_PREFIX_PATH=${PREFIX}
     -DCMAKE_BUILD_TYPE=Release)
step(${CMAKE_COMMAND} --build ${PREFIX}/consumer-build)
step(${PREFIX}/consumer-build/consumer)
message("${step_output}")
if(NOT step_output MATCHES "best_error [0-9.e-]+")
  message(FATAL_ERROR "the consumer printed no best_error")
endif()
# The installed command line runs from the prefix, finding libisoring through its RPATH.
step(${PREFIX}/bin/isoring --version)
