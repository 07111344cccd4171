# Unit tests of wake::version (label `unit`): the texts, and the build-time describe script on
# trees of its own making.
wake_unit_test(version_test SOURCES version_test.cpp LIBS wake::version)
target_compile_definitions(version_test PRIVATE WAKE_PROJECT_VERSION="${PROJECT_VERSION}")

wake_unit_test(version_purity_test SOURCES purity_test.cpp LIBS wake::version)

if(GIT_EXECUTABLE)
    add_test(NAME Version.GitDescribeScript
             COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE}
                     -DSCRIPT=${PROJECT_SOURCE_DIR}/src/version/git_describe.cmake
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/git_describe_test
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/git_describe_test.cmake)
    set_tests_properties(Version.GitDescribeScript PROPERTIES LABELS unit TIMEOUT 60)
endif()
