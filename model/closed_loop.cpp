#include "model/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <vector>

#include "control/transforms.h"
#include "model/metrics.h"

namespace smc::model {

using control::real_t;

// The reference samples of the last few (reference, time base) pairs used on this thread (no locking:
// one cache per thread), kept while a run holds them. Runs of a sweep over gains or the plant, and the
// live workbench's re-runs, share one reference: it is evaluated once instead of in every run.
struct ReferenceSamples {
  control::ReferenceParams reference;
  real_t t_start_s, Tc_s;
  std::uint32_t n_pos;
  std::vector<control::ReferenceSample> samples;
};

namespace {

// Longer runs evaluate their reference per tick (a 2 s paper run has 10 001 samples, 240 kB).
constexpr long kMaxSharedReferenceSamples = 1L << 17;

bool same_reference(const control::ReferenceParams& a, const control::ReferenceParams& b) {
  for (const auto& f : control::reference_param_table())
    if (!(a.*f.field == b.*f.field)) return false;
  return true;
}

std::shared_ptr<const ReferenceSamples> shared_reference_samples(const control::DriveConfig& dc, long count) {
  if (count <= 0 || count > kMaxSharedReferenceSamples ||
      control::reference_kind(dc.reference) == control::ReferenceKind::table)  // the table is the run's
    return nullptr;
  const real_t Tc_s = control::drive_period_s(dc.drive);
  const std::uint32_t n_pos = control::drive_position_divider(dc.drive);
  thread_local std::vector<std::shared_ptr<ReferenceSamples>> recent;
  for (const auto& r : recent)
    if (r->t_start_s == dc.t_start_s && r->Tc_s == Tc_s && r->n_pos == n_pos &&
        r->samples.size() >= static_cast<std::size_t>(count) && same_reference(r->reference, dc.reference))
      return r;
  if (recent.size() >= 4) recent.erase(recent.begin());
  auto r = std::make_shared<ReferenceSamples>(ReferenceSamples{dc.reference, dc.t_start_s, Tc_s, n_pos, {}});
  r->samples.resize(static_cast<std::size_t>(count));
  control::fill_reference_samples(dc, r->samples.data(), static_cast<std::uint32_t>(count));
  recent.push_back(r);
  return r;
}

}  // namespace

control::DriveConfig drive_config(const Scenario& s, const control::ReferenceTable* table,
                                  std::uint32_t watchdog_ticks, std::uint32_t ramp_ticks,
                                  const control::DriveLimits& limits) {
  control::DriveConfig dc;
  dc.drive = effective_drive(s);
  dc.kind = s.controller;
  dc.gains = s.gains;
  dc.reference = s.reference;
  dc.table = table;
  dc.t_start_s = static_cast<real_t>(start_time_s(s));
  dc.measurement_delay_ticks = static_cast<std::uint32_t>(std::lround(s.sim.measurement_delay_ticks));
  dc.prefluxed = s.sim.initially_fluxed != 0.0;
  dc.watchdog_ticks = watchdog_ticks;
  dc.ramp_ticks = ramp_ticks;
  dc.limits = limits;
  dc.ident = s.ident;
  dc.excite = s.excite;
  return dc;
}

ClosedLoop::ClosedLoop(const Scenario& scenario, std::uint32_t watchdog_ticks, std::uint32_t ramp_ticks,
                       const control::DriveLimits& limits)
    : sc_(scenario),
      pc_(plant_constants<double>(sc_.plant, sc_.load.J_added_kg_m2)),
      encoder_(sc_.sensors),
      current_noise_(sc_.sensors),
      t_start_s_(start_time_s(sc_)) {
  pc_.params = &sc_.plant;  // the copy owned here
  const control::DriveParams drive = effective_drive(sc_);
  Tc_s_ = 1.0 / static_cast<double>(drive.f_current_Hz);
  n_pos_ = std::lround(static_cast<double>(drive.position_divider));
  n_out_ = n_pos_ * std::lround(sc_.sim.output_divider);
  fric_ = friction_coefficients<double>(sc_.plant);
  T_pos_s_ = Tc_s_ * static_cast<double>(n_pos_);
  ideal_current_sensors_ = sc_.sensors.adc_bits == 0.0 && sc_.sensors.current_offset_A == 0.0 &&
                           sc_.sensors.current_offset_a_A == 0.0 && sc_.sensors.current_offset_b_A == 0.0 &&
                           !current_noise_.active();
  enc_scale_ = encoder_reading_scale(sc_.sensors, static_cast<double>(drive.encoder_lines));
  wiring_sign_ = control::param_enum(sc_.inverter.motor_phase_order, control::PhaseOrder::abc) ==
                         control::PhaseOrder::acb
                     ? -1.0
                     : 1.0;
  // The ideal encoder without a filter reads the shaft as it is (Encoder::sample returns exactly
  // that); the paper scenario's case, taken without the call.
  ideal_encoder_ = sc_.sensors.encoder_lines == 0.0 && sc_.sensors.speed_filter_Hz == 0.0;
  ticks_total_ = std::lround((sc_.sim.duration_s - t_start_s_) / Tc_s_);
  if (plant_integration(sc_.sim) == PlantIntegration::exact &&
      inverter_mode(sc_.inverter) != InverterMode::pwm)
    exp_ = std::make_unique<ExpStepper>(sc_.plant, Tc_s_);
  if (sc_.reference_table) table_view_ = sc_.reference_table->view();
  delay_ticks_ = std::lround(sc_.sim.computation_delay_ticks);
  load_active_ = load_has_torque(sc_.load);
  inverter_mode_ = inverter_mode(sc_.inverter);
  v_limit_V_ = linear_limit_V(Modulation::space_vector, sc_.inverter.V_dc_V);

  control::DriveConfig dc =
      drive_config(sc_, sc_.reference_table ? &table_view_ : nullptr, watchdog_ticks, ramp_ticks, limits);
  reference_ = shared_reference_samples(dc, (ticks_total_ + n_pos_ - 1) / n_pos_);
  if (reference_) {
    dc.reference_samples = reference_->samples.data();
    dc.reference_sample_count = static_cast<std::uint32_t>(reference_->samples.size());
  }
  drive_.configure(dc);
  plain_ =
      drive_.plain() && enc_scale_ == 1.0 && wiring_sign_ == 1.0 && ideal_encoder_ && ideal_current_sensors_;
  if (dc.prefluxed) {
    // At rest with the rotor flux built up along theta_e = 0: i_s = i*_dse, i_r = 0, i_m = i_s is an
    // exact steady state of eq. 1 at zero speed (the drive holds the matching resistive drop).
    x_.i.i_ds_A = static_cast<double>(drive.i_dse_ref_A);
    settle_magnetising(x_);
  }
  if (exp_) {
    exp_factors_ = exp_->factors(pc_);
    T_e_N_m_ = air_gap_torque_N_m(pc_.machine, x_.i);
  }
}

template <bool kPlain>
void ClosedLoop::advance_plant(const control::DQ<double>& v_cmd, double T_load_N_m, double T_fric_N_m) {
  PlantInput<double> u{0.0, 0.0, T_load_N_m};
  if (inverter_mode_ != InverterMode::pwm) {
    if (inverter_mode_ == InverterMode::average) [[likely]] {
      const auto avg = average_inverter_within(v_cmd, v_limit_V_);
      inverter_saturated_ = avg.saturated;
      u.v_ds_V = avg.v_V.d;
      u.v_qs_V = kPlain ? avg.v_V.q : wiring_sign_ * avg.v_V.q;
    } else {
      // The inverter's output currents: the motor's with its b and c swapped when wired acb.
      const auto i_abc =
          control::inverse_clarke(control::DQ<double>{x_.i.i_ds_A, wiring_sign_ * x_.i.i_qs_A});
      const auto avg = pwm_average_inverter(sc_.inverter, v_cmd, i_abc);
      inverter_saturated_ = avg.saturated;
      u.v_ds_V = avg.v_V.d;
      u.v_qs_V = wiring_sign_ * avg.v_V.q;
    }
    if (exp_) {
      exp_->step(x_, pc_, exp_factors_, u, T_fric_N_m, T_e_N_m_);
      return;
    }
    const auto f = [&](double, const PlantState<double>& y) { return plant_derivative(pc_, y, u); };
    const long n = std::max(1L, std::lround(std::ceil(Tc_s_ / sc_.sim.rk4_step_s - 1e-9)));
    const double h = Tc_s_ / static_cast<double>(n);
    for (long k = 0; k < n; ++k) x_ = rk4_step(f, 0.0, x_, h);
    return;
  }
  // PWM: constant-voltage segments of one carrier period, each integrated with RK4.
  const auto i_abc = control::inverse_clarke(control::DQ<double>{x_.i.i_ds_A, wiring_sign_ * x_.i.i_qs_A});
  const PwmPeriod period = pwm_period(sc_.inverter, v_cmd, i_abc);
  inverter_saturated_ = period.saturated;
  double t0 = 0.0;
  for (const auto& seg : period.used()) {
    const double dt = seg.t_end_s - t0;
    t0 = seg.t_end_s;
    if (dt <= 0.0) continue;
    u.v_ds_V = seg.v_ds_V;
    u.v_qs_V = wiring_sign_ * seg.v_qs_V;
    const auto f = [&](double, const PlantState<double>& y) { return plant_derivative(pc_, y, u); };
    const long n = std::max(1L, std::lround(std::ceil(dt / sc_.sim.rk4_step_s - 1e-9)));
    const double h = dt / static_cast<double>(n);
    for (long k = 0; k < n; ++k) x_ = rk4_step(f, 0.0, x_, h);
  }
}

template <bool kRemote>
ClosedLoop::DriveView ClosedLoop::drive_view() const {
  if constexpr (kRemote) {
    const auto& r = remote_out_;
    return {r.i_qse_ref_A, r.s_rad_per_s, r.i_qse_A,         r.i_dse_A,
            r.v_dse_V,     r.v_qse_V,     r.current_limited, r.voltage_limited};
  }
  const auto& pc = drive_.position_out();
  const auto& vc = drive_.current_loop();
  return {pc.i_qse_ref_A, pc.s_rad_per_s, vc.i_qse_A,   vc.i_dse_A,
          vc.v_dse_V,     vc.v_qse_V,     pc.saturated, vc.voltage_limited};
}

// flatten: the helpers of this file and the drive's tick (friction, the exact step, the sample) are
// inlined here, so no call in the middle of the tick spills its live values (fewer instructions).
// kRemote (processor-in-the-loop) is a template argument so the usual path pays nothing for it.
// Sink: SampleSink (whole samples) or MetricsSink (final: only the fields it reads, no Sample built).
template <bool kRemote, bool kPlain, class Sink>
[[gnu::flatten]] void ClosedLoop::tick(Sink& sink) {
  constexpr bool kMetrics = std::is_same_v<Sink, MetricsSink>;
  // The state at t: every step below but 4 reads it. With the one-tick computation delay the
  // plant's input is known at the start of the tick, so the plant moves on first: its dependency
  // chain (state -> next state, tick after tick) then overlaps with the drive and the sample,
  // which do not feed it this tick. The results are those of the order 1, 2, 3, 5, 4.
  const PlantState<double> x0 = x_;
  const bool sample_now = out_phase_ == 0;
  const bool inverter_saturated = inverter_saturated_;  // of the command applied since t
  // Friction at t, once: the sample reports it and the exact stepper integrates with it.
  const FrictionTerms<double> fr = (sample_now && !kMetrics) || exp_
                                       ? friction_terms(fric_, x0.omega_r_rad_per_s)
                                       : FrictionTerms<double>{};
  const double T_load =
      load_active_
          ? load_torque_N_m(sc_.load, sc_.load_profile ? &*sc_.load_profile : nullptr, time_s() + 0.5 * Tc_s_)
          : 0.0;
  // 3. Computation delay: with one tick, apply last tick's command and keep this one for the next.
  const bool delayed = delay_ticks_ != 0;
  if (delayed) advance_plant<kPlain>(command_V<kRemote>(), T_load, fr.total_N_m());  // 4.

  // 1. Sensors: the encoder on the drive's position ticks, the current sensors every tick.
  if (drive_.position_tick_due())
    enc_ = kPlain || ideal_encoder_ ? EncoderSample{x0.theta_r_rad, x0.omega_r_rad_per_s}
                                    : encoder_.sample(x0.theta_r_rad, x0.omega_r_rad_per_s, T_pos_s_);
  if (!kPlain && enc_scale_ != 1.0 && drive_.position_tick_due()) [[unlikely]] {
    enc_.theta_meas_rad *= enc_scale_;
    enc_.omega_meas_rad_per_s *= enc_scale_;
  }
  control::DQ<double> i_meas{x0.i.i_ds_A, kPlain ? x0.i.i_qs_A : wiring_sign_ * x0.i.i_qs_A};
  if (!kPlain && !ideal_current_sensors_) {
    auto abc = control::inverse_clarke(i_meas);
    if (current_noise_.active()) {
      abc.a += current_noise_.next_A();
      abc.b += current_noise_.next_A();
      abc.c += current_noise_.next_A();
    }
    i_meas = control::clarke(
        control::ABC<double>{measure_current_A(sc_.sensors, abc.a, sc_.sensors.current_offset_a_A),
                             measure_current_A(sc_.sensors, abc.b, sc_.sensors.current_offset_b_A),
                             measure_current_A(sc_.sensors, abc.c)});
  }
  // 2. The drive (its i*_qse from the source, when one is set).
  if (!kPlain && current_source_ && drive_.position_tick_due())
    drive_.command_current(static_cast<real_t>(current_source_->i_qse_ref_A(tick_ / n_pos_)));
  const control::DriveSensors readings{
      static_cast<real_t>(i_meas.d), static_cast<real_t>(i_meas.q), static_cast<real_t>(enc_.theta_meas_rad),
      static_cast<real_t>(enc_.omega_meas_rad_per_s), static_cast<real_t>(sc_.inverter.V_dc_V)};
  drive_.tick<kPlain>(readings);
  if constexpr (kRemote) {
    std::string why;
    if (!remote_->step(readings, remote_out_, why)) {
      outcome_.end = RunOutcome::End::stopped;
      outcome_.fault = SimFault{time_s(), "remote drive", 0.0, why};
      done_ = true;
    }
  }
  if (!delayed) advance_plant<kPlain>(command_V<kRemote>(), T_load, fr.total_N_m());  // 4. without the delay

  // 5. The sample describes the instant t (before the plant moved on).
  if (sample_now) {
    const double t = time_s();  // only here (and for a load or a remote drive): not every tick
    const DriveView dv = drive_view<kRemote>();
    const auto& ref = drive_.reference();
    if constexpr (kMetrics) {
      const double e_theta = drive_.theta_meas_rad() - ref.theta_rad;
      const double e_omega = drive_.omega_meas_rad_per_s() - ref.omega_rad_per_s;
      if (std::isfinite(e_theta) && std::isfinite(e_omega) && std::isfinite(dv.i_qse_ref_A) &&
          std::isfinite(dv.s_rad_per_s)) [[likely]]
        sink.add(t, e_theta, e_omega, dv.i_qse_ref_A, dv.s_rad_per_s,
                 sample_flags(dv, inverter_saturated, t));
      else
        note_nonfinite(t, {{"theta_err", e_theta},
                           {"omega_err", e_omega},
                           {"i_qse_ref", dv.i_qse_ref_A},
                           {"s", dv.s_rad_per_s}});
    } else {
      emit_sample(sink, t, x0, fr, dv, inverter_saturated);
    }
  }
  ++tick_;
  // A phase counter instead of tick_ % n: an integer division per tick is measurable here.
  if (++out_phase_ == n_out_) out_phase_ = 0;
}

void ClosedLoop::emit_sample(SampleSink& sink, double t, const PlantState<double>& x,
                             const FrictionTerms<double>& fr, const DriveView& dv, bool inverter_saturated) {
  const auto& ref = drive_.reference();
  const double theta = drive_.theta_meas_rad();
  const double omega = drive_.omega_meas_rad_per_s();
  const double psi_d = sc_.plant.L_lr_H * x.i.i_dr_A + sc_.plant.L_m_H * x.i.i_dm_A;
  const double psi_q = sc_.plant.L_lr_H * x.i.i_qr_A + sc_.plant.L_m_H * x.i.i_qm_A;
  // Every field is given (no zero fill first: a sample is built 5000 times a simulated second).
  const Sample s{
      .t_s = t,
      .theta_ref_rad = ref.theta_rad,
      .theta_rad = theta,
      .omega_ref_rad_per_s = ref.omega_rad_per_s,
      .omega_rad_per_s = omega,
      .theta_err_rad = theta - ref.theta_rad,
      .omega_err_rad_per_s = omega - ref.omega_rad_per_s,
      .i_qse_ref_A = dv.i_qse_ref_A,
      .i_qse_A = dv.i_qse_A,
      .i_dse_ref_A = drive_.i_dse_ref_A(),
      .i_dse_A = dv.i_dse_A,
      .s_rad_per_s = dv.s_rad_per_s,
      .T_e_N_m = air_gap_torque_N_m(pc_.machine, x.i),
      .T_fric_N_m = fr.total_N_m(),
      .T_visc_N_m = fr.viscous_N_m,
      .T_wind_N_m = fr.windage_N_m,
      .T_coul_N_m = fr.coulomb_N_m,
      .T_strib_N_m = fr.stribeck_N_m,
      .T_load_N_m = load_torque_N_m(sc_.load, sc_.load_profile ? &*sc_.load_profile : nullptr, t),
      .v_dse_V = dv.v_dse_V,
      .v_qse_V = dv.v_qse_V,
      .i_ds_A = x.i.i_ds_A,
      .i_qs_A = x.i.i_qs_A,
      .psi_r_Wb = std::sqrt(psi_d * psi_d + psi_q * psi_q),
      .theta_true_rad = x.theta_r_rad,
      .omega_true_rad_per_s = x.omega_r_rad_per_s,
      .flags = sample_flags(dv, inverter_saturated, t),
  };
  // No non-finite value reaches a sink: one sum over the fields tests them all (a NaN or an infinity
  // makes it non-finite; so would finite values near 1e308, which are a divergence too).
  double sum = 0.0;
  for (const auto& c : kSampleColumns) sum += s.*c.field;
  if (!std::isfinite(sum)) [[unlikely]] {
    const SampleColumn* worst = &kSampleColumns[0];  // the largest value, when the sum overflowed
    for (const auto& c : kSampleColumns) {
      if (!std::isfinite(s.*c.field)) return note_nonfinite(t, {{c.name, s.*c.field}});
      if (std::abs(s.*c.field) > std::abs(s.*worst->field)) worst = &c;
    }
    return note_nonfinite(t, {{worst->name, s.*worst->field}});
  }
  sink.on_sample(s);
}

void ClosedLoop::note_nonfinite(double t, std::initializer_list<std::pair<const char*, double>> values) {
  if (bad_field_) return;  // the first one is the cause
  // The first non-finite value, else (finite values whose sum overflowed) the first given.
  bad_field_ = values.begin()->first;
  bad_value_ = values.begin()->second;
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) {
      bad_field_ = name;
      bad_value_ = v;
      break;
    }
  bad_t_s_ = t;
}

