# rvdsim_fetch_yaml_cpp_source(DEST SCRATCH): unpacks Debian's yaml-cpp source
# package into DEST with `apt-get source` (the version of the installed
# libyaml-cpp-dev when it is known, so the fuzzer parses as rvdsim does).
# On failure DEST is left absent, the reason is printed, and the attempt is
# not repeated on later configures (RVDSIM_YAML_CPP_FETCH_FAILED; clear it
# with -URVDSIM_YAML_CPP_FETCH_FAILED to retry).
function(rvdsim_fetch_yaml_cpp_source dest scratch)
  find_program(RVDSIM_APT_GET apt-get)
  find_program(RVDSIM_DPKG_SOURCE dpkg-source)
  if(NOT RVDSIM_APT_GET OR NOT RVDSIM_DPKG_SOURCE)
    message(STATUS "fuzz: apt-get or dpkg-source (dpkg-dev) missing: cannot fetch the yaml-cpp source")
    set(RVDSIM_YAML_CPP_FETCH_FAILED ON CACHE INTERNAL "apt-get source yaml-cpp failed")
    return()
  endif()
  set(package yaml-cpp)
  execute_process(
    COMMAND dpkg-query -W -f=\${source:Version} libyaml-cpp-dev
    OUTPUT_VARIABLE version ERROR_QUIET RESULT_VARIABLE query_result)
  if(query_result EQUAL 0 AND version)
    set(package yaml-cpp=${version})
  endif()
  file(REMOVE_RECURSE ${scratch})
  file(MAKE_DIRECTORY ${scratch})
  message(STATUS "fuzz: apt-get source ${package}")
  execute_process(
    COMMAND ${RVDSIM_APT_GET} source -q ${package}
    WORKING_DIRECTORY ${scratch}
    RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err
    TIMEOUT 300)
  file(GLOB unpacked LIST_DIRECTORIES true ${scratch}/yaml-cpp-*)
  set(tree "")
  foreach(candidate IN LISTS unpacked)
    if(IS_DIRECTORY ${candidate} AND EXISTS ${candidate}/src/parser.cpp)
      set(tree ${candidate})
    endif()
  endforeach()
  if(NOT result EQUAL 0 OR NOT tree)
    string(REGEX REPLACE "\n+$" "" err "${err}")
    string(REPLACE "\n" "; " err "${err}")
    message(STATUS "fuzz: apt-get source ${package} failed (exit ${result}): ${err} "
                   "(is there a deb-src entry? tools/install-deps.sh adds one)")
    set(RVDSIM_YAML_CPP_FETCH_FAILED ON CACHE INTERNAL "apt-get source yaml-cpp failed")
    return()
  endif()
  file(RENAME ${tree} ${dest})
  file(REMOVE_RECURSE ${scratch})
endfunction()
