#include "model/sinks.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace smc::model {

std::string sample_csv_header() {
  std::string h;
  for (const auto& c : kSampleColumns) {
    if (!h.empty()) h += ',';
    h += std::string(c.name) + " [" + c.unit + "]";
  }
  return h + ",flags [-]";
}

CsvSink::CsvSink(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) {
    error_ = "cannot write '" + path + "': " + std::strerror(errno);
    return;
  }
  const std::string h = sample_csv_header() + "\n";
  std::fputs(h.c_str(), f_);
}

CsvSink::~CsvSink() {
  if (f_) std::fclose(f_);
}

void CsvSink::on_sample(const Sample& s) {
  if (!f_) return;
  char buf[48];
  for (const auto& c : kSampleColumns) {
    std::snprintf(buf, sizeof buf, "%.9g,", s.*(c.field));
    std::fputs(buf, f_);
  }
  std::fprintf(f_, "%u\n", s.flags);
  if (s.t_s - last_flush_t_ >= 1.0) {
    std::fflush(f_);
    last_flush_t_ = s.t_s;
  }
}

void CsvSink::finish() {
  if (!f_) return;
  // On disk before the run's report says it finished (smc-sim run writes run.json after this).
  if (std::fflush(f_) != 0 || std::ferror(f_) || ::fsync(fileno(f_)) != 0)
    error_ = "writing '" + path_ + "' failed: " + std::strerror(errno);
}

}  // namespace smc::model
