#pragma once
// Telemetry of a hardware run as model::Sample records, so that a run on a target goes through the
// same run list, plots, metrics and exports as a simulated one.
//
// Channels are matched to Sample fields by name (model::kSampleColumns: "theta_err", "i_qse", ...).
// TargetLink has already applied each channel's scale; the unit must be the column's (or empty,
// read as the column's) or one of a few plain conversions (deg, deg/s, rpm, mA) - any other unit, and
// any unknown name, is ignored (listed in `ignored`), never guessed. Fields the target does not send
// are NaN ("not measured": the plots leave a gap, and a metric built on them shows NaN rather than a
// plausible 0); flags are 0. theta_err / omega_err are derived (measured - reference, as the
// simulation defines them) when the target sends both operands but not the error itself.
//
// Time: sample i of a block is at tick first_tick + i * decimation; its t_s is
// t0_s + (tick - run_tick0) / tick_Hz, run_tick0 being the run's first tick and t0_s the time the
// simulated run starts at (model::start_time_s: 0, or the pre-roll), so the two overlay directly.
#include <QString>
#include <QStringList>
#include <QVector>
#include <cstdint>
#include <vector>

#include "hardware/target_link.h"
#include "model/sample.h"

namespace smc::ui {

struct ChannelMapping {
  struct Entry {
    double model::Sample::*field = nullptr;  ///< nullptr: the channel is ignored
    double factor = 1.0;                     ///< to the column's unit
  };
  std::vector<Entry> channels;  ///< one per telemetry channel, in channel order
  QStringList ignored;          ///< "name [unit]: why", for the panel
  bool derive_theta_err = false, derive_omega_err = false;
  int mapped() const;
};

/// The mapping of a target's channel list (TargetLink::handshake_done).
ChannelMapping map_channels(const QVector<hardware::ChannelInfo>& channels);

/// One sample at t_s from one value per telemetry channel (physical units, in channel order; `values`
/// holds mapping.channels.size() of them): unmapped fields NaN, flags 0, errors derived as above.
model::Sample sample_of(const ChannelMapping& mapping, const double* values, double t_s);

/// Appends the samples of `block` to `out`. A block whose channel count differs from the mapping's
/// is not interpreted (returns false).
bool append_samples(const ChannelMapping& mapping, const hardware::TelemetryBlock& block,
                    std::uint64_t run_tick0, double tick_Hz, double t0_s, std::vector<model::Sample>& out);

}  // namespace smc::ui
