// The strict TOML reader records its first problem instead of stopping there: these cases pin
// down what that promises its callers (loaders, the daemon's configuration, the source kinds),
// which return that problem as it is: a read after a problem neither reads nor writes, the first
// problem wins over every later one and over unknown keys, a nested table's problem is its
// parent's, and fail() returns exactly what it records.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "config/toml_reader.hpp"

namespace wake::config {
namespace {

/// What the reads of a case wrote, as one line to compare: untouched values keep these.
struct Seen {
    double a = -1.0;
    std::string b = "unset";
    std::uint32_t c = 99;
    bool on = false;
    int mode = -1;
    double x = -1.0;
    int callbacks = 0;  ///< times a table() callback ran

    [[nodiscard]] std::string line() const {
        return "a=" + std::to_string(a) + " b=" + b + " c=" + std::to_string(c) +
               " on=" + (on ? "true" : "false") + " mode=" + std::to_string(mode) +
               " x=" + std::to_string(x) + " callbacks=" + std::to_string(callbacks);
    }
};

/// The sub-table `[sub]`: x a number in [0, 10], nothing else.
SetupResult<> read_sub(const toml::table& t, const std::string& path, Seen& seen) {
    ++seen.callbacks;
    return TableReader{t, "t.toml", path}.number("x", seen.x, 0.0, 10.0).finish();
}

/// Every kind of read once, in the order the cases' files are written.
SetupResult<> read_all(TableReader& r, Seen& seen) {
    return r.number("a", seen.a, 0.0, 10.0)
        .text("b", seen.b)
        .count("c", seen.c, 0, 5)
        .flag("on", seen.on)
        .choice("mode", {"slow", "fast"}, [&](std::size_t i) { seen.mode = static_cast<int>(i); })
        .table("sub",
               [&](const toml::table& t, const std::string& p) { return read_sub(t, p, seen); })
        .finish();
}

struct Case {
    const char* legend;
    const char* toml;
    std::function<SetupResult<>(TableReader&, Seen&)> read;
    std::string problem;  ///< the whole message; empty: no problem
    std::string seen;     ///< Seen::line() after the reads
};

TEST(TableReader, RecordsTheFirstProblemAndReadsNothingAfterIt) {
    const std::string untouched = Seen{}.line();
    const Case cases[] = {
        {"every read well: each value written, no problem",
         "a = 2\nb = \"bee\"\nc = 3\non = true\nmode = \"fast\"\n[sub]\nx = 4\n", read_all, "",
         "a=2.000000 b=bee c=3 on=true mode=1 x=4.000000 callbacks=1"},
        {"a wrong type stops the chain: no later read writes its value",
         "a = \"two\"\nb = \"bee\"\nc = 3\non = true\nmode = \"fast\"\n[sub]\nx = 4\n", read_all,
         "t.toml:1: a: expected a number", untouched},
        {"a value out of range stops the chain the same way", "a = 11\nb = \"bee\"\nc = 3\n",
         read_all, "t.toml:1: a: value 11 outside [0, 10]", untouched},
        {"the first problem wins over later ones (b and c are wrong too)", "b = 1\nc = 9\non = 3\n",
         read_all, "t.toml:1: b: expected a string", untouched},
        {"a problem in the middle keeps what came before it",
         "a = 1\nb = \"bee\"\nc = 9\non = true\nmode = \"fast\"\n", read_all,
         "t.toml:3: c: value 9 outside [0, 5]",
         "a=1.000000 b=bee c=99 on=false mode=-1 x=-1.000000 callbacks=0"},
        {"a choice after a problem neither checks its value nor sets it",
         "on = 1\nmode = \"never\"\n", read_all, "t.toml:1: on: expected true or false", untouched},
        {"a choice's own problem names the allowed values", "mode = \"never\"\n", read_all,
         "t.toml:1: mode: \"never\" is not one of slow, fast", untouched},
        {"a table() callback does not run after a problem", "a = \"two\"\n[sub]\nx = 4\n", read_all,
         "t.toml:1: a: expected a number", untouched},
        {"a nested table's problem is the parent's, with the nested path",
         "a = 1\n[sub]\nx = \"four\"\n", read_all, "t.toml:3: sub.x: expected a number",
         "a=1.000000 b=unset c=99 on=false mode=-1 x=-1.000000 callbacks=1"},
        {"a nested table's unknown key is the parent's problem", "[sub]\nx = 4\ny = 5\n", read_all,
         "t.toml:3: sub.y: unknown key",
         "a=-1.000000 b=unset c=99 on=false mode=-1 x=4.000000 callbacks=1"},
        {"a read after a nested table's problem does nothing", "a = 1\n[sub]\nx = 40\n",
         [](TableReader& r, Seen& seen) {
             return r
                 .table("sub", [&](const toml::table& t,
                                   const std::string& p) { return read_sub(t, p, seen); })
                 .number("a", seen.a, 0.0, 10.0)
                 .finish();
         },
         "t.toml:3: sub.x: value 40 outside [0, 10]",
         "a=-1.000000 b=unset c=99 on=false mode=-1 x=-1.000000 callbacks=1"},
        {"a key that is not a table where a table is read", "sub = 3\n", read_all,
         "t.toml:1: sub: expected a table", untouched},
        {"finish() names the first key nobody asked for", "a = 1\nstray = 2\n", read_all,
         "t.toml:2: stray: unknown key",
         "a=1.000000 b=unset c=99 on=false mode=-1 x=-1.000000 callbacks=0"},
        {"a recorded problem wins over an unknown key written before it",
         "stray = 2\na = \"two\"\n", read_all, "t.toml:2: a: expected a number", untouched},
        {"known() marks a key read elsewhere: no unknown key", "a = 1\nelsewhere = 2\n",
         [](TableReader& r, Seen& seen) {
             return r.known("elsewhere").number("a", seen.a, 0.0, 10.0).finish();
         },
         "", "a=1.000000 b=unset c=99 on=false mode=-1 x=-1.000000 callbacks=0"},
        {"fail() after clean reads: the caller's problem at the key's line", "a = 1\nb = \"bee\"\n",
         [](TableReader& r, Seen& seen) -> SetupResult<> {
             if (SetupResult<> done = read_all(r, seen); !done) return done;
             return r.fail("b", "must not be bee");
         },
         "t.toml:2: b: must not be bee",
         "a=1.000000 b=bee c=99 on=false mode=-1 x=-1.000000 callbacks=0"},
        {"fail() after a recorded problem returns the first one, not its own", "a = \"two\"\n",
         [](TableReader& r, Seen& seen) -> SetupResult<> {
             r.number("a", seen.a, 0.0, 10.0);
             return r.fail("b", "a later problem");
         },
         "t.toml:1: a: expected a number", untouched},
        {"a read after fail() does nothing, and finish() returns fail()'s problem",
         "a = 1\nb = \"bee\"\n",
         [](TableReader& r, Seen& seen) {
             (void)r.fail("a", "refused");
             return r.number("a", seen.a, 0.0, 10.0).text("b", seen.b).finish();
         },
         "t.toml:1: a: refused", untouched},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const toml::table doc = toml::parse(std::string_view{c.toml}, std::string_view{"t.toml"});
        TableReader r{doc, "t.toml", ""};
        Seen seen;
        const SetupResult<> got = c.read(r, seen);
        if (c.problem.empty()) {
            EXPECT_TRUE(got) << got.error().message;
            EXPECT_FALSE(r.failed());
        } else {
            ASSERT_FALSE(got);
            EXPECT_EQ(got.error().message, c.problem);
            EXPECT_EQ(got.error().kind, SetupError::Kind::invalid);
            // What the caller returned is what the reader holds: a later look sees the same.
            ASSERT_TRUE(r.failed());
            const SetupResult<> held = r.status();
            ASSERT_FALSE(held);
            EXPECT_EQ(held.error().message, c.problem);
        }
        EXPECT_EQ(seen.line(), c.seen);
    }
}

TEST(TableReader, FailReturnsWhatItRecords) {
    const toml::table doc =
        toml::parse(std::string_view{"[outer]\nspeed = 3\n"}, std::string_view{"t.toml"});
    TableReader r{*doc["outer"].as_table(), "t.toml", "outer"};
    EXPECT_TRUE(r.status());
    const SetupError first = r.fail("speed", "too slow");
    EXPECT_EQ(first.message, "t.toml:2: outer.speed: too slow");
    EXPECT_EQ(first.kind, SetupError::Kind::invalid);
    const SetupError second = r.fail("speed", "too fast");
    EXPECT_EQ(second.message, first.message) << "the first problem stays";
    const SetupResult<> finished = r.finish();
    ASSERT_FALSE(finished);
    EXPECT_EQ(finished.error().message, first.message);
}

}  // namespace
}  // namespace wake::config
