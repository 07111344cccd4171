// A picture or window size as the tools take it on the command line (`--size 1280x720`):
// wake-snapshot, wake-tap and wake-view read it the same way, so it is written once.
#pragma once

#include <charconv>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace wake::common {

struct PictureSize {
    int width = 0;
    int height = 0;
};

/// `WxH`, two decimal integers each in [16, max_side], and nothing else; none otherwise.
[[nodiscard]] inline std::optional<PictureSize> parse_picture_size(std::string_view text,
                                                                   int max_side) noexcept {
    const auto x = text.find('x');
    if (x == std::string_view::npos) return std::nullopt;
    const auto number = [](std::string_view s, int& out) {
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
        return ec == std::errc{} && end == s.data() + s.size() && !s.empty() && s[0] != '-';
    };
    PictureSize size;
    if (!number(text.substr(0, x), size.width) || !number(text.substr(x + 1), size.height)) {
        return std::nullopt;
    }
    if (size.width < 16 || size.height < 16 || size.width > max_side || size.height > max_side) {
        return std::nullopt;
    }
    return size;
}

/// What is wrong with `text` as a size, or "" if nothing: for a command line's validator.
[[nodiscard]] inline std::string picture_size_problem(std::string_view text, int max_side) {
    if (parse_picture_size(text, max_side)) return {};
    return "expected WxH, each 16.." + std::to_string(max_side);
}

}  // namespace wake::common
