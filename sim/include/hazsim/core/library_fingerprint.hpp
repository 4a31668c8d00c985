#pragma once
//! \file library_fingerprint.hpp
//! The SHA-256 of the libhazsim binary that is running. Results that are cheap to recompute (a
//! sweep, Table III) are keyed by it, so that any change of the code — committed or not, which a
//! git revision marked "-dirty" cannot tell apart — makes them stale, while the expensive caches
//! (the language cache, Table II) are keyed by explicit revision numbers of the code they depend on.

#include <string>

namespace hazsim {

//! Hash of the shared library file this function is in, computed once; "unknown" when the file
//! cannot be found or read (then nothing keyed by it is ever reused across processes wrongly:
//! the key is the same "unknown" only for builds that cannot locate themselves).
const std::string& library_fingerprint();

} // namespace hazsim
