#pragma once
// Writing a run's samples and the plots to files. Every write is atomic (QSaveFile: the target is
// replaced only once complete). Each function returns an empty string on success, else the reason.
//   CSV (io/csv.h): model::sample_csv_header() (names with units), one row per sample, each value the
//        shortest text that reads back to the same double
//   MAT: MATLAB 5 file (matio), one double column vector per sample column (t, theta_ref, ...,
//        flags), plus `scenario` (char: the scenario JSON) - readable by MATLAB and scipy.io.loadmat;
//        always SI (a MAT file has no header to name another unit)
//   plots: .png, .pdf, .svg by the file's suffix
#include <QByteArray>
#include <QString>
#include <limits>

#include "ui/display_units.h"
#include "ui/run.h"

class QCustomPlot;

namespace smc::ui {

struct TimeRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool contains(double t) const { return t >= lo && t <= hi; }
};

QString write_file_atomic(const QString& path, const QByteArray& bytes);
/// The CSV in `units`: the header names the shown unit ("theta [deg]") and the values are converted;
/// with the default (SI) units the header is model::sample_csv_header(), that of samples.csv.
QByteArray samples_csv(const std::vector<model::Sample>& samples, TimeRange range = {},
                       const DisplayUnits& units = {});
QString export_csv(const Run& run, const QString& path, TimeRange range = {}, const DisplayUnits& units = {});
QString export_mat(const Run& run, const QString& path, TimeRange range = {});
QString export_plot(QCustomPlot* plot, const QString& path, int width = 0, int height = 0);

}  // namespace smc::ui
