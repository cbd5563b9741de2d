// Turns the publishers' send counters into log lines, off the pipeline thread: the first
// failure of a publisher is logged at once, later ones at most every 10 s as a summary,
// and a recovery once. A closed port or an unreachable host never stops the daemon.
#pragma once

#include <vector>

#include "publish/publisher.hpp"

namespace sparsebody {

class PublisherMonitor {
 public:
  void watch(const std::vector<std::unique_ptr<Publisher>>& publishers);  // a new session's
  void check(TimeNs now);

 private:
  struct Watched {
    const Publisher* publisher;
    PublisherStats logged;  // counters at the last log line
    TimeNs logged_ns = 0;
    bool failing = false;
  };
  std::vector<Watched> watched_;
};

}  // namespace sparsebody
