#pragma once
// Display series of one trace, bounded in points: the run keeps every sample (metrics, cursors,
// export); a QCPGraph gets at most max_points points however long the run.
//   input : a run's samples of one trace in time order, batch by batch (t_s, value)
//   output: the points of the QCPGraph it was made for
// Up to max_points samples the graph holds every sample (exact: the paper's 2 s runs). Beyond, it
// holds the first sample, then buckets of B consecutive samples each shown by its minimum and its
// maximum in time order (an envelope: chattering bands and peaks stay visible), then the bucket
// still filling, shown by its minimum, maximum and last sample (so the trace ends at the last one).
// B is a power of two that doubles (pairs of buckets merge) when the buckets would not fit.
#include <qcustomplot.h>
#include <QVector>
#include <cstddef>
#include <limits>

namespace smc::ui {

class MinMaxSeries {
 public:
  static constexpr std::size_t kMaxPoints = 200000;  ///< 600 s at 5 kHz: 3e6 samples -> B = 16 or 32
  static constexpr std::size_t kMinMaxPoints = 16;
  /// max_points: at least kMinMaxPoints (smaller values are raised to it).
  explicit MinMaxSeries(QCPGraph* graph, std::size_t max_points = kMaxPoints);

  void append(const QVector<double>& t_s, const QVector<double>& values);

  std::size_t samples() const { return n_; }
  /// 1 while exact; B once decimated.
  std::size_t samples_per_bucket() const { return per_bucket_; }
  std::size_t max_points() const { return max_points_; }
  /// The least and greatest finite value appended (the graph's value range: its points are
  /// samples, and the envelope keeps each bucket's extremes); false while there is none. O(1),
  /// where QCPAxis::rescale scans every point of every graph.
  bool value_range(double& lo, double& hi) const {
    if (!(lo_ <= hi_)) return false;
    lo = lo_;
    hi = hi_;
    return true;
  }

 private:
  struct Bucket {
    QCPGraphData lo, hi, last;
    std::size_t lo_i = 0, hi_i = 0, last_i = 0;  ///< sample index (order within the bucket)
    std::size_t count = 0;
    void add(const QCPGraphData& p, std::size_t i);
  };
  void start_decimating();
  void merge_pairs();
  void add_closed(QVector<QCPGraphData>& out, const Bucket& b) const;
  void show_open();
  void hide_open();

  QCPGraph* graph_;
  double lo_ = std::numeric_limits<double>::infinity(), hi_ = -std::numeric_limits<double>::infinity();
  std::size_t max_points_;
  std::size_t max_closed_;  ///< buckets that fit beside the first sample and the open bucket
  std::size_t n_ = 0;
  std::size_t per_bucket_ = 1;
  std::size_t closed_ = 0;
  Bucket open_;
  QVector<QCPGraphData> pending_;  ///< closed buckets' points not yet in the graph
};

}  // namespace smc::ui
