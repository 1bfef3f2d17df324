#pragma once
// A pass over JSON text (or CBOR bytes) that builds nothing (a SAX parse) and refuses what a DOM parse would
// either throw on or accept silently, naming where ("gains.hosm_W", "runs[2].scenario.sim"):
//   - syntax errors (the parser's own message: line, column and what was expected);
//   - a number beyond the range of a double (1e309): the DOM parser throws out_of_range for it;
//   - a key given twice in one object: a DOM parse keeps the last silently;
//   - nesting deeper than `max_depth` (copying and destroying a DOM recurse per level).
// Shared by the scenario reader (model/scenario_io.cpp) and the session reader (ui/session_io.cpp).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace smc::model {

inline constexpr std::size_t kJsonMaxDepth = 64;

/// The first problem of `text` as above, or nullopt when a DOM parse of it cannot fail. Never throws
/// (except std::bad_alloc).
std::optional<std::string> check_json_text(std::string_view text, std::size_t max_depth = kJsonMaxDepth);
/// The same for a CBOR document (RFC 8949, as nlohmann::json::to_cbor writes it; session files):
/// errors say "not valid CBOR (...)" and name the byte; a NaN or infinite number is refused too.
std::optional<std::string> check_cbor_bytes(std::string_view bytes, std::size_t max_depth = kJsonMaxDepth);

}  // namespace smc::model
