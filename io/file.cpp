#include "io/file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace smc::io {

std::string quoted(std::string_view text) {
  std::string q = "'";
  q += text;
  q += '\'';
  return q;
}

namespace {
std::string quoted(const std::filesystem::path& p) {
  return smc::io::quoted(std::string_view(p.native()));
}
}  // namespace

std::string write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const auto fail = [&](const std::filesystem::path& p) {
    return "cannot write " + quoted(p) + ": " + std::strerror(errno);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail(tmp);
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string e = fail(tmp);
      ::close(fd);
      return e;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string e = fail(tmp);
    ::close(fd);
    return e;
  }
  if (::close(fd) != 0) return fail(tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail(path);
  // The rename itself is durable once the folder is synced.
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int dir = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return {};
}

bool read_file(const std::filesystem::path& path, std::string& out, std::string& error,
               std::uintmax_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = quoted(path) + " is a directory";
    return false;
  }
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > max_bytes) {
    error = quoted(path) + " is " + std::to_string(size) + " bytes; at most " + std::to_string(max_bytes) +
            " are read";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open " + quoted(path);
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    error = "cannot read " + quoted(path);
    return false;
  }
  out = std::move(ss).str();
  return true;
}

}  // namespace smc::io
