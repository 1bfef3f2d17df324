#pragma once
// Whole-file writes that survive a crash: write_file_atomic() leaves `path` holding either its old
// content or all of `text`, also after a power cut (a temporary file, fsync, rename, fsync of the
// folder). POSIX, std only.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace smc::io {

/// "'text'": a path or name quoted for a message (built by appending: GCC 12 warns falsely, -Wrestrict,
/// on "'" + a temporary string).
std::string quoted(std::string_view text);

/// Writes `text` to `path` atomically; returns an error message ("cannot write 'p': reason") or empty.
std::string write_file_atomic(const std::filesystem::path& path, const std::string& text);

/// The whole content of a file; false (and `error` says why) when it cannot be read or is larger than
/// max_bytes.
bool read_file(const std::filesystem::path& path, std::string& out, std::string& error,
               std::uintmax_t max_bytes = std::uintmax_t{1} << 32);

}  // namespace smc::io
