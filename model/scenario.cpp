#include "model/scenario.h"

#include <cmath>
#include <cstdio>

#include "model/plant_sim.h"

namespace smc::model {

#define SMC_SIM_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &SimParams::name},
namespace {
const FieldSpec<SimParams> kSimTable[] = {SMC_SIM_PARAMS(SMC_SIM_ROW)};

template <typename S, typename V>
void append(std::vector<std::string>& out, const char* group, std::span<const FieldSpec<S, V>> table,
            const S& s) {
  for (auto& e : validate_params(table, s)) out.push_back(std::string(group) + "." + e);
}
}  // namespace

std::span<const FieldSpec<SimParams>> sim_param_table() {
  return kSimTable;
}

Scenario paper_scenario(control::ControllerKind c, LoadCondition condition) {
  Scenario s;
  s.name = std::string("paper-") + control::controller_name(c);
  s.controller = c;
  s.load = load_preset(condition);
  return s;
}

std::vector<std::string> validate_scenario(const Scenario& s) {
  std::vector<std::string> e;
  for (auto& m : validate_plant(s.plant)) e.push_back("plant." + m);
  for (auto& m : validate_inverter(s.inverter)) e.push_back("inverter." + m);
  for (auto& m : validate_sensors(s.sensors)) e.push_back("sensors." + m);
  for (auto& m : validate_load(s.load, s.load_profile ? &*s.load_profile : nullptr)) e.push_back("load." + m);
  append(e, "drive", control::drive_param_table(), s.drive);
  append(e, "gains", control::controller_gain_table(), s.gains);
  append(e, "reference", control::reference_param_table(), s.reference);
  append(e, "sim", sim_param_table(), s.sim);
  append(e, "ident", control::ident_param_table(), s.ident);
  append(e, "excite", control::excite_param_table(), s.excite);
  if (e.empty()) {
    const double T_pos =
        static_cast<double>(s.drive.position_divider) / static_cast<double>(s.drive.f_current_Hz);
    if (const char* why = control::check_excite(s.excite, static_cast<control::real_t>(T_pos)); *why)
      e.emplace_back(why);
  }
  if (control::reference_kind(s.reference) == control::ReferenceKind::table && !s.reference_table)
    e.push_back("reference.ref_kind = table needs a reference table");
  // The exact stepper integrates one current-loop period; RK4 must divide it.
  const double Tc = 1.0 / static_cast<double>(s.drive.f_current_Hz);
  if (inverter_mode(s.inverter) != InverterMode::average &&
      std::abs(s.inverter.f_pwm_Hz - static_cast<double>(s.drive.f_current_Hz)) > 1e-9)
    e.push_back("inverter.f_pwm_Hz must equal drive.f_current_Hz (one regular-sampled PWM period per tick)");
  if (plant_integration(s.sim) == PlantIntegration::rk4 && s.sim.rk4_step_s > Tc)
    e.push_back("sim.rk4_step_s must not exceed the current-loop period");
  // Judged only when the rates and the duration are themselves valid (else they are reported above).
  const double rate = output_rate_Hz(s);
  const double samples = s.sim.duration_s * rate;
  if (e.empty() && std::isfinite(samples) && samples < kMinRunSamples) {
    char buf[400];
    std::snprintf(
        buf, sizeof buf,
        "too few output samples: %.3g, a run needs at least %g (sim.duration_s = %g s at %g samples/s "
        "= drive.f_current_Hz / drive.position_divider / sim.output_divider = %g / %g / %g): ",
        samples, kMinRunSamples, s.sim.duration_s, rate, static_cast<double>(s.drive.f_current_Hz),
        static_cast<double>(s.drive.position_divider), s.sim.output_divider);
    std::string msg = buf;
    const double max_divider = std::floor(s.sim.duration_s * static_cast<double>(s.drive.f_current_Hz) /
                                          static_cast<double>(s.drive.position_divider) / kMinRunSamples);
    if (max_divider >= 1.0) {
      std::snprintf(buf, sizeof buf, "sim.output_divider must be at most %g or ", max_divider);
      msg += buf;
    }
    std::snprintf(buf, sizeof buf, "sim.duration_s at least %g s", kMinRunSamples / rate);
    msg += buf;
    e.push_back(msg);
  }
  if (e.empty() && std::isfinite(samples) && samples > kMaxRunSamples) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "too many output samples: %.4g, a run may produce at most %g (sim.duration_s = %g s at %g "
                  "samples/s = drive.f_current_Hz / drive.position_divider / sim.output_divider = %g / %g / "
                  "%g): sim.output_divider must be at least %g or sim.duration_s at most %g s",
                  samples, kMaxRunSamples, s.sim.duration_s, rate, static_cast<double>(s.drive.f_current_Hz),
                  static_cast<double>(s.drive.position_divider), s.sim.output_divider,
                  std::ceil(s.sim.output_divider * samples / kMaxRunSamples), kMaxRunSamples / rate);
    e.push_back(buf);
  }
  return e;
}

double output_rate_Hz(const Scenario& s) {
  return static_cast<double>(s.drive.f_current_Hz) / static_cast<double>(s.drive.position_divider) /
         s.sim.output_divider;
}

control::DriveParams effective_drive(const Scenario& s) {
  control::DriveParams d = s.drive;
  if (s.sim.estimates_follow_plant != 0.0) {
    d.est_R_s_Ohm = static_cast<control::real_t>(s.plant.R_s_Ohm);
    d.est_L_ls_H = static_cast<control::real_t>(s.plant.L_ls_H);
    d.est_L_m_H = static_cast<control::real_t>(s.plant.L_m_H);
    d.est_L_lr_H = static_cast<control::real_t>(s.plant.L_lr_H);
    d.est_R_r_Ohm = static_cast<control::real_t>(effective_rotor_resistance_Ohm(s.plant));
    d.est_pole_pairs = static_cast<control::real_t>(s.plant.pole_pairs);
  }
  return d;
}

double start_time_s(const Scenario& s) {
  const bool dc = load_condition(s.load) == LoadCondition::dc_load;
  return dc ? std::min(0.0, s.load.ramp_start_s) : 0.0;
}

}  // namespace smc::model
