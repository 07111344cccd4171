// The viewer page's files (web/dist), built into waked: the page needs nothing else, from
// the network or the disk, and the daemon serves nothing else.
#pragma once

#include <span>
#include <string_view>

namespace wake::web {

struct Asset {
    std::string_view path;  ///< as requested: "/", "/assets/viewer.js"
    std::string_view content_type;
    std::string_view bytes;
};

/// Every file the web port serves, made at build time from web/dist (embed_assets.cmake).
[[nodiscard]] std::span<const Asset> assets() noexcept;

}  // namespace wake::web
