// The web viewer as one of the session's publishers (publish/publisher.hpp): each tick's
// body and devices go into the viewer's feed, on the pipeline thread, without allocating.
// Added by the daemon when [viewer] is on; not a [[publish]] kind.
#pragma once

#include <memory>
#include <string>

#include "publish/publisher.hpp"
#include "viewer/view_feed.hpp"

namespace sparsebody {

// `target` is what the status shows: the viewer's URL.
std::unique_ptr<Publisher> create_view_publisher(std::shared_ptr<ViewFeed> feed, std::string target);

}  // namespace sparsebody
