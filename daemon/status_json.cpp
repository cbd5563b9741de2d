#include "daemon/status_json.hpp"

#include <fmt/format.h>

#include <cstring>

namespace sparsebody {

nlohmann::json status_json(const Session& session, const SessionSnapshot& s,
                           const CalibrationOutcome& calibration) {
  using nlohmann::json;
  const double uptime = ns_to_seconds(s.updated_ns - s.started_ns);
  json devices = json::array();
  for (std::size_t r = 0; r < kDeviceCount; ++r) {
    const DeviceInputStats& d = s.input.device[r];
    json sources = json::array();
    for (std::size_t i = 0; i < session.sources().size() && i < kMaxSources; ++i) {
      if (!session.sources()[i]->info().roles[r]) continue;
      const RoleHealth& h = s.sources[i].roles[r];
      sources.push_back({{"source", session.sources()[i]->info().name},
                         {"kind", session.sources()[i]->info().kind},
                         {"samples", h.samples},
                         {"rate_hz", h.rate_hz},
                         {"dropped", h.dropped},
                         {"decode_errors", h.decode_errors}});
    }
    devices.push_back({{"role", kDeviceNames[r]},
                       {"accepted", d.accepted},
                       {"rejected", d.rejected()},
                       {"overflow_dropped", d.overflow_dropped},
                       {"lost_events", d.lost_events},
                       {"extrapolated_ticks", d.extrapolated_ticks},
                       {"from", sources}});
  }
  json source_list = json::array();
  for (std::size_t i = 0; i < session.sources().size() && i < kMaxSources; ++i) {
    const SourceHealth& h = s.sources[i];
    const SourceInfo& info = session.sources()[i]->info();
    source_list.push_back({{"name", info.name},
                           {"kind", info.kind},
                           {"link", to_string(h.link)},
                           {"reports", h.reports},
                           {"decode_errors", h.decode_errors},
                           {"connects", h.connects},
                           {"losses", h.losses},
                           {"detail", std::string(h.detail.data(), strnlen(h.detail.data(), h.detail.size()))},
                           {"finished", h.finished}});
  }
  json publishers = json::array();
  for (const auto& p : session.publishers()) {
    const PublisherStats st = p->stats();
    json entry = {{"kind", p->kind()}, {"target", p->target()}, {"ticks", st.ticks},
                  {"dropped", st.dropped}};
    if (p->networked()) {
      entry["datagrams"] = st.send.datagrams;
      entry["bytes"] = st.send.bytes;
      entry["send_failures"] = {{"refused", st.send.refused},
                                {"unreachable", st.send.unreachable},
                                {"buffer_full", st.send.full},
                                {"other", st.send.other}};
      entry["last_error"] = st.send.last_error ? std::strerror(st.send.last_error) : "";
    }
    publishers.push_back(entry);
  }
  const auto latency = [](const LatencyHistogram& h) {
    return json{{"count", h.count()},
                {"p50_ms", h.percentile_ms(0.5)},
                {"p99_ms", h.percentile_ms(0.99)},
                {"max_ms", h.percentile_ms(1.0)}};
  };
  return {
      {"uptime_s", uptime},
      {"config", session.config().file},
      {"model", {{"name", session.config().model}, {"kind", to_string(session.model().info().kind)},
                 {"file", session.model().info().source}, {"rate_hz", session.rate_hz()}}},
      {"ticks", s.ticks},
      {"valid_ticks", s.valid_ticks},
      {"silent_ticks", s.silent_ticks},
      {"tick_rate_hz", uptime > 0 ? static_cast<double>(s.ticks) / uptime : 0.0},
      {"clock_jumps", s.input.clock_jumps},
      {"devices", devices},
      {"sources", source_list},
      {"latency", {{"sample_to_send", latency(s.sample_to_send)}, {"compute", latency(s.compute)},
                   {"since_s", uptime}, {"realtime_priority", s.realtime_priority}}},
      {"calibration",
       {{"calibrated", s.calibrated},
        {"skeleton_from", s.calibrated && s.calibration_id > 0 ? std::string("live calibration")
                                                              : session.calibration_source()},
        {"phase", to_string(s.calibration)},
        {"phase_left_s",
         s.calibration == CalibrationPhase::standing || s.calibration == CalibrationPhase::tpose
             ? std::max(0.0, ns_to_seconds(s.calibration_phase_ends_ns - s.updated_ns))
             : 0.0},
        {"completed", s.calibration_id},
        {"headset_height_m", s.headset_height_m},
        {"controller_span_m", s.controller_span_m},
        {"span_measured", s.span_measured},
        {"result", calibration.result},
        {"message", calibration.message}}},
      {"publishers", publishers},
      {"finished", s.finished},
  };
}

std::string format_status(const nlohmann::json& j) {
  std::string out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "sparsebodyd: up {:.0f} s, config {}\n", j.value("uptime_s", 0.0),
                 j.value("config", ""));
  const auto& m = j["model"];
  fmt::format_to(it, "model:       {} ({}, {:.0f} Hz)\n", m.value("name", ""), m.value("kind", ""),
                 m.value("rate_hz", 0.0));
  fmt::format_to(it, "ticks:       {} ({} with every device tracked), {:.1f} per second", j.value("ticks", 0),
                 j.value("valid_ticks", 0), j.value("tick_rate_hz", 0.0));
  if (j.value("silent_ticks", 0) > 0)
    fmt::format_to(it, "; {} not sent: every device lost", j.value("silent_ticks", 0));
  out += "\n";
  for (const auto& d : j["devices"]) {
    std::string from;
    for (const auto& s : d["from"])
      from += fmt::format("; {} {:.1f} Hz, {} dropped", s.value("source", ""),
                          s.value("rate_hz", 0.0), s.value("dropped", 0));
    fmt::format_to(it, "{:<12} {} accepted, {} rejected, lost {} times{}\n",
                   d.value("role", "") + ":", d.value("accepted", 0), d.value("rejected", 0),
                   d.value("lost_events", 0), from);
  }
  for (const auto& src : j.value("sources", nlohmann::json::array())) {
    // Replays are always streaming; a live device says how it is doing.
    if (src.value("connects", 0) == 0 && src.value("link", "") == "streaming") continue;
    fmt::format_to(it, "source:      {} {}: {}, {} reports, {} refused, opened {} times, lost {} times",
                   src.value("kind", ""), src.value("name", ""), src.value("link", ""),
                   src.value("reports", 0), src.value("decode_errors", 0), src.value("connects", 0),
                   src.value("losses", 0));
    if (!src.value("detail", "").empty()) fmt::format_to(it, "; {}", src.value("detail", ""));
    out += "\n";
  }
  const auto& l = j["latency"];
  fmt::format_to(it, "latency:     sample to datagram p50 {:.2f} ms, p99 {:.2f} ms; model tick "
                 "p50 {:.2f} ms, p99 {:.2f} ms (since the start{})\n",
                 l["sample_to_send"].value("p50_ms", 0.0), l["sample_to_send"].value("p99_ms", 0.0),
                 l["compute"].value("p50_ms", 0.0), l["compute"].value("p99_ms", 0.0),
                 l.value("realtime_priority", false) ? "; real-time priority" : "; normal priority");
  const auto& c = j["calibration"];
  if (c.value("calibrated", false))
    fmt::format_to(it, "calibration: calibrated (from {}), {}", c.value("skeleton_from", ""),
                   c.value("phase", ""));
  else
    fmt::format_to(it, "calibration: {}, {}", c.value("skeleton_from", ""), c.value("phase", ""));
  if (c.value("phase_left_s", 0.0) > 0) fmt::format_to(it, ", {:.1f} s left", c.value("phase_left_s", 0.0));
  out += "\n";
  for (const auto& p : j["publishers"]) {
    fmt::format_to(it, "publish:     {} {}: {} ticks", p.value("kind", ""), p.value("target", ""),
                   p.value("ticks", 0));
    if (p.contains("datagrams")) {
      const auto& f = p["send_failures"];
      const auto failures = f.value("refused", 0) + f.value("unreachable", 0) +
                            f.value("buffer_full", 0) + f.value("other", 0);
      fmt::format_to(it, ", {} datagrams, {} not delivered", p.value("datagrams", 0), failures);
      if (failures > 0) fmt::format_to(it, " (last: {})", p.value("last_error", ""));
    }
    out += "\n";
  }
  if (const auto v = j.find("viewer"); v != j.end() && v->is_object()) {
    if (v->value("enabled", false) && !v->value("url", "").empty())
      fmt::format_to(it, "viewer:      {}: {} browsers watching, {} ticks sent, {} dropped for slow browsers\n",
                     v->value("url", ""), v->value("browsers", 0), v->value("ticks_sent", 0),
                     v->value("ticks_dropped", 0));
    else
      fmt::format_to(it, "viewer:      off{}\n",
                     v->value("error", "").empty() ? "" : " (" + v->value("error", "") + ")");
  }
  if (j.value("finished", false)) out += "every source has ended\n";
  return out;
}

}  // namespace sparsebody
