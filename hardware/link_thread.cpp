#include "hardware/link_thread.h"

namespace smc::hardware {

LinkThread::LinkThread() {
  thread_.setObjectName(QStringLiteral("smc-link"));
  link_ = new TargetLink;  // no parent: it moves to the thread and is deleted there
  link_->moveToThread(&thread_);
  QObject::connect(&thread_, &QThread::finished, link_, &QObject::deleteLater);
  thread_.start();
}

LinkThread::~LinkThread() {
  QMetaObject::invokeMethod(
      link_, [l = link_] { l->disconnect_from(); }, Qt::BlockingQueuedConnection);
  thread_.quit();
  thread_.wait();
}

void LinkThread::call(std::function<void(TargetLink&)> fn) {
  QMetaObject::invokeMethod(
      link_, [l = link_, fn = std::move(fn)] { fn(*l); }, Qt::QueuedConnection);
}

}  // namespace smc::hardware
