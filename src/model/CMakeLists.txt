# wake::model: the paper's emitters, vessels, particle store, RNG and clock. Pure: no sockets,
# files, threads, logging or GL (tests/unit/model/purity_test enforces the include list).
add_library(wake_model
    emitters.cpp
    fleet.cpp
    fleet_metrics.cpp
    particle_store.cpp
    scenario.cpp
    vessel.cpp
    track_history.cpp
    vessel_class.cpp)
add_library(wake::model ALIAS wake_model)
wake_module_include_root(wake_model model)
target_link_libraries(wake_model PUBLIC GeographicLib::GeographicLib PRIVATE wake::metrics)
wake_target_defaults(wake_model)
