#include "ui/exporter.h"

#include <matio.h>
#include <qcustomplot.h>
#include <QBuffer>
#include <QFile>
#include <QFileInfo>
#include <QPdfWriter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QTemporaryDir>

#include "io/csv.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::ui {

QString write_file_atomic(const QString& path, const QByteArray& bytes) {
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly))
    return QStringLiteral("cannot write '%1': %2").arg(path, f.errorString());
  if (f.write(bytes) != bytes.size() || !f.commit())
    return QStringLiteral("cannot write '%1': %2").arg(path, f.errorString());
  return {};
}

QByteArray samples_csv(const std::vector<model::Sample>& samples, TimeRange range,
                       const DisplayUnits& units) {
  std::string out;
  if (units == DisplayUnits{}) {
    out = model::sample_csv_header();
  } else {
    io::CsvWriter h(out);
    for (const auto& c : model::kSampleColumns)
      h.field(std::string(c.name) + " [" + units.unit(QString::fromUtf8(c.unit)).toStdString() + "]");
    h.field("flags [-]");
  }
  out += '\n';
  double factor[std::size(model::kSampleColumns)];
  for (std::size_t k = 0; k < std::size(model::kSampleColumns); ++k)
    factor[k] = units.factor(QString::fromUtf8(model::kSampleColumns[k].unit));
  out.reserve(samples.size() * std::size(model::kSampleColumns) * 20);
  io::CsvWriter w(out);
  for (const auto& s : samples) {
    if (!range.contains(s.t_s)) continue;
    for (std::size_t k = 0; k < std::size(model::kSampleColumns); ++k) {
      const double v = s.*(model::kSampleColumns[k].field);
      w.number(factor[k] == 1.0 ? v : factor[k] * v);
    }
    w.integer(std::uint64_t{s.flags});
    w.end_row();
  }
  return QByteArray::fromStdString(out);
}

QString export_csv(const Run& run, const QString& path, TimeRange range, const DisplayUnits& units) {
  return write_file_atomic(path, samples_csv(run.samples, range, units));
}

QString export_mat(const Run& run, const QString& path, TimeRange range) {
  // matio writes to a path of its own: write into a private temporary directory, then move the
  // bytes through QSaveFile so the target is replaced atomically like every other export.
  QTemporaryDir tmp;
  if (!tmp.isValid()) return QStringLiteral("cannot create a temporary directory");
  const QByteArray tmp_path = tmp.filePath("run.mat").toLocal8Bit();
  mat_t* mat = Mat_CreateVer(tmp_path.constData(), nullptr, MAT_FT_MAT5);
  if (!mat) return QStringLiteral("matio cannot create '%1'").arg(QString::fromLocal8Bit(tmp_path));
  std::vector<const model::Sample*> rows;
  for (const auto& s : run.samples)
    if (range.contains(s.t_s)) rows.push_back(&s);
  std::vector<double> col(rows.size());
  size_t dims[2] = {rows.size(), 1};
  bool ok = true;
  auto write = [&](const char* name) {
    matvar_t* v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, col.data(), MAT_F_DONT_COPY_DATA);
    ok = ok && v && Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) == 0;
    if (v) Mat_VarFree(v);
  };
  for (const auto& c : model::kSampleColumns) {
    for (std::size_t i = 0; i < rows.size(); ++i) col[i] = rows[i]->*(c.field);
    write(c.name);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) col[i] = static_cast<double>(rows[i]->flags);
  write("flags");
  std::string json = model::scenario_to_json(run.scenario);
  size_t cdims[2] = {1, json.size()};
  matvar_t* sv =
      Mat_VarCreate("scenario", MAT_C_CHAR, MAT_T_UINT8, 2, cdims, json.data(), MAT_F_DONT_COPY_DATA);
  ok = ok && sv && Mat_VarWrite(mat, sv, MAT_COMPRESSION_NONE) == 0;
  if (sv) Mat_VarFree(sv);
  Mat_Close(mat);
  if (!ok) return QStringLiteral("matio failed to write a variable");
  QFile f(QString::fromLocal8Bit(tmp_path));
  if (!f.open(QIODevice::ReadOnly)) return QStringLiteral("cannot read back the MAT file");
  return write_file_atomic(path, f.readAll());
}

QString export_plot(QCustomPlot* plot, const QString& path, int width, int height) {
  const int w = width > 0 ? width : plot->width();
  const int h = height > 0 ? height : plot->height();
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == "png") {
    QByteArray bytes;
    QBuffer buf(&bytes);
    buf.open(QIODevice::WriteOnly);
    if (!plot->toPixmap(w, h).save(&buf, "PNG")) return QStringLiteral("cannot encode PNG");
    return write_file_atomic(path, bytes);
  }
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly))
    return QStringLiteral("cannot write '%1': %2").arg(path, f.errorString());
  if (suffix == "pdf") {
    QPdfWriter pdf(&f);
    pdf.setPageSize(QPageSize(QSizeF(w, h), QPageSize::Point));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    pdf.setResolution(72);
    pdf.setCreator("SMC Workbench");
    QCPPainter painter(&pdf);
    plot->toPainter(&painter, w, h);
    painter.end();
  } else if (suffix == "svg") {
    QSvgGenerator svg;
    svg.setOutputDevice(&f);
    svg.setSize(QSize(w, h));
    svg.setViewBox(QRect(0, 0, w, h));
    svg.setTitle("SMC Workbench plot");
    QCPPainter painter(&svg);
    plot->toPainter(&painter, w, h);
    painter.end();
  } else {
    f.cancelWriting();
    return QStringLiteral("unknown image type '%1' (png, pdf, svg)").arg(suffix);
  }
  if (!f.commit()) return QStringLiteral("cannot write '%1': %2").arg(path, f.errorString());
  return {};
}

}  // namespace smc::ui
