#include "ui/decimation.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace smc::ui {

void MinMaxSeries::Bucket::add(const QCPGraphData& p, std::size_t i) {
  // Strict comparisons keep the first of equal extremes; a NaN is never an extreme (and never
  // reaches a run's samples: the loop checks them).
  if (count == 0 || p.value < lo.value) {
    lo = p;
    lo_i = i;
  }
  if (count == 0 || p.value > hi.value) {
    hi = p;
    hi_i = i;
  }
  last = p;
  last_i = i;
  ++count;
}

MinMaxSeries::MinMaxSeries(QCPGraph* graph, std::size_t max_points)
    : graph_(graph), max_points_(std::max(max_points, kMinMaxPoints)), max_closed_((max_points_ - 4) / 2) {}

void MinMaxSeries::add_closed(QVector<QCPGraphData>& out, const Bucket& b) const {
  // Always two points, so bucket j is points 1 + 2j and 2 + 2j (merge_pairs() relies on it).
  if (b.lo_i <= b.hi_i)
    out << b.lo << b.hi;
  else
    out << b.hi << b.lo;
}

void MinMaxSeries::hide_open() {
  if (open_.count == 0) return;
  const int keep = static_cast<int>(1 + 2 * closed_);
  auto data = graph_->data();
  const double last_key = (data->constBegin() + (keep - 1))->key;
  data->removeAfter(last_key);
  if (data->size() != keep) {  // equal times (not from the simulator): cut by position instead
    QVector<QCPGraphData> head(data->constBegin(), data->constBegin() + keep);
    data->set(head, true);
  }
}

void MinMaxSeries::show_open() {
  if (open_.count == 0) return;
  std::array<std::pair<std::size_t, QCPGraphData>, 3> pts{
      {{open_.lo_i, open_.lo}, {open_.hi_i, open_.hi}, {open_.last_i, open_.last}}};
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  QVector<QCPGraphData> out;
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (k == 0 || pts[k].first != pts[k - 1].first) out << pts[k].second;
  graph_->data()->add(out, true);
}

void MinMaxSeries::start_decimating() {
  // The graph holds every sample so far: bucket them so that half of the room is used.
  auto data = graph_->data();
  const std::size_t n = static_cast<std::size_t>(data->size());
  per_bucket_ = 2;
  while ((n - 1) / per_bucket_ > max_closed_ / 2) per_bucket_ *= 2;
  QVector<QCPGraphData> out;
  out.reserve(static_cast<qsizetype>(max_points_));
  auto it = data->constBegin();
  out << *it;
  closed_ = 0;
  open_ = Bucket{};
  for (std::size_t i = 1; i < n; ++i) {
    open_.add(*(it + static_cast<qsizetype>(i)), i);
    if (open_.count == per_bucket_) {
      add_closed(out, open_);
      ++closed_;
      open_ = Bucket{};
    }
  }
  data->set(out, true);
  show_open();
}

void MinMaxSeries::merge_pairs() {
  // Bucket size doubles: buckets 2j and 2j+1 become bucket j (min and max of their four points); an
  // odd last bucket joins the open one, which then holds fewer than 2B samples.
  auto data = graph_->data();
  auto it = data->constBegin();
  QVector<QCPGraphData> out;
  out.reserve(static_cast<qsizetype>(max_points_));
  out << *it;
  const std::size_t pairs = closed_ / 2;
  for (std::size_t j = 0; j < pairs; ++j) {
    Bucket b;
    for (std::size_t k = 0; k < 4; ++k) b.add(*(it + static_cast<qsizetype>(1 + 4 * j + k)), k);
    add_closed(out, b);
  }
  if (closed_ % 2 == 1) {
    Bucket b;
    const auto first = it + static_cast<qsizetype>(1 + 4 * pairs);
    b.add(*first, 0);
    b.add(*(first + 1), 1);
    Bucket merged;
    // The odd bucket's points come before the open bucket's: indices below its first sample.
    const std::size_t base = n_ - open_.count - per_bucket_;
    merged.add(b.lo_i <= b.hi_i ? b.lo : b.hi, base);
    merged.add(b.lo_i <= b.hi_i ? b.hi : b.lo, base + 1);
    merged.count = per_bucket_;
    if (open_.count > 0) {
      if (open_.lo.value < merged.lo.value) merged.lo = open_.lo, merged.lo_i = open_.lo_i;
      if (open_.hi.value > merged.hi.value) merged.hi = open_.hi, merged.hi_i = open_.hi_i;
      merged.last = open_.last;
      merged.last_i = open_.last_i;
      merged.count += open_.count;
    }
    open_ = merged;
  }
  closed_ = pairs;
  per_bucket_ *= 2;
  data->set(out, true);
}

void MinMaxSeries::append(const QVector<double>& t_s, const QVector<double>& values) {
  const qsizetype count = std::min(t_s.size(), values.size());
  for (qsizetype i = 0; i < count; ++i)
    if (std::isfinite(values[i])) {
      lo_ = std::min(lo_, values[i]);
      hi_ = std::max(hi_, values[i]);
    }
  qsizetype k = 0;
  if (per_bucket_ == 1) {
    // Exact while it fits.
    const qsizetype room = static_cast<qsizetype>(max_points_ - n_);
    const qsizetype exact = std::min(count, room);
    if (exact > 0) {
      graph_->addData(t_s.mid(0, exact), values.mid(0, exact), true);
      n_ += static_cast<std::size_t>(exact);
      k = exact;
    }
    if (k == count) return;
    start_decimating();
  }
  hide_open();
  pending_.clear();
  for (; k < count; ++k) {
    open_.add(QCPGraphData(t_s[k], values[k]), n_++);
    if (open_.count < per_bucket_) continue;
    add_closed(pending_, open_);
    ++closed_;
    open_ = Bucket{};
    if (closed_ > max_closed_) {
      graph_->data()->add(pending_, true);
      pending_.clear();
      merge_pairs();
    }
  }
  graph_->data()->add(pending_, true);
  pending_.clear();
  show_open();
}

}  // namespace smc::ui