SimFault ClosedLoop::nonfinite_fault() const {
  SimFault f;
  const auto& ref = drive_.reference();
  // The reference first: a non-finite reference is the cause of whatever follows from it.
  if (!std::isfinite(ref.theta_rad) || !std::isfinite(ref.omega_rad_per_s)) {
    f.t_s = time_s();
    f.variable = std::isfinite(ref.theta_rad) ? "omega_ref" : "theta_ref";
    f.value = std::isfinite(ref.theta_rad) ? ref.omega_rad_per_s : ref.theta_rad;
  } else {
    f.t_s = bad_t_s_;
    f.variable = bad_field_ ? bad_field_ : "sample";
    f.value = bad_value_;
  }
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "simulation diverged at t = %.6g s: %s = %g (%s; the reference and every sample must be "
                "finite)",
                f.t_s, f.variable.c_str(), f.value,
                std::isfinite(f.value) ? "the sample's values overflow" : "non-finite");
  f.message = buf;
  return f;
}

std::uint32_t ClosedLoop::sample_flags(const DriveView& dv, bool inverter_saturated, double t) {
  return (dv.current_limited ? kFlagCurrentLimited : 0u) | (dv.voltage_limited ? kFlagVoltageLimited : 0u) |
         (inverter_saturated ? kFlagInverterSaturated : 0u) | (t < 0.0 ? kFlagPreRoll : 0u);
}

