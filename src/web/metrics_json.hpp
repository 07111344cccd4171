// The metrics families as JSON, for scripts (the web port's /api/metrics), and the sources'
// status drawn from them (/api/sources): read from the Prometheus text the registry writes, so
// that both say exactly what /metrics says.
#pragma once

#include <string>
#include <string_view>

namespace wake::web {

/// {"families":[{"name","type","help","samples":[{"name","labels":{…},"value"}]}]}; a value
/// that is not finite is null.
[[nodiscard]] std::string metrics_json(std::string_view prometheus_text);

/// {"sources":[{"uri","up","state","metrics":{family: value}}]}, a source per `source` label
/// in the order first seen; `up` from wake_source_up, `state` the wake_source_state whose
/// value is 1, `metrics` every other sample of that source without further labels.
[[nodiscard]] std::string sources_json(std::string_view prometheus_text);

}  // namespace wake::web
