# Unit tests: GoogleTest, one executable per module, label `unit`, each test with a timeout.
function(wake_unit_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_compile_definitions(${name} PRIVATE WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    wake_target_defaults(${name})
    gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT 120
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

wake_unit_test(model_test
    SOURCES model/kelvin_test.cpp model/ballistics_test.cpp model/bow_test.cpp
            model/stern_test.cpp model/frames_test.cpp model/determinism_test.cpp
            model/vessel_test.cpp model/particle_store_test.cpp model/scenario_test.cpp
            model/fast_trig_test.cpp model/wake_shape_test.cpp
            model/track_history_test.cpp
    LIBS wake::model)

# The allocation test replaces global operator new, so it gets an executable of its own.
wake_unit_test(model_alloc_test SOURCES model/allocation_test.cpp LIBS wake::model)

wake_unit_test(model_purity_test SOURCES model/purity_test.cpp LIBS wake::model)

wake_unit_test(config_test SOURCES config/loaders_test.cpp config/modbus_map_test.cpp
               config/toml_reader_test.cpp LIBS wake::config)

wake_unit_test(uri_test SOURCES uri/uri_test.cpp LIBS wake::uri)

add_subdirectory(common)
add_subdirectory(metrics)
add_subdirectory(version)
add_subdirectory(codec)
add_subdirectory(track)
add_subdirectory(stream)
add_subdirectory(client)
add_subdirectory(dds)
if(WAKE_BUILD_RENDER)
    add_subdirectory(render)
endif()
add_subdirectory(daemon)
add_subdirectory(ingest)
add_subdirectory(net)