// flatten: the tick is inlined into the loop too (no call, spill and reload of its live values per tick).
template <bool kRemote, bool kPlain, class Sink>
[[gnu::flatten]] bool ClosedLoop::run_ticks(long end, Sink& sink) {
  while (tick_ < end) {
    tick<kRemote, kPlain>(sink);
    if constexpr (kRemote)
      if (done_) return false;
    // Checked before every position tick (samples are built only there): nothing non-finite reaches
    // a sink, and a divergence is caught within one position period.
    if (!drive_.position_tick_due()) continue;
    // The reference of the last position tick and the samples built since (note_nonfinite()).
    const auto& ref = drive_.reference();
    if (bad_field_ || !std::isfinite(ref.theta_rad + ref.omega_rad_per_s)) [[unlikely]] {
      outcome_.end = RunOutcome::End::diverged;
      outcome_.fault = nonfinite_fault();
      return false;
    }
    if (!plant_state_plausible(x_))
      if (auto fault = check_plant_state(x_, time_s())) {
        outcome_.end = RunOutcome::End::diverged;
        outcome_.fault = fault;
        return false;
      }
    if (drive_.tripped()) {  // the zero-torque position tick was the last
      outcome_.end = RunOutcome::End::tripped;
      return false;
    }
  }
  return true;
}

