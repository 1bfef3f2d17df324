// A deliberate data race, to show that the tsan test preset reports races in project code with its
// suppressions (tests/tsan.supp) in force. Not part of the suite (it must fail): built only in the
// tsan preset, on request (`cmake --build --preset tsan --target tsan_race_probe`), and run by hand
// with the preset's TSAN_OPTIONS. Input: argv[1] "std" (two std::threads) or "qt" (a QThread, so
// that libQt6Core frames are on the stack, as for the link thread). Output: exit 0 only when TSan
// stayed silent.
#include <QThread>
#include <cstdio>
#include <cstring>
#include <thread>

namespace {
int shared_counter = 0;  // written by two threads without synchronisation: the race

[[gnu::noinline]] void bump() {
  for (int i = 0; i < 1000; ++i) shared_counter = shared_counter + 1;
}
}  // namespace

int main(int argc, char** argv) {
  const bool qt = argc > 1 && std::strcmp(argv[1], "qt") == 0;
  if (qt) {
    QThread* t = QThread::create(bump);
    t->start();
    bump();
    t->wait();
    delete t;
  } else {
    std::thread t(bump);
    bump();
    t.join();
  }
  std::printf("counter %d\n", shared_counter);
  return 0;
}
