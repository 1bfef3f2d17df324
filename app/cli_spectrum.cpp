// `smc-sim spectrum`: the spectrum of one column of a samples file (a run's samples.csv, the workbench's
// CSV export, a hardware recording) over a time range, and its dominant peak (model::analyse_trace, the
// same computation as the workbench's Spectrum dock).
//
// Input: RUN_DIR (its samples.csv) or a CSV file whose header names the columns as "name [unit]" and
// holds a time column "t"; --signal NAME, either the name ("i_qse_ref") or the name with its unit as in
// the metrics' keys ("i_qse_ref_A", "omega_rad_per_s"); --window, --from/--to [s], --min-frequency [Hz].
// Output: one line with the peak on stdout; with --out a CSV of "f [Hz], amplitude [unit],
// psd [unit^2/Hz]".
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/sample_table.h"
#include "io/csv.h"
#include "io/file.h"
#include "model/spectrum.h"

namespace smc::app {
namespace {

struct SpectrumOptions {
  std::string input;
  std::string signal = "i_qse_ref";
  std::string window = "hann";
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  double min_frequency_Hz = model::kDefaultPeakMinHz;
  std::string out;
};

int run_spectrum(const SpectrumOptions& o) {
  const auto window = window_option(o.window);
  if (!window) return 2;
  if (!(o.from_s < o.to_s)) {
    std::cerr << "error: --from (" << o.from_s << " s) must be before --to (" << o.to_s << " s)\n";
    return 2;
  }
  SampleTable table;
  if (const std::string e = read_sample_table(o.input, {o.signal}, {"--signal"}, table); !e.empty()) {
    std::cerr << "error: " << e << "\n";
    return 2;
  }
  const TableColumn& col = table.columns[0];
  const std::vector<double>& t = table.t_s;
  const std::vector<double>& x = table.values[0];
  const auto r = model::analyse_trace(t, x, o.from_s, o.to_s, *window, o.min_frequency_Hz);
  const auto& s = r.spectrum;
  if (s.f_Hz.empty()) {
    std::cerr << "error: fewer than 8 samples of " << col.key() << " between " << o.from_s << " and "
              << o.to_s << " s\n";
    return 2;
  }
  const std::string unit = col.unit.empty() ? std::string("-") : col.unit;
  if (!o.out.empty()) {
    std::string csv;
    io::CsvWriter head(csv);
    head.field("f [Hz]").field("amplitude [" + unit + "]").field("psd [" + unit + "^2/Hz]");
    head.end_row();
    for (std::size_t k = 0; k < s.f_Hz.size(); ++k) {
      io::CsvWriter row(csv);
      row.number(s.f_Hz[k]).number(s.amplitude[k], 9).number(s.psd[k], 9);
      row.end_row();
    }
    if (auto e = io::write_file_atomic(o.out, csv); !e.empty()) {
      std::cerr << "error: " << e << "\n";
      return 1;
    }
  }
  std::printf("%s [%s], %s window, %.6g .. %.6g s (%zu samples at %.6g Hz, resolution %.4g Hz): ",
              col.name.c_str(), unit.c_str(), model::window_name(*window), r.t_first_s, r.t_last_s,
              s.n_samples, s.fs_Hz, s.resolution_Hz);
  if (!r.peak.found) {
    std::printf("no peak at or above %.6g Hz\n", o.min_frequency_Hz);
    return 0;
  }
  std::printf("peak %.6g Hz, amplitude %.6g %s (searched from %.6g Hz)\n", r.peak.f_Hz, r.peak.amplitude,
              unit.c_str(), o.min_frequency_Hz);
  return 0;
}

}  // namespace

void add_spectrum_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<SpectrumOptions>();
  auto* cmd = app.add_subcommand(
      "spectrum", "Amplitude spectrum and PSD of one column of a run's samples, and its dominant peak");
  cmd->add_option("input", o->input, "RUN_DIR (its samples.csv) or a samples CSV file")->required();
  cmd->add_option("--signal", o->signal, "Column: its name (i_qse_ref) or name_unit (i_qse_ref_A)")
      ->capture_default_str();
  std::string windows;
  for (const char* n : model::kWindowNames) windows += std::string(windows.empty() ? "" : ", ") + n;
  cmd->add_option("--window", o->window, "Window: " + windows)->capture_default_str();
  cmd->add_option("--from", o->from_s, "Start of the time range [s] (default: the first sample)");
  cmd->add_option("--to", o->to_s, "End of the time range [s] (default: the last sample)");
  cmd->add_option("--min-frequency", o->min_frequency_Hz,
                  "The peak is searched at and above this frequency [Hz] (above the reference's motion)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Write the spectrum as CSV: f [Hz], amplitude [unit], psd [unit^2/Hz]");
  cmd->callback([o, &runner] { runner = [o] { return run_spectrum(*o); }; });
}

}  // namespace smc::app