template <class Sink>
bool ClosedLoop::advance_with(long n, Sink& sink) {
  if (done_) return false;
  const long end = tick_ + std::min(n * n_pos_, ticks_total_ - tick_);
  const bool going = remote_                      ? run_ticks<true, false>(end, sink)
                     : plain_ && !current_source_ ? run_ticks<false, true>(end, sink)
                                                  : run_ticks<false, false>(end, sink);
  if (!going) done_ = true;
  outcome_.t_end_s = time_s();
  outcome_.position_ticks = tick_ / n_pos_;
  if (tick_ >= ticks_total_) done_ = true;
  return !done_;
}

bool ClosedLoop::advance(long n, SampleSink& sink) {
  return advance_with(n, sink);
}
bool ClosedLoop::advance(long n, MetricsSink& metrics) {
  return advance_with(n, metrics);
}

template <class Sink>
RunOutcome ClosedLoop::run_with(Sink& sink, const std::atomic<bool>* stop) {
  if (!stop) {
    while (advance_with(1024, sink)) {
    }
  } else {
    while (advance_with(1, sink)) {
      if (stop->load(std::memory_order_relaxed)) {
        outcome_.end = RunOutcome::End::stopped;
        done_ = true;
        break;
      }
    }
  }
  sink.finish();
  return outcome_;
}

RunOutcome ClosedLoop::run(SampleSink& sink, const std::atomic<bool>* stop) {
  return run_with(sink, stop);
}
RunOutcome ClosedLoop::run(MetricsSink& metrics, const std::atomic<bool>* stop) {
  return run_with(metrics, stop);
}

}  // namespace smc::model
