#pragma once

#include <atomic>
#include <functional>
#include <thread>

namespace vertiplan::service {

// Blocks SIGTERM and SIGINT in the calling thread (and so in every thread it
// creates afterwards), then waits for them on a dedicated thread with
// sigtimedwait. Construct it in main before any other thread exists.
class SignalThread {
 public:
  SignalThread();
  ~SignalThread();
  SignalThread(const SignalThread&) = delete;
  SignalThread& operator=(const SignalThread&) = delete;

  // Starts the waiting thread; on_signal(signo) runs on it, once.
  void Start(std::function<void(int)> on_signal);
  // Ends the waiting thread without a signal (idempotent).
  void Stop();

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace vertiplan::service
