// Which wake a binary is: the project's version and the `git describe` of the tree it was built
// from, for every executable's --version and the man pages help2man makes from it. A release
// tarball has no git: its binaries carry the project's version alone. Pure: the standard
// library alone.
#pragma once

#include <string>
#include <string_view>

namespace wake::version {

/// The project's version, as CMakeLists.txt's project() sets it: "0.1.0".
[[nodiscard]] std::string_view project() noexcept;

/// `git describe --always --dirty --tags` of the source tree when it was last built
/// ("v0.1.0-12-gabc1234", "37fdd7a-dirty"); empty where the tree is no git checkout.
[[nodiscard]] std::string_view git_describe() noexcept;

/// Both: "0.1.0 (git 37fdd7a-dirty)", or "0.1.0" where there is no git describe.
[[nodiscard]] std::string text();

/// What `program --version` prints: "waked 0.1.0 (git 37fdd7a-dirty)". help2man takes the
/// first word for the program's name and the rest for its version.
[[nodiscard]] std::string line(std::string_view program);

}  // namespace wake::version
