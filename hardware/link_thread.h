#pragma once
// Runs a TargetLink in a thread of its own, so that the UI thread never waits on the link: the link
// and its transport are created in that thread, slots are invoked queued (call()), signals arrive
// queued in the receiver's thread. Destroying the LinkThread closes the link and joins the thread.
#include <QThread>
#include <functional>

#include "hardware/target_link.h"

namespace smc::hardware {

class LinkThread {
 public:
  LinkThread();
  ~LinkThread();
  LinkThread(const LinkThread&) = delete;
  LinkThread& operator=(const LinkThread&) = delete;

  /// The link, for connect(); call its slots only through call().
  TargetLink* link() const { return link_; }
  /// Runs fn(link) in the link's thread (queued; returns at once).
  void call(std::function<void(TargetLink&)> fn);

 private:
  QThread thread_;
  TargetLink* link_ = nullptr;
};

}  // namespace smc::hardware
