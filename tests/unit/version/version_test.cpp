// The version texts every --version prints: the project's version first, then the git describe
// in parentheses when there is one, as help2man reads them.
#include <gtest/gtest.h>

#include <string>

#include "version/version.hpp"

namespace {

TEST(Version, ProjectIsTheProjectsVersion) {
    EXPECT_EQ(wake::version::project(), WAKE_PROJECT_VERSION);
}

TEST(Version, TextIsTheProjectsVersionThenTheDescribe) {
    const std::string text = wake::version::text();
    const std::string_view git = wake::version::git_describe();
    if (git.empty()) {
        EXPECT_EQ(text, WAKE_PROJECT_VERSION);
    } else {
        EXPECT_EQ(text, std::string{WAKE_PROJECT_VERSION} + " (git " + std::string{git} + ")");
    }
}

TEST(Version, DescribeIsOneWord) {
    // help2man takes the first word of --version for the name and the rest for the version;
    // the describe is git's, a word with no spaces or line breaks.
    const std::string_view git = wake::version::git_describe();
    EXPECT_EQ(git.find_first_of(" \t\r\n"), std::string_view::npos) << git;
}

TEST(Version, LineIsTheProgramThenTheText) {
    EXPECT_EQ(wake::version::line("waked"), "waked " + wake::version::text());
    EXPECT_EQ(wake::version::line("wake-tap"), "wake-tap " + wake::version::text());
}

}  // namespace
