#include "app/target_backend.h"

#include "hardware/target/drive_fault.h"
#include "hardware/target/pil_step.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>

namespace smc::app {

namespace {

const model::SampleColumn* column(const char* name) {
  for (const auto& c : model::kSampleColumns)
    if (std::strcmp(c.name, name) == 0) return &c;
  return nullptr;
}

protocol::ParamId drive_id(const char* key) {
  protocol::ParamId id{};
  protocol::find_param(key, id);
  return id;
}

// The same value as the table would store (real_t), so a read-back of the fixed value compares equal.
bool same_real(double a, control::real_t b) {
  return static_cast<control::real_t>(a) == b;
}

}  // namespace

protocol::TelemetryHeader telemetry_channels() {
  protocol::TelemetryHeader h;
  h.channel_count = static_cast<std::uint8_t>(kTargetChannelCount);
  for (std::size_t c = 0; c < kTargetChannelCount; ++c) {
    const auto* col = column(kTargetChannels[c]);
    h.channels[c].name.assign(col->name);
    h.channels[c].unit.assign(col->unit);
    h.channels[c].scale = 1.0f;
  }
  return h;
}

void sample_to_channels(const model::Sample& s, std::span<float> out) {
  // Resolved once: the column table is the single definition of names and fields.
  static const auto fields = [] {
    std::array<double model::Sample::*, kTargetChannelCount> f{};
    for (std::size_t c = 0; c < kTargetChannelCount; ++c) f[c] = column(kTargetChannels[c])->field;
    return f;
  }();
  const std::size_t n = std::min(out.size(), kTargetChannelCount);
  for (std::size_t c = 0; c < n; ++c) out[c] = static_cast<float>(s.*fields[c]);
}

SimBackend::SimBackend(model::Scenario base, const control::DriveLimits& limits)
    : base_(std::move(base)),
      limits_(limits),
      header_(telemetry_channels()),
      f_current_id_(drive_id("f_current_Hz")),
      divider_id_(drive_id("position_divider")) {
  base_.sim.output_divider = 1.0;
  // The drive's estimates are parameters the host reads and writes (drive.est_*): resolve them once
  // from the plant when the scenario asks, then use what the ParamSet holds. Left to follow the plant
  // at every run, an uploaded est_* would pass read-back yet not be what the drive uses (issue 11).
  base_.drive = model::effective_drive(base_);
  base_.sim.estimates_follow_plant = 0.0;
}

double SimBackend::tick_Hz() const {
  return static_cast<double>(base_.drive.f_current_Hz) / static_cast<double>(base_.drive.position_divider);
}

protocol::ParamSet SimBackend::initial_params() const {
  return protocol::ParamSet{base_.gains, base_.drive, base_.reference, base_.ident, base_.excite};
}

protocol::ParamStatus SimBackend::check_write(protocol::ParamId id, double value) const {
  // The tick rate announced in HELLO is f_current_Hz / position_divider: fixed for the process.
  if (id == f_current_id_ && !same_real(value, base_.drive.f_current_Hz))
    return protocol::ParamStatus::read_only;
  if (id == divider_id_ && !same_real(value, base_.drive.position_divider))
    return protocol::ParamStatus::read_only;
  return protocol::ParamStatus::ok;
}

protocol::CommandResult SimBackend::begin_run(const protocol::ParamSet& params, control::ControllerKind kind,
                                              const target::RunSetup& supervision) {
  model::Scenario s = base_;
  s.gains = params.gains;
  s.drive = params.drive;
  s.reference = params.reference;
  s.excite = params.excite;
  s.controller = kind;
  s.ident = params.ident;
  if (control::ident_active(s.ident)) {
    // An identification test: as long as the test (it ends by itself), started as the rule says
    // (identify::ident_test_scenario makes the host's copy of this run the same way).
    s.sim.duration_s = static_cast<double>(control::ident_duration_s(s.ident));
    s.sim.initially_fluxed = control::ident_run_starts_fluxed(s.ident) ? 1.0 : 0.0;
  }
  last_errors_ = model::validate_scenario(s);
  if (!last_errors_.empty()) {
    for (const auto& e : last_errors_) std::cerr << "smc-target: run refused: " << e << "\n";
    return protocol::CommandResult::invalid_value;
  }
  if (supervision.mode == protocol::RunMode::pil) {
    pil_scenario_ = s;
    pil_table_ =
        pil_scenario_.reference_table ? pil_scenario_.reference_table->view() : control::ReferenceTable{};
    pil_ = std::make_unique<control::Drive>();
    pil_->configure(model::drive_config(pil_scenario_, pil_scenario_.reference_table ? &pil_table_ : nullptr,
                                        supervision.watchdog_ticks, supervision.ramp_ticks, limits_));
    pil_ready_ = false;
    return protocol::CommandResult::ok;
  }
  loop_ = std::make_unique<model::ClosedLoop>(s, supervision.watchdog_ticks, supervision.ramp_ticks, limits_);
  sink_ = LastSample{};
  return protocol::CommandResult::ok;
}

bool SimBackend::tick(std::span<float> channel_values, protocol::FaultCode& fault) {
  fault = protocol::FaultCode::none;
  if (!loop_) {
    fault = protocol::FaultCode::internal;
    return false;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bool more = loop_->advance(1, sink_);
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
  ns_last_ = static_cast<std::uint32_t>(std::min<long long>(ns, 0xFFFFFFFF));
  ns_max_ = std::max(ns_max_, ns_last_);
  ns_mean_ +=
      (static_cast<double>(ns_last_) - ns_mean_) / (ticks_ < 1024 ? static_cast<double>(ticks_ + 1) : 1024.0);
  ++ticks_;
  sample_to_channels(sink_.last, channel_values);
  if (!more && loop_->outcome().end == model::RunOutcome::End::diverged) {
    fault = protocol::FaultCode::non_finite_state;
    if (loop_->outcome().fault)
      std::cerr << "smc-target: run diverged: " << loop_->outcome().fault->message << "\n";
  }
  if (!more && loop_->outcome().end == model::RunOutcome::End::tripped)
    fault = target::fault_of(loop_->drive().trip());
  return more;
}

bool SimBackend::post_gains(const control::ControllerGains& gains) {
  if (pil_) return pil_->post_gains(gains);
  return loop_ && loop_->drive().post_gains(gains);
}

void SimBackend::feed_watchdog() {
  if (pil_) pil_->feed_watchdog();
  if (loop_) loop_->drive().feed_watchdog();
}

bool SimBackend::pil_submit(const protocol::PilSensors& in) {
  if (!pil_ || pil_ready_) return false;
  pil_out_ = target::pil_step(*pil_, in);
  pil_ready_ = true;
  return true;
}

bool SimBackend::pil_poll(protocol::PilCommand& command, protocol::FaultCode& fault) {
  if (!pil_ready_) return false;
  pil_ready_ = false;
  command = pil_out_;
  fault = (pil_out_.flags & protocol::kPilTripped) != 0 ? target::fault_of(pil_->trip())
                                                        : protocol::FaultCode::none;
  return true;
}

void SimBackend::stats(protocol::TargetStats& s) const {
  // smc-target measures wall time per position tick (ns); it has no stack figure or interrupt.
  s.clock_Hz = 1000000000u;
  s.control_Hz = static_cast<std::uint32_t>(std::lround(tick_Hz()));
  s.control_ticks = ticks_;
  s.cycles_last = ns_last_;
  s.cycles_max = ns_max_;
  s.cycles_mean = static_cast<std::uint32_t>(std::lround(ns_mean_));
}

void SimBackend::end_run() {
  loop_.reset();
  pil_.reset();
  pil_ready_ = false;
}

}  // namespace smc::app
