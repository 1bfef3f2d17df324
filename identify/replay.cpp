#include "identify/replay.h"

#include <cmath>

#include "model/closed_loop.h"

namespace smc::identify {

namespace {

// The recorded i*_qse of each position tick: the row at or before it (held across gaps).
class RecordedCommand final : public model::CurrentCommandSource {
 public:
  explicit RecordedCommand(const RecordedRun& r) : r_(r) {}
  double i_qse_ref_A(long k) override {
    while (row_ + 1 < r_.rows() && r_.tick[row_ + 1] <= k) ++row_;
    return r_.i_qse_ref_A[row_];
  }

 private:
  const RecordedRun& r_;
  std::size_t row_ = 0;
};

// Keeps the fit channels of the samples at the recording's rows (one sample per position tick).
class RowSink final : public model::SampleSink {
 public:
  RowSink(const RecordedRun& r, ChannelData& out) : r_(r), out_(out) {
    for (auto& c : out_) {
      c.clear();
      c.reserve(r.rows());
    }
  }
  void on_sample(const model::Sample& s) override {
    if (row_ < r_.rows() && r_.tick[row_] == k_) {
      for (std::size_t c = 0; c < kFitChannelCount; ++c) out_[c].push_back(s.*kFitFields[c]);
      ++row_;
    }
    ++k_;
  }

 private:
  const RecordedRun& r_;
  ChannelData& out_;
  std::size_t row_ = 0;
  long k_ = 0;
};

}  // namespace

bool replay_run(const RecordedRun& run, const model::PlantParams& plant, ChannelData& out, std::string& why) {
  model::Scenario s = run.scenario;
  s.plant = plant;
  // The model predicts what the sensors measure, without their quantisation: to the fit that is
  // measurement noise, and a quantised output has no derivative with respect to the parameters.
  s.sensors.encoder_lines = 0.0;
  s.sensors.adc_bits = 0.0;
  s.sensors.current_noise_A = 0.0;
  const long ticks = run.tick.back() + 1;
  const double T_pos =
      static_cast<double>(s.drive.position_divider) / static_cast<double>(s.drive.f_current_Hz);
  s.sim.duration_s = model::start_time_s(s) + (static_cast<double>(ticks) + 0.5) * T_pos;
  model::ClosedLoop loop(s);
  RecordedCommand command(run);
  // i*_qse from the recording, also in an identification test (whose schedule still gives i*_dse):
  // the no_load test's speed loop acted on the recorded, quantised speed, which the replay does not have.
  loop.set_current_source(&command);
  RowSink sink(run, out);
  loop.advance(ticks, sink);
  if (loop.outcome().end == model::RunOutcome::End::diverged || out[0].size() != run.rows()) {
    why = loop.outcome().fault ? loop.outcome().fault->message
                               : "the replay ended after " + std::to_string(out[0].size()) + " of " +
                                     std::to_string(run.rows()) + " samples";
    return false;
  }
  return true;
}

}  // namespace smc::identify
