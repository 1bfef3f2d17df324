#include "identify/validate.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "model/closed_loop.h"
#include "model/sensors.h"

namespace smc::identify {

namespace {

// theta and i_qse of the samples at the recording's rows (one sample per position tick).
class ValidationSink final : public model::SampleSink {
 public:
  explicit ValidationSink(const RecordedRun& r) : r_(r) {}
  void on_sample(const model::Sample& s) override {
    if (row_ < r_.rows() && r_.tick[row_] == k_) {
      theta.push_back(s.theta_rad);
      theta_ref.push_back(s.theta_ref_rad);
      i_qse.push_back(s.i_qse_A);
      ++row_;
    }
    ++k_;
  }
  std::vector<double> theta, theta_ref, i_qse;

 private:
  const RecordedRun& r_;
  std::size_t row_ = 0;
  long k_ = 0;
};

// The run as the drive ran it, on `plant`; the rows reached (fewer when it diverged: `why`).
ValidationSink simulate(const RecordedRun& run, const model::PlantParams& plant, std::string& why,
                        bool other_realisation = false) {
  model::Scenario s = run.scenario;
  s.plant = plant;
  if (other_realisation) {
    // The quantisation realised differently: the ADC's grid shifted by half a step (without an ADC,
    // the inertia changed by 1e-6, which no data see but a quantised loop turns into another run).
    // With noisy current sensors, another seed: the noise realised differently.
    if (s.sensors.current_noise_A > 0)
      s.sensors.noise_seed =
          s.sensors.noise_seed < 1.0 ? s.sensors.noise_seed + 1.0 : s.sensors.noise_seed - 1.0;
    else if (const double D = model::current_step_A(s.sensors); D > 0)
      s.sensors.current_offset_A += 0.5 * D;
    else
      s.plant.J_kg_m2 *= 1.0 + 1e-6;
  }
  const double T_pos =
      static_cast<double>(s.drive.position_divider) / static_cast<double>(s.drive.f_current_Hz);
  s.sim.duration_s = model::start_time_s(s) + (static_cast<double>(run.tick.back()) + 1.5) * T_pos;
  model::ClosedLoop loop(s);
  ValidationSink sink(run);
  loop.advance(run.tick.back() + 1, sink);
  if (loop.outcome().fault) why = loop.outcome().fault->message;
  return sink;
}

// RMS of sim - rec over the rows both have (finite).
double rms_difference(const std::vector<double>& sim, const std::vector<double>& rec) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < sim.size() && i < rec.size(); ++i)
    if (std::isfinite(sim[i]) && std::isfinite(rec[i])) {
      s += (sim[i] - rec[i]) * (sim[i] - rec[i]);
      ++n;
    }
  return n ? std::sqrt(s / static_cast<double>(n)) : std::nan("");
}

}  // namespace

std::variant<Validation, std::string> validate_run(
    const RecordedRun& run, const model::PlantParams& before, const model::PlantParams& after,
    const std::array<double, kFitChannelCount>& configured_sd) {
  if (!run.has[0] && !run.has[3])
    return std::variant<Validation, std::string>{run.name +
                                                 ": neither theta nor i_qse recorded: nothing to compare"};
  Validation v;
  v.recording = run.name;
  v.rows = run.rows();
  const NoiseModel noise = sensor_noise(run.scenario, configured_sd);
  std::string why_before, why_after;
  const ValidationSink b = simulate(run, before, why_before);
  const ValidationSink a = simulate(run, after, why_after);
  std::string why_floor;
  const ValidationSink f = simulate(run, after, why_floor, true);
  for (const auto& [which, why, n] :
       {std::tuple{"before", &why_before, b.theta.size()}, std::tuple{"after", &why_after, a.theta.size()}})
    if (!why->empty() || n != run.rows())
      v.notes.push_back(std::string("the simulation ") + which + " ended after " + std::to_string(n) +
                        " of " + std::to_string(run.rows()) + " rows" + (why->empty() ? "" : ": " + *why));
  const auto rms = [](const std::vector<double>& x) {
    return rms_difference(x, std::vector<double>(x.size()));
  };
  if (run.has[0]) {
    // The recording's theta_err = theta - theta_ref, with the reference the drive ran (the same in
    // both simulations, so the differences are theta's).
    std::vector<double> err(b.theta_ref.size());
    for (std::size_t i = 0; i < err.size(); ++i) err[i] = run.measured[0][i] - b.theta_ref[i];
    v.channels.push_back({"theta_err", rms_difference(b.theta, run.measured[0]),
                          rms_difference(a.theta, run.measured[0]), noise[0].sd,
                          rms_difference(f.theta, a.theta), rms(err)});
  }
  if (run.has[3])
    v.channels.push_back({"i_qse", rms_difference(b.i_qse, run.measured[3]),
                          rms_difference(a.i_qse, run.measured[3]), noise[3].sd,
                          rms_difference(f.i_qse, a.i_qse), rms(run.measured[3])});
  return std::variant<Validation, std::string>{std::move(v)};
}

std::string validation_json(const std::vector<Validation>& runs) {
  nlohmann::ordered_json o;
  o["format"] = "smc-workbench-validation";
  o["version"] = 1;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  const auto or_null = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; };
  for (const auto& v : runs) {
    nlohmann::ordered_json j;
    j["recording"] = v.recording;
    j["rows"] = v.rows;
    nlohmann::ordered_json ch = nlohmann::ordered_json::object();
    for (const auto& c : v.channels)
      ch[c.channel] = {{"rms_before", or_null(c.rms_before)},
                       {"rms_after", or_null(c.rms_after)},
                       {"noise_sd", c.noise_sd},
                       {"noise_floor", or_null(c.noise_floor)},
                       {"recorded_rms", or_null(c.recorded_rms)}};
    j["channels"] = ch;
    j["notes"] = v.notes;
    list.push_back(j);
  }
  o["runs"] = list;
  return o.dump(2) + "\n";
}

}  // namespace smc::identify
