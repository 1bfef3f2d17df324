#pragma once
// Files the command line writes whole (run.json, tune.json): a temporary file, fsync, rename, fsync of
// the folder, so that `path` holds either its old content or all of the new, also after a crash or a
// power cut.
#include <filesystem>
#include <string>

namespace smc::app {

/// Writes `text` to `path` atomically as above; returns an error message or empty.
std::string write_file_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace smc::app
