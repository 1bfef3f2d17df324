#include "app/link_pil.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/pil_client.h"
#include "io/csv.h"
#include "model/metrics.h"
#include "model/sinks.h"

namespace smc::app {

namespace {

// The samples the comparison reads, and the metrics, of one run.
class Capture final : public model::SampleSink {
 public:
  void on_sample(const model::Sample& s) override {
    t.push_back(s.t_s);
    theta.push_back(s.theta_true_rad);
    i_ref.push_back(s.i_qse_ref_A);
    metrics.on_sample(s);
  }
  void finish() override { metrics.finish(); }
  std::vector<double> t, theta, i_ref;
  model::MetricsSink metrics;
};

struct Result {
  bool ok = false;
  std::string error;
  double max_dtheta_rad = 0, max_di_A = 0;
  model::Metrics host, pil;
  long samples = 0;
  double rtt_median_us = 0, rtt_max_us = 0, wall_s = 0;
};

Result compare(PilClient& client, const model::Scenario& s, const std::string& csv) {
  Result r;
  Capture host;
  model::ClosedLoop ref(s);
  ref.run(host);
  if (!client.start(s)) {
    r.error = client.error();
    return r;
  }
  Capture pil;
  model::ClosedLoop loop(s);
  loop.set_remote_drive(&client);
  const auto t0 = std::chrono::steady_clock::now();
  const auto outcome = loop.run(pil);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  client.stop();
  if (outcome.end != model::RunOutcome::End::completed) {
    r.error = outcome.fault ? outcome.fault->message : "the PIL run did not complete";
    return r;
  }
  const std::size_t n = std::min(host.t.size(), pil.t.size());
  for (std::size_t k = 0; k < n; ++k) {
    r.max_dtheta_rad = std::max(r.max_dtheta_rad, std::abs(pil.theta[k] - host.theta[k]));
    r.max_di_A = std::max(r.max_di_A, std::abs(pil.i_ref[k] - host.i_ref[k]));
  }
  r.samples = static_cast<long>(n);
  r.host = host.metrics.metrics();
  r.pil = pil.metrics.metrics();
  std::vector<float> rtt = client.rtt_us();
  if (!rtt.empty()) {
    std::nth_element(rtt.begin(), rtt.begin() + static_cast<long>(rtt.size() / 2), rtt.end());
    r.rtt_median_us = rtt[rtt.size() / 2];
    r.rtt_max_us = *std::max_element(rtt.begin(), rtt.end());
  }
  if (!csv.empty()) {
    if (std::FILE* f = std::fopen(csv.c_str(), "w")) {
      std::string text;
      io::CsvWriter w(text);
      for (const char* name :
           {"t [s]", "theta_host [rad]", "theta_pil [rad]", "i_qse_ref_host [A]", "i_qse_ref_pil [A]"})
        w.field(name);
      w.end_row();
      for (std::size_t k = 0; k < n; ++k) {
        for (const double v : {host.t[k], host.theta[k], pil.theta[k], host.i_ref[k], pil.i_ref[k]})
          w.number(v, 9);
        w.end_row();
      }
      std::fwrite(text.data(), 1, text.size(), f);
      std::fclose(f);
    }
  }
  r.ok = host.t.size() == pil.t.size();
  if (!r.ok)
    r.error = "the PIL run has " + std::to_string(pil.t.size()) + " samples, the host's " +
              std::to_string(host.t.size());
  return r;
}

}  // namespace

int run_pil(const PilArgs& a) {
  std::vector<model::Scenario> runs;
  if (a.paper) {
    for (const auto& c : control::kControllers)
      if (c.paper) runs.push_back(model::paper_scenario(c.kind));
  } else {
    auto s = resolve_scenario(a.scenario);
    if (!s) return 2;
    runs.push_back(*s);
  }
  for (auto& s : runs) {
    if (a.duration_s > 0) s.sim.duration_s = a.duration_s;
    if (const auto errors = model::validate_scenario(s); !errors.empty()) {
      for (const auto& e : errors) std::fprintf(stderr, "error: %s\n", e.c_str());
      return 2;
    }
  }
  if (!a.out.empty()) std::filesystem::create_directories(a.out);
  PilClient client;
  if (!client.open(a.endpoint)) {
    std::fprintf(stderr, "smc-link: %s\n", client.error().c_str());
    return 1;
  }
  int code = 0;
  std::printf("%-8s %8s %12s %12s %14s %14s %12s %12s %10s\n", "ctrl", "samples", "max|dth|rad", "max|di*|A",
              "th_err_max h", "th_err_max pil", "d th_err_rms", "d i*_max A", "rtt_us");
  for (const auto& s : runs) {
    const std::string name = control::controller_name(s.controller);
    const std::string csv = a.out.empty() ? std::string() : a.out + "/pil-" + name + ".csv";
    const Result r = compare(client, s, csv);
    if (!r.ok) {
      std::fprintf(stderr, "smc-link: %s: %s\n", name.c_str(), r.error.c_str());
      code = 1;
      continue;
    }
    std::printf("%-8s %8ld %12.3e %12.3e %14.6f %14.6f %12.3e %12.3e %10.0f\n", name.c_str(), r.samples,
                r.max_dtheta_rad, r.max_di_A, r.host.theta_err_max_rad, r.pil.theta_err_max_rad,
                r.pil.theta_err_rms_rad - r.host.theta_err_rms_rad,
                r.pil.i_qse_ref_max_A - r.host.i_qse_ref_max_A, static_cast<double>(r.rtt_median_us));
    std::fflush(stdout);
    std::fprintf(stderr, "smc-link: %s: %ld steps in %.1f s (round trip median %.0f us, max %.0f us); %s\n",
                 name.c_str(), static_cast<long>(client.steps()), r.wall_s, r.rtt_median_us, r.rtt_max_us,
                 client.target_hello().firmware_id.c_str());
  }
  return code;
}

}  // namespace smc::app
