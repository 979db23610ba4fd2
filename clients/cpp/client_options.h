#pragma once

#include <string>

namespace vertiplan::client {

// The daemon URL when none is given: $VERTIPLAN_URL, else
// http://127.0.0.1:8080 (the daemon's default listen address).
std::string DefaultUrl();

// How a Client reaches the daemon.
struct ClientOptions {
  // scheme://host[:port], no path; http or https.
  std::string url = DefaultUrl();
  int connect_timeout_s = 5;  // TCP connect
  // Socket read timeout; a submit with Prefer: wait=N adds N to it.
  int read_timeout_s = 30;
  // Sent as User-Agent.
  std::string user_agent = "vertiplan-client/1";

  // "" or "<field>: <rule>".
  std::string Validate() const;
};

// How Client::Wait polls a job: exponential backoff between polls.
struct WaitOptions {
  double initial_interval_s = 0.05;  // first pause after a non-final state
  double backoff_factor = 1.6;       // next pause = pause * factor
  double max_interval_s = 2.0;       // pauses never exceed this
  double timeout_s = 600.0;          // give up (error code "client_timeout")

  std::string Validate() const;
};

}  // namespace vertiplan::client
