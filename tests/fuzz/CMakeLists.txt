# The fuzz targets of the track readers and the NURBS validation (see fuzz_support.hpp).
#   - fuzz_replay_<target>: the target with replay_main.cpp, built by any compiler; ctest runs it
#     over corpus/<target> (the seeds) and regressions/<target> (every input that ever crashed
#     or hung, minimized), in the release build and under ASan + UBSan.
#   - fuzz_<target> (VKSPLINE_BUILD_FUZZERS, clang only): the libFuzzer binary scripts/fuzz.sh
#     runs.
set(VKSPLINE_FUZZ_TARGETS sp track_list json nurbs)

foreach(target IN LISTS VKSPLINE_FUZZ_TARGETS)
  if(VKSPLINE_BUILD_TESTS)
    add_executable(fuzz_replay_${target} ${target}_fuzz.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${target} PRIVATE vkspline::core vkspline_internal
                          vkspline_warnings)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    # The folder appears with the target's first reproducer (git keeps no empty folders).
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    endif()
    add_test(NAME fuzz_replay_${target} COMMAND fuzz_replay_${target} ${inputs})
    # A hang is a finding too: every input runs in milliseconds, even under the sanitizers.
    set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT 120)
  endif()
  if(VKSPLINE_BUILD_FUZZERS)
    add_executable(fuzz_${target} ${target}_fuzz.cpp)
    target_link_libraries(fuzz_${target} PRIVATE vkspline::core vkspline_internal
                          vkspline_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
# A reproducer added later is picked up at the next configure.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
