#pragma once
// Sample sinks: a recorder (in memory), a CSV writer (incremental, flushed every second of
// simulated time so a crash loses little), and a fan-out to several sinks.
#include <cstdio>
#include <string>
#include <vector>

#include "model/sample.h"

namespace smc::model {

class RecorderSink : public SampleSink {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

class FanOutSink : public SampleSink {
 public:
  explicit FanOutSink(std::vector<SampleSink*> sinks) : sinks_(std::move(sinks)) {}
  void on_sample(const Sample& s) override {
    for (auto* k : sinks_) k->on_sample(s);
  }
  void finish() override {
    for (auto* k : sinks_) k->finish();
  }

 private:
  std::vector<SampleSink*> sinks_;
};

/// Writes "t [s],theta_ref [rad],..." then one row per sample. error() is empty while all is well.
class CsvSink : public SampleSink {
 public:
  explicit CsvSink(const std::string& path);
  ~CsvSink() override;
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;
  void on_sample(const Sample& s) override;
  void finish() override;
  const std::string& error() const { return error_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::string error_;
  double last_flush_t_ = -1e300;
  std::string row_;  // on_sample()'s text, reused
};

/// The CSV header line (no newline) shared by every writer of samples.
std::string sample_csv_header();

}  // namespace smc::model
