#pragma once

// Starts the real `vertiplan serve` binary on an ephemeral 127.0.0.1 port,
// reads its JSON-lines log to learn the port, and stops it with a signal.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vertiplan::service::testing {

class DaemonProcess {
 public:
  // extra: more `serve` arguments; env: NAME=VALUE pairs added to the
  // environment of the child.
  explicit DaemonProcess(std::vector<std::string> extra = {},
                         std::vector<std::string> env = {}) {
    int fds[2];
    if (pipe(fds) != 0) return;
    std::vector<std::string> args = {VERTIPLAN_BINARY_DIR "/service/vertiplan",
                                     "serve",
                                     "--listen",
                                     "127.0.0.1:0",
                                     "--log-output",
                                     "stdout",
                                     "--log-format",
                                     "json"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fds[0];
    // Bounded: the daemon logs "listening" within milliseconds.
    for (int i = 0; i < 200 && port_ < 0; ++i) {
      auto line = ReadLine(std::chrono::milliseconds(50));
      if (!line) {
        if (Exited()) break;
        continue;
      }
      auto j = nlohmann::json::parse(*line, nullptr, false);
      if (j.is_object() && j.value("msg", "") == "listening") {
        port_ = j.value("port", -1);
        listening_line_ = j;
      }
    }
  }

  ~DaemonProcess() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }

  int port() const { return port_; }
  const nlohmann::json& listening_line() const { return listening_line_; }
  const std::vector<std::string>& lines() const { return lines_; }

  // Sends sig and waits (bounded) for the exit; the exit status, or -1.
  int StopWith(int sig, std::chrono::milliseconds limit =
                            std::chrono::milliseconds(20000)) {
    kill(pid_, sig);
    auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      while (ReadLine(std::chrono::milliseconds(10))) {
      }
      int status = 0;
      pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        reaped_ = true;
        while (ReadLine(std::chrono::milliseconds(10))) {
        }
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
    }
    return -1;
  }

  // Reads available log lines for up to `limit`.
  void Drain(std::chrono::milliseconds limit) {
    auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      ReadLine(std::chrono::milliseconds(10));
    }
  }

 private:
  bool Exited() {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      reaped_ = true;
      return true;
    }
    return false;
  }

  std::optional<std::string> ReadLine(std::chrono::milliseconds timeout) {
    for (;;) {
      auto nl = buf_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        lines_.push_back(line);
        return line;
      }
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) {
        return std::nullopt;
      }
      char chunk[4096];
      ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buf_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  pid_t pid_ = -1;
  int out_ = -1;
  int port_ = -1;
  bool reaped_ = false;
  std::string buf_;
  std::vector<std::string> lines_;
  nlohmann::json listening_line_;
};

}  // namespace vertiplan::service::testing
