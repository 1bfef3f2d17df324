#pragma once
// Durable file replacement for the command-line tools' reports (run.json, identified.json, ...).
#include <filesystem>
#include <string>

namespace smc::app {

/// Writes `text` to `path` so that `path` holds either its old content or all of `text`, also after
/// a crash or power cut (a temporary file, fsync, rename, fsync of the folder); returns an error
/// message or empty.
std::string write_file_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace smc::app
