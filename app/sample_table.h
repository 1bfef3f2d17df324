#pragma once
// Columns of a samples file for the analysis subcommands (`smc-sim spectrum`, `smc-sim freqresp`): a
// run's samples.csv, the workbench's CSV export or a hardware recording (its '#' lines are skipped).
//
// Input: the file (a directory: its samples.csv, else its recording.csv) and the wanted columns, each
// by its name ("i_qse_ref") or its name with the unit as in the metrics' keys ("i_qse_ref_A").
// Output: the time column "t [s]" and the wanted columns, rows in file order (t must increase); a last
// row cut short (a recording of a crashed run) is dropped. Errors name the file, line and column.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "model/spectrum.h"

namespace smc::app {

struct TableColumn {
  std::string name, unit;
  /// The name with its unit as in the metrics' keys: "rad/s" -> "omega_rad_per_s", "N m" -> "_N_m".
  std::string key() const;
};

struct SampleTable {
  std::filesystem::path path;        ///< the file read
  std::vector<TableColumn> header;   ///< every column of the file
  std::vector<TableColumn> columns;  ///< the wanted ones, in the order asked
  std::vector<double> t_s;
  std::vector<std::vector<double>> values;  ///< per wanted column
};

/// `input`: a file or a run directory. `labels[i]` names wanted[i] in an error ("--signal"). Returns ""
/// or the error (one line, without "error: ").
std::string read_sample_table(const std::string& input, const std::vector<std::string>& wanted,
                              const std::vector<std::string>& labels, SampleTable& out);

/// The --window option of the analysis subcommands (model::kWindowNames); an unknown name: nullopt,
/// after printing the error with the names allowed.
std::optional<model::Window> window_option(const std::string& name);

}  // namespace smc::app
