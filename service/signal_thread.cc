#include "service/signal_thread.h"

#include <pthread.h>
#include <signal.h>

#include <ctime>

namespace vertiplan::service {
namespace {

sigset_t StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  return set;
}

}  // namespace

SignalThread::SignalThread() {
  sigset_t set = StopSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

SignalThread::~SignalThread() { Stop(); }

void SignalThread::Start(std::function<void(int)> on_signal) {
  thread_ = std::thread([this, on_signal = std::move(on_signal)] {
    sigset_t set = StopSignals();
    // A short timeout lets Stop() end the thread without sending a signal.
    timespec timeout{0, 100 * 1000 * 1000};
    while (!stop_.load()) {
      int sig = sigtimedwait(&set, nullptr, &timeout);
      if (sig == SIGTERM || sig == SIGINT) {
        on_signal(sig);
        return;
      }
    }
  });
}

void SignalThread::Stop() {
  stop_.store(true);
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) {
    thread_.join();
  }
}

}  // namespace vertiplan::service
