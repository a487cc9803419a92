# The package as a consumer sees it (tests/package/package_test.sh): the tree installed into a
# temporary prefix, the examples built against it with find_package and run (their rows
# against the CPU reference, the render's pixels against the curve), the version file's
# answers, the examples built with add_subdirectory, and the .deb files and their contents.
# The installed prefix and the examples built on it are a fixture the later cases use.
set(package_test ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh)
set(package_work ${PROJECT_BINARY_DIR}/package_test)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
foreach(name
    installs_and_find_package_builds_the_examples
    examples_print_the_reference_rows
    render_example_draws_the_curve_where_the_reference_says
    version_file_accepts_this_minor_and_refuses_a_newer_major
    add_subdirectory_builds_the_examples_and_nothing_else
    deb_packages_hold_the_headers_libraries_tools_and_config)
  add_test(NAME package_${name}
           COMMAND bash ${package_test} ${name} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${package_work} $<TARGET_FILE:vkspline> $<TARGET_FILE:cli_rows_check>
                   ${Python3_EXECUTABLE})
  set_tests_properties(package_${name} PROPERTIES TIMEOUT 900 RESOURCE_LOCK package_work)
endforeach()
set_tests_properties(package_installs_and_find_package_builds_the_examples PROPERTIES
                     FIXTURES_SETUP package_prefix)
foreach(name examples_print_the_reference_rows
             render_example_draws_the_curve_where_the_reference_says
             version_file_accepts_this_minor_and_refuses_a_newer_major)
  set_tests_properties(package_${name} PROPERTIES FIXTURES_REQUIRED package_prefix)
endforeach()
