#include "model/sinks.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/csv.h"

namespace smc::model {

std::string sample_csv_header() {
  std::string h;
  io::CsvWriter w(h);
  for (const auto& c : kSampleColumns) w.field(std::string(c.name) + " [" + c.unit + "]");
  w.field("flags [-]");
  return h;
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
  row_.clear();
  io::CsvWriter w(row_);
  for (const auto& c : kSampleColumns) w.number(s.*(c.field), 9);
  w.integer(std::uint64_t{s.flags});
  w.end_row();
  std::fwrite(row_.data(), 1, row_.size(), f_);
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
