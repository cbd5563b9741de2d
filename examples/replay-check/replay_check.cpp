// Replays a recorded device log through sparsebody's tracker and checks the body it gives:
// every tick tracked, the head where the headset is, the pelvis at a standing person's
// height, a foot on the floor. Then streams the same samples through a Tracker one by one,
// as a live program would, and checks that it gives the replay's bodies. Exit status 0
// when the recording passes.
//
//   replay_check LOG [MODEL]     (MODEL: a shipped name or a weight file; default sparsebody)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sparsebody/sparsebody.hpp>

namespace sb = sparsebody::api;

namespace {

double distance(const sb::Vec3& a, const sb::Vec3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: replay_check LOG [MODEL]\n");
    return 2;
  }
  auto model = sb::Model::load(argc == 3 ? argv[2] : "sparsebody");
  if (!model) {
    std::fprintf(stderr, "replay_check: %s\n", model.error().message.c_str());
    return 2;
  }
  auto samples = sb::read_device_log(argv[1]);
  if (!samples) {
    std::fprintf(stderr, "replay_check: %s\n", samples.error().message.c_str());
    return 2;
  }
  auto replay = sb::replay(*model, *samples);  // calibrated on the recording
  if (!replay) {
    std::fprintf(stderr, "replay_check: %s\n", replay.error().message.c_str());
    return 2;
  }

  int failures = 0;
  double worst_head = 0.0, lowest_pelvis = 1e9, highest_pelvis = 0.0, lowest_foot = 1e9;
  for (const sb::Body& body : replay->bodies) {
    if (!body.valid) ++failures;
    const sb::Vec3& head = body.joints[sb::index(sb::Joint::head)].position;
    const sb::Vec3& headset = body.devices[sb::index(sb::Device::head)].position;
    worst_head = std::max(worst_head, distance(head, headset));
    const double pelvis = body.joints[sb::index(sb::Joint::pelvis)].position.y;
    lowest_pelvis = std::min(lowest_pelvis, pelvis);
    highest_pelvis = std::max(highest_pelvis, pelvis);
    lowest_foot = std::min({lowest_foot, body.joints[sb::index(sb::Joint::left_foot)].position.y,
                            body.joints[sb::index(sb::Joint::right_foot)].position.y});
  }

  // Streaming: push each sample as it would arrive, poll the ticks due at its time.
  sb::TrackerSettings settings;
  settings.skeleton = replay->skeleton;  // the replay's calibration
  auto tracker = sb::Tracker::create(*model, settings);
  if (!tracker) {
    std::fprintf(stderr, "replay_check: %s\n", tracker.error().message.c_str());
    return 2;
  }
  std::size_t streamed = 0;
  double stream_gap = 0.0;  // furthest any streamed pelvis is from the replay's
  sb::Body body;
  for (const sb::Sample& s : *samples) {
    tracker->push(s);
    while (tracker->poll(s.t_ns, body)) {
      if (streamed < replay->bodies.size())
        stream_gap = std::max(stream_gap, distance(body.joints[0].position,
                                                   replay->bodies[streamed].joints[0].position));
      ++streamed;
    }
  }

  const bool ok = failures == 0 && worst_head < 0.2 && lowest_pelvis > 0.6 &&
                  highest_pelvis < 1.2 && lowest_foot > -0.15 && lowest_foot < 0.15 &&
                  streamed + 1 >= replay->bodies.size() && stream_gap < 1e-9;
  std::printf(
      "replay_check: sparsebody %s, model %s: %zu ticks, %d untracked; head at most "
      "%.3f m from the headset; pelvis %.3f to %.3f m high; lowest foot %.3f m; "
      "streamed %zu ticks, at most %.1e m from the replay: %s\n",
      sb::version(), model->info().kind.c_str(), replay->bodies.size(), failures, worst_head,
      lowest_pelvis, highest_pelvis, lowest_foot, streamed, stream_gap, ok ? "pass" : "FAIL");
  return ok ? 0 : 1;
}
