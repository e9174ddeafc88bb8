# libFuzzer target for the link's packet stream reader. The main build uses
# g++, which has no libFuzzer, so the target is compiled by invoking clang++
# directly. Without a clang++ that can link -fsanitize=fuzzer the target is
# skipped with a message; the rest of the build is unaffected.

# Regenerates the committed seed corpus (not part of the default build):
#   ninja fuzz_make_seeds && fuzz/fuzz_make_seeds <source>/fuzz/corpus/packet_stream
add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE rvd_gnc)

find_program(RVDSIM_FUZZ_CXX NAMES clang++ clang++-16 clang++-15 clang++-14)
if(NOT RVDSIM_FUZZ_CXX)
  message(STATUS "fuzz: clang++ not found; fuzz targets skipped")
  return()
endif()

# Probe once per compiler: can it compile and link a fuzz target?
if(NOT RVDSIM_FUZZ_PROBED_CXX STREQUAL RVDSIM_FUZZ_CXX)
  set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
  file(WRITE ${probe_dir}/probe.cpp
    "#include <cstddef>\n#include <cstdint>\n"
    "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(
    COMMAND ${RVDSIM_FUZZ_CXX} -fsanitize=fuzzer,address,undefined -std=c++20 probe.cpp -o probe
    WORKING_DIRECTORY ${probe_dir}
    RESULT_VARIABLE probe_result OUTPUT_QUIET ERROR_QUIET)
  if(probe_result EQUAL 0)
    set(works ON)
  else()
    set(works OFF)
  endif()
  set(RVDSIM_FUZZ_WORKS ${works} CACHE INTERNAL "clang++ links -fsanitize=fuzzer")
  set(RVDSIM_FUZZ_PROBED_CXX ${RVDSIM_FUZZ_CXX} CACHE INTERNAL "compiler the fuzz probe used")
endif()
if(NOT RVDSIM_FUZZ_WORKS)
  message(STATUS "fuzz: ${RVDSIM_FUZZ_CXX} cannot link -fsanitize=fuzzer (libFuzzer runtime "
                 "missing, e.g. libclang-rt-dev); fuzz targets skipped")
  return()
endif()
message(STATUS "fuzz: building libFuzzer targets with ${RVDSIM_FUZZ_CXX}")

# The link sources are plain C++ plus Eigen headers (frames.h); nothing to
# link. The GNC housekeeping codec (gnc/housekeeping.cpp) is link code next
# to its gnc type and needs only headers too.
set(include_flags -I${PROJECT_SOURCE_DIR}/src)
get_target_property(eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir IN LISTS eigen_dirs)
  list(APPEND include_flags -isystem ${dir})
endforeach()

set(link_dir ${PROJECT_SOURCE_DIR}/src/link)
set(fuzz_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/packet_stream_fuzzer.cpp
  ${link_dir}/crc16.cpp
  ${link_dir}/ccsds.cpp
  ${link_dir}/packet_stream.cpp
  ${link_dir}/messages.cpp
  ${PROJECT_SOURCE_DIR}/src/gnc/housekeeping.cpp)
# One clang++ call compiles every source, so there is no per-object depfile:
# depend on every header those sources can include instead.
file(GLOB fuzz_headers CONFIGURE_DEPENDS ${link_dir}/*.h ${PROJECT_SOURCE_DIR}/src/common/*.h
     ${PROJECT_SOURCE_DIR}/src/gnc/*.h)

set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/packet_stream_fuzzer)
add_custom_command(
  OUTPUT ${fuzz_bin}
  COMMAND ${RVDSIM_FUZZ_CXX} -std=c++20 -O1 -g -Wall -Wextra
          -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          ${include_flags} ${fuzz_sources} -o ${fuzz_bin}
  DEPENDS ${fuzz_sources} ${fuzz_headers}
  COMMENT "Building libFuzzer target packet_stream_fuzzer with ${RVDSIM_FUZZ_CXX}"
  VERBATIM)
add_custom_target(fuzz_packet_stream ALL DEPENDS ${fuzz_bin})

# A short bounded run from the committed seeds; any crash, sanitizer report,
# hang (-timeout) or memory growth (-rss_limit_mb) fails the test. New
# inputs go to a scratch corpus in the build tree, emptied each run, and
# crash reproducers to fuzz/artifacts/ there.
add_test(NAME fuzz.packet_stream
  COMMAND ${CMAKE_COMMAND}
          -DFUZZER=${fuzz_bin}
          -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/packet_stream
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/scratch/packet_stream
          -DARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts/
          "-DARGS=-max_total_time=20;-runs=10000000;-max_len=2048;-timeout=10;-rss_limit_mb=1024"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz.packet_stream PROPERTIES TIMEOUT 120 LABELS fuzz)
