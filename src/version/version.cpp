// The version texts from the parts CMake gives: the project's version as a definition, the git
// describe from the source file git_describe.cmake writes at every build.
#include "version/version.hpp"

namespace wake::version {

namespace detail {
// Defined in the generated git_describe.cpp (build tree), the one file a new commit changes.
extern const char git_describe[];
}  // namespace detail

std::string_view project() noexcept {
    return WAKE_PROJECT_VERSION;
}

std::string_view git_describe() noexcept {
    return detail::git_describe;
}

std::string text() {
    std::string out{project()};
    if (const std::string_view git = git_describe(); !git.empty()) {
        out += " (git ";
        out += git;
        out += ')';
    }
    return out;
}

std::string line(std::string_view program) {
    std::string out{program};
    out += ' ';
    out += text();
    return out;
}

}  // namespace wake::version
