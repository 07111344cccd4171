# wake::track: the fleet tracker, observations in, vessel state out: merge rules by source
# priority, bad values rejected by reason, eviction. Pure: no sockets, Asio, protobuf, files,
# threads or logging (tests/unit/track/purity_test enforces the include list), so a replay
# tracks the same as the daemon.
add_library(wake_track tracker.cpp tracker_metrics.cpp)
add_library(wake::track ALIAS wake_track)
wake_module_include_root(wake_track track)
target_link_libraries(wake_track PUBLIC wake::model wake::codec PRIVATE wake::metrics)
wake_target_defaults(wake_track)
