// `smc-sim dol` (direct-on-line start) and `smc-sim steady` (locked-rotor-speed steady state).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli.h"
#include "io/csv.h"
#include "model/experiments.h"

namespace smc::app {
namespace {

struct DolOptions {
  model::DolSettings dol;
  std::string out_csv;
  std::string method = "rk4";
  double step_us = 10.0;
  std::vector<std::string> sets;
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

bool parse_method(const std::string& name, model::Method& m) {
  if (name == "rk4")
    m = model::Method::rk4;
  else if (name == "heun")
    m = model::Method::heun;
  else
    return false;
  return true;
}

void add_integrator_options(CLI::App* cmd, std::string& method, double& step_us) {
  cmd->add_option("--method", method, "Integration method: rk4 or heun")
      ->check(CLI::IsMember({"rk4", "heun"}))
      ->capture_default_str();
  cmd->add_option("--step-us", step_us,
                  "Largest integration step [us]; RK4 is stable below ~21 us on the paper machine")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

void add_supply_options(CLI::App* cmd, model::SupplySettings& s) {
  cmd->add_option("--line-voltage", s.line_voltage_V_rms, "Line-to-line supply voltage [V rms]")
      ->check(CLI::Range(0.0, 2000.0))
      ->capture_default_str();
  cmd->add_option("--frequency", s.frequency_Hz, "Supply frequency [Hz]")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
}

void add_set_option(CLI::App* cmd, std::vector<std::string>& sets) {
  cmd->add_option(
      "--set", sets,
      "Override a plant parameter, key=value (repeatable); 'smc-sim params' lists keys, units, ranges");
}

// 6 significant digits (the summaries' precision); a non-finite value is null.
nlohmann::json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  double rounded = v;
  io::parse_finite(io::format_number(v, 6), rounded);
  return rounded;
}

int run_dol_command(DolOptions& o) {
  model::PlantParams p;
  if (!apply_plant_overrides(p, o.sets) || !report_invalid_plant(p)) return 2;
  if (!parse_method(o.method, o.dol.integrator.method)) return 2;
  o.dol.integrator.max_step_s = o.step_us * 1e-6;
  if (!(o.dol.duration_s > 0.0) || !(o.dol.output_interval_s > 0.0)) {
    std::cerr << "error: --duration and --output-interval-us must be positive\n";
    return 2;
  }
  std::unique_ptr<std::FILE, FileCloser> csv;
  if (!o.out_csv.empty()) {
    csv.reset(std::fopen(o.out_csv.c_str(), "w"));
    if (!csv) {
      std::cerr << "error: cannot write '" << o.out_csv << "': " << std::strerror(errno) << "\n";
      return 1;
    }
    std::string header;
    io::CsvWriter w(header);
    for (const char* name :
         {"t [s]", "i_ds [A]", "i_qs [A]", "i_dr [A]", "i_qr [A]", "i_dm [A]", "i_qm [A]", "i_a [A]",
          "i_b [A]", "i_c [A]", "omega_r [rad/s]", "theta_r [rad]", "T_e [N m]"})
      w.field(name);
    w.end_row();
    std::fputs(header.c_str(), csv.get());
  }
  model::DolSink sink;
  if (csv) {
    sink = [f = csv.get(), row = std::string()](const model::DolSample& s) mutable {
      const auto& i = s.x.i;
      row.clear();
      io::CsvWriter w(row);
      for (const double v : {s.t_s, i.i_ds_A, i.i_qs_A, i.i_dr_A, i.i_qr_A, i.i_dm_A, i.i_qm_A, s.i_a_A,
                             s.i_b_A, s.i_c_A, s.x.omega_r_rad_per_s, s.x.theta_r_rad, s.T_e_N_m})
        w.number(v, 9);
      w.end_row();
      std::fwrite(row.data(), 1, row.size(), f);
    };
  }
  const auto result = model::run_dol(p, o.dol, sink);
  if (csv && std::fflush(csv.get()) != 0) {
    std::cerr << "error: writing '" << o.out_csv << "' failed: " << std::strerror(errno) << "\n";
    return 1;
  }
  if (const auto* fault = std::get_if<model::SimFault>(&result)) {
    std::cerr << "error: " << fault->message << "\n";
    if (csv) std::cerr << "       samples up to the fault are in '" << o.out_csv << "'\n";
    return 3;
  }
  const auto& s = std::get<model::DolSummary>(result);
  nlohmann::ordered_json out;
  out["peak_torque_N_m"] = json_number(s.peak_torque_N_m);
  out["peak_current_A"] = json_number(s.peak_current_A);
  out["time_to_95pct_sync_s"] = s.time_to_95pct_sync_s ? json_number(*s.time_to_95pct_sync_s) : nullptr;
  out["final_speed_rad_per_s"] = json_number(s.final_speed_rad_per_s);
  out["synchronous_speed_rad_per_s"] = json_number(s.synchronous_speed_rad_per_s);
  out["simulated_s"] = json_number(s.simulated_s);
  std::cout << out.dump() << "\n";
  return 0;
}

struct SteadyOptions {
  model::SupplySettings supply;
  std::vector<double> slips{0.01, 0.02, 0.05};
  std::string method = "rk4";
  double step_us = 10.0;
  std::vector<std::string> sets;
};

int run_steady_command(const SteadyOptions& o) {
  model::PlantParams p;
  if (!apply_plant_overrides(p, o.sets) || !report_invalid_plant(p)) return 2;
  model::IntegratorSettings integ;
  if (!parse_method(o.method, integ.method)) return 2;
  integ.max_step_s = o.step_us * 1e-6;
  for (const double slip : o.slips) {
    const auto result = model::run_locked_steady_state(p, o.supply, slip, integ);
    if (const auto* fault = std::get_if<model::SimFault>(&result)) {
      std::cerr << "error: " << fault->message << "\n";
      return 3;
    }
    const auto& r = std::get<model::SteadyStateResult>(result);
    nlohmann::ordered_json out;
    out["slip"] = json_number(r.slip);
    out["omega_r_rad_per_s"] = json_number(r.omega_r_rad_per_s);
    out["torque_N_m"] = json_number(r.torque_N_m);
    out["stator_current_A_rms"] = json_number(r.stator_current_A_rms);
    out["input_power_W"] = json_number(r.input_power_W);
    out["core_loss_W"] = json_number(r.core_loss_W);
    out["power_factor"] = json_number(r.power_factor);
    std::cout << out.dump() << "\n";
  }
  return 0;
}

}  // namespace

void add_dol_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<DolOptions>();
  auto* cmd =
      app.add_subcommand("dol", "Direct-on-line start from a three-phase sinusoidal supply, machine at rest");
  add_supply_options(cmd, o->dol.supply);
  cmd->add_option("--duration", o->dol.duration_s, "Simulated time [s]")
      ->check(CLI::Range(1e-6, 3600.0))
      ->capture_default_str();
  cmd->add_option(
      "--out", o->out_csv,
      "CSV file: t, six d-q currents, phase currents, speed, position, torque (header has units)");
  cmd->add_option_function<double>(
         "--output-interval-us", [o](double us) { o->dol.output_interval_s = us * 1e-6; },
         "Interval between CSV rows [us] (default 100)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--load-torque", o->dol.load_torque_N_m, "Constant load torque [N m]")
      ->capture_default_str();
  cmd->add_option("--added-inertia", o->dol.J_added_kg_m2, "Inertia added by the load [kg m^2]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_integrator_options(cmd, o->method, o->step_us);
  add_set_option(cmd, o->sets);
  cmd->callback([o, &runner] { runner = [o] { return run_dol_command(*o); }; });
}

void add_steady_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<SteadyOptions>();
  auto* cmd =
      app.add_subcommand("steady", "Steady state at fixed slips (rotor speed held), one JSON line per slip");
  add_supply_options(cmd, o->supply);
  cmd->add_option("--slip", o->slips, "Slip(s), (speed_sync - speed)/speed_sync")
      ->check(CLI::Range(-1.0, 2.0))
      ->capture_default_str();
  add_integrator_options(cmd, o->method, o->step_us);
  add_set_option(cmd, o->sets);
  cmd->callback([o, &runner] { runner = [o] { return run_steady_command(*o); }; });
}

}  // namespace smc::app
