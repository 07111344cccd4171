// A value or the reason there is none: the expected-style return of every decoder here.
//
// Decoders must never throw on bad input; common::Result is the tree's one expected-style type
// and the codec's reasons default to its Error, so `Result<Frame>` reads as it always has.
#pragma once

#include "common/result.hpp"

#include "codec/error.hpp"

namespace wake::codec {

template <class T, class E = Error>
using Result = common::Result<T, E>;

}  // namespace wake::codec
