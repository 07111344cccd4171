# wake::metrics: metric families, their samples and the Prometheus text exposition, so that each
# component (a source kind, an output kind, the tracker, the fleet, the tick) declares and
# fills its own families and the daemon only serves the text. Pure: the standard library alone,
# so the pure modules below the daemon may report through it.
add_library(wake_metrics registry.cpp)
add_library(wake::metrics ALIAS wake_metrics)
wake_module_include_root(wake_metrics metrics)
wake_target_defaults(wake_metrics)
