// The daemon's status interface: a Unix stream socket, so it is reachable from this
// machine only. A client sends one request line and reads one JSON object back:
//   status      devices, rates, drops, latency percentiles, calibration, model, publishers
//   calibrate   starts a live calibration (then poll "status" for its phase and result);
//               "calibrate STANDING_S TPOSE_S" sets how long each part lasts (default 4, 4)
// The socket is made readable and writable by every local user (mode 0666): what it
// exposes is the tracking state, and what it accepts is a calibration request.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

#include "core/result.hpp"

namespace sparsebody {

class StatusServer {
 public:
  // Called on the server's thread for each request line; returns the JSON reply.
  using Handler = std::function<std::string(std::string_view request)>;

  // Binds `path` (replacing a stale socket file; creating its folder) and starts serving.
  static Result<std::unique_ptr<StatusServer>> start(const std::string& path, Handler handler);
  ~StatusServer();
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  explicit StatusServer(std::unique_ptr<Impl> impl, std::string path);
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::thread thread_;
};

// A client: sends `request` to the socket and returns the reply (an Error naming the
// socket and what to check when the daemon is not there).
Result<std::string> query_status(const std::string& path, std::string_view request);

}  // namespace sparsebody
