#include "daemon/config.hpp"

#include <sys/un.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <span>
#include <system_error>
#include <utility>

#include <toml++/toml.h>

#include "core/ip_address.hpp"
#include "core/text_file.hpp"
#include "model/model_catalog.hpp"
#include "publish/osc_publisher.hpp"
#include "publish/vmc_publisher.hpp"
#include "publish/vrchat_publisher.hpp"

namespace sparsebody {
namespace {

namespace fs = std::filesystem;

// ---- spellings ----------------------------------------------------------------------

template <class E>
struct Spelling {
  std::string_view text;
  E value;
};

constexpr std::array<Spelling<SourceConfig::Kind>, 8> kSourceKinds = {{
    {"device-log", SourceConfig::Kind::device_log},
    {"bvh", SourceConfig::Kind::bvh},
    {"demo", SourceConfig::Kind::demo},
    {"hydra", SourceConfig::Kind::hydra},
    {"polhemus", SourceConfig::Kind::polhemus},
    {"vmc", SourceConfig::Kind::vmc},
    {"vrchat", SourceConfig::Kind::vrchat},
    {"capture", SourceConfig::Kind::capture},
}};
// The drivers whose traffic a capture may hold.
constexpr std::array<Spelling<SourceConfig::Kind>, 2> kCaptureDrivers = {{
    {"hydra", SourceConfig::Kind::hydra},
    {"polhemus", SourceConfig::Kind::polhemus},
}};
constexpr std::array<Spelling<std::optional<DeviceRole>>, 4> kRoleNames = {{
    {"head", DeviceRole::head},
    {"left_hand", DeviceRole::left_hand},
    {"right_hand", DeviceRole::right_hand},
    {"none", std::nullopt},
}};
constexpr std::array<Spelling<LatePolicy>, 2> kLatePolicies = {{
    {"wait", LatePolicy::wait},
    {"extrapolate", LatePolicy::extrapolate},
}};
constexpr std::array<Spelling<SourceConfig::Pace>, 2> kPaces = {{
    {"real-time", SourceConfig::Pace::real_time},
    {"as-fast-as-possible", SourceConfig::Pace::as_fast_as_possible},
}};
constexpr std::array<Spelling<PublisherConfig::Kind>, 6> kPublisherKinds = {{
    {"vmc", PublisherConfig::Kind::vmc},
    {"vrchat", PublisherConfig::Kind::vrchat},
    {"osc", PublisherConfig::Kind::osc},
    {"bvh", PublisherConfig::Kind::bvh},
    {"json", PublisherConfig::Kind::json},
    {"csv", PublisherConfig::Kind::csv},
}};
constexpr std::array<Spelling<int>, 5> kLogLevels = {{
    {"trace", 0}, {"debug", 1}, {"info", 2}, {"warn", 3}, {"error", 4}}};
constexpr auto kShippedModels = kShippedModelNames;

template <class E, std::size_t N>
std::string_view spelling_of(const std::array<Spelling<E>, N>& table, E value) {
  for (const auto& s : table)
    if (s.value == value) return s.text;
  return "?";
}

// ---- text helpers -------------------------------------------------------------------

// Every mistake is one line: control characters in echoed values are escaped.
std::string printable(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string in_quotes(std::string_view s) {
  return "\"" + printable(s) + "\"";
}

// A key as the user would write it: bare when TOML allows, quoted otherwise.
std::string key_text(std::string_view k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
  });
  return bare ? std::string(k) : in_quotes(k);
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string with_article(std::string_view noun) {
  const bool vowel = !noun.empty() && std::string_view("aeiou").find(noun[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + std::string(noun);
}

// "a, b and c"
std::string joined(std::span<const std::string> items, std::string_view last_sep = " and ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += (i + 1 == items.size()) ? last_sep : std::string_view(", ");
    out += items[i];
  }
  return out;
}

// Optimal-string-alignment distance: a swapped pair of letters counts as one edit.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

// The candidate a typo most likely meant, if any is close enough to be worth saying.
std::optional<std::string_view> closest(std::string_view word,
                                        std::span<const std::string_view> candidates) {
  std::optional<std::string_view> best;
  std::size_t best_d = 3;  // at most two edits, and fewer than the shorter word's length
  for (const auto c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d && d < std::min(word.size(), c.size())) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

int line_of(const toml::source_region& r) {
  return static_cast<int>(r.begin.line);
}

// ---- mistakes -----------------------------------------------------------------------

class Mistakes {
 public:
  void add(int line, std::string key, std::string what) {
    items_.push_back({line, std::move(key) + ": " + std::move(what)});
  }
  bool empty() const { return items_.empty(); }
  Error to_error(const std::string& file) {
    std::stable_sort(items_.begin(), items_.end(),
                     [](const Item& a, const Item& b) { return a.line < b.line; });
    std::string message;
    for (const auto& item : items_) {
      if (!message.empty()) message += '\n';
      message += file + ":" + std::to_string(item.line) + ": " + item.text;
    }
    return Error{std::move(message)};
  }

 private:
  struct Item {
    int line;
    std::string text;
  };
  std::vector<Item> items_;
};

// A key a table accepts, and the kinds of [[source]] / [[publish]] that take it.
struct KeyRule {
  std::string_view name;
  unsigned kinds = ~0u;
  std::string_view shown = {};  // how the allowed-keys list shows it; "" : the name
};

template <class E>
constexpr unsigned bit(E e) {
  return 1u << static_cast<unsigned>(e);
}

// Reads one table's values, reporting every mistake under KEY = prefix.key.
class Reader {
 public:
  Reader(Mistakes& m, const toml::table& t, std::string prefix, const fs::path& dir)
      : m_(m), t_(t), prefix_(std::move(prefix)), dir_(dir) {}

  int line() const { return line_of(t_.source()); }
  std::string key(std::string_view k) const {
    return prefix_.empty() ? key_text(k) : prefix_ + "." + key_text(k);
  }
  void report(const toml::node& at, std::string_view k, std::string what) const {
    m_.add(line_of(at.source()), key(k), std::move(what));
  }
  // A mistake in entry i (0-based) of the array at key k: KEY is k[i + 1].
  void report_entry(const toml::node& at, std::string_view k, std::size_t i, std::string what) const {
    m_.add(line_of(at.source()), key(k) + "[" + std::to_string(i + 1) + "]", std::move(what));
  }
  // A mistake in the value of sub-key `sub` of the table at k: KEY is k.sub.
  void report_sub(const toml::node& at, std::string_view k, std::string_view sub, std::string what) const {
    m_.add(line_of(at.source()), key(k) + "." + key_text(sub), std::move(what));
  }
  // A missing key has no line of its own: the table's.
  void report_missing(std::string_view k, std::string what) const {
    m_.add(line(), key(k), "missing; " + std::move(what));
  }

  // The value at k; null when absent or already reported as not belonging here.
  const toml::node* find(std::string_view k) const {
    if (std::find(hidden_.begin(), hidden_.end(), k) != hidden_.end()) return nullptr;
    return t_.get(k);
  }
  bool has(std::string_view k) const { return find(k) != nullptr; }

  // Reports keys outside `rules`, and keys the table's kind does not take (kind_bit 0: kind
  // unknown, so only unknown keys). `where` says whose allowed keys are listed ("in
  // [model]", "for a demo source"); `not_taken(rule)` says why a known key does not apply.
  template <class NotTaken>
  void check_keys(std::span<const KeyRule> rules, unsigned kind_bit, std::string_view where,
                  NotTaken not_taken) {
    std::vector<std::string_view> all_names;
    std::vector<std::string> allowed;
    for (const auto& r : rules) {
      all_names.push_back(r.name);
      if (kind_bit == 0 || (r.kinds & kind_bit)) allowed.emplace_back(r.shown.empty() ? r.name : r.shown);
    }
    for (auto&& [k, v] : t_) {
      const std::string_view name = k.str();
      const int at = k.source().begin.line != 0 ? line_of(k.source()) : line_of(v.source());
      const auto rule = std::find_if(rules.begin(), rules.end(),
                                     [&](const KeyRule& r) { return r.name == name; });
      if (rule == rules.end()) {
        std::string what = "unknown key; ";
        if (const auto guess = closest(name, all_names)) what += "did you mean " + std::string(*guess) + "? ";
        what += "allowed " + std::string(where) + ": " + joined(allowed, ", ");
        m_.add(at, key(name), std::move(what));
        hidden_.emplace_back(name);
      } else if (kind_bit != 0 && !(rule->kinds & kind_bit)) {
        m_.add(at, key(name), not_taken(*rule));
        hidden_.emplace_back(name);
      }
    }
  }

  void wrong_type(const toml::node& n, std::string_view k, std::string_view expected,
                  std::string_view allowed) const {
    std::string what = "expected " + std::string(expected) + ", got " + type_name(n);
    if (!allowed.empty()) what += "; allowed: " + std::string(allowed);
    report(n, k, std::move(what));
  }

  // Each getter returns nullopt when the key is absent or its value is a mistake (reported).

  std::optional<std::string> string(std::string_view k, std::string_view allowed) const {
    const toml::node* n = find(k);
    if (!n) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    wrong_type(*n, k, "a string", allowed);
    return std::nullopt;
  }

  std::optional<std::int64_t> integer(std::string_view k, std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = find(k);
    if (!n) return std::nullopt;
    const std::string allowed =
        hi == std::numeric_limits<std::int64_t>::max()
            ? (lo == 0 ? std::string("a non-negative integer") : "an integer >= " + std::to_string(lo))
            : "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const auto* i = n->as_integer();
    if (!i) {
      wrong_type(*n, k, "an integer", allowed);
      return std::nullopt;
    }
    if (i->get() < lo || i->get() > hi) {
      report(*n, k, std::to_string(i->get()) + " is out of range; allowed: " + allowed);
      return std::nullopt;
    }
    return i->get();
  }

  // An integer or a float in (lo, hi] when lo_open, else [lo, hi]; never NaN or infinite.
  std::optional<double> number(std::string_view k, double lo, double hi, bool lo_open) const {
    const toml::node* n = find(k);
    if (!n) return std::nullopt;
    const std::string allowed = std::string("a number in ") + (lo_open ? "(" : "[") +
                                number_text(lo) + ", " + number_text(hi) + "]";
    double v = 0;
    if (const auto* f = n->as_floating_point()) {
      v = f->get();
    } else if (const auto* i = n->as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      wrong_type(*n, k, "a number", allowed);
      return std::nullopt;
    }
    if (!std::isfinite(v)) {
      report(*n, k, number_text(v) + " is not a finite number; allowed: " + allowed);
      return std::nullopt;
    }
    if ((lo_open ? v <= lo : v < lo) || v > hi) {
      report(*n, k, number_text(v) + " is out of range; allowed: " + allowed);
      return std::nullopt;
    }
    return v;
  }

  std::optional<bool> boolean(std::string_view k) const {
    const toml::node* n = find(k);
    if (!n) return std::nullopt;
    if (const auto* b = n->as_boolean()) return b->get();
    wrong_type(*n, k, "a boolean", "true or false");
    return std::nullopt;
  }

  template <class E, std::size_t N>
  std::optional<E> choice(std::string_view k, const std::array<Spelling<E>, N>& table,
                          std::string_view what_it_is) const {
    std::vector<std::string> shown;
    std::vector<std::string_view> texts;
    for (const auto& s : table) {
      shown.push_back(in_quotes(s.text));
      texts.push_back(s.text);
    }
    const std::string allowed = joined(shown, ", ");
    const auto text = string(k, allowed);
    if (!text) return std::nullopt;
    for (const auto& s : table)
      if (s.text == *text) return s.value;
    std::string what = in_quotes(*text) + " is not " + std::string(what_it_is) + "; ";
    if (const auto guess = closest(*text, texts)) what += "did you mean " + in_quotes(*guess) + "? ";
    report(*find(k), k, what + "allowed: " + allowed);
    return std::nullopt;
  }

  // A file or folder name: non-empty, no '~', resolved against the config's folder.
  std::optional<std::string> path(std::string_view k) const {
    const auto text = string(k, "a file path");
    if (!text) return std::nullopt;
    return checked_path(*find(k), k, *text);
  }

  std::optional<std::string> checked_path(const toml::node& at, std::string_view k,
                                          const std::string& text) const {
    if (text.empty()) {
      report(at, k, "empty path; give a file path, or remove the key for the default");
      return std::nullopt;
    }
    if (text[0] == '~') {
      report(at, k, in_quotes(text) + ": '~' is not expanded; write the full path");
      return std::nullopt;
    }
    // dir_ / absolute == absolute, so this also normalises absolute paths.
    return (dir_ / fs::path(text)).lexically_normal().string();
  }

 private:
  Mistakes& m_;
  const toml::table& t_;
  std::string prefix_;
  const fs::path& dir_;
  std::vector<std::string> hidden_;
};

// "a demo source takes no path; remove it (path is for device-log and bvh sources)"
template <class E, std::size_t N>
auto not_taken_by(const std::array<Spelling<E>, N>& kinds, E kind, std::string_view noun) {
  return [&kinds, kind, noun](const KeyRule& rule) {
    std::vector<std::string> takers;
    for (const auto& s : kinds)
      if (rule.kinds & bit(s.value)) takers.emplace_back(s.text);
    return with_article(spelling_of(kinds, kind)) + " " + std::string(noun) + " takes no " +
           std::string(rule.name) + "; remove it (" + std::string(rule.name) + " is for " +
           joined(takers) + " " + std::string(noun) + "s)";
  };
}

constexpr auto kNoKind = [](const KeyRule&) { return std::string(); };  // tables without kinds

// ---- the tables ---------------------------------------------------------------------

using SK = SourceConfig::Kind;
using PK = PublisherConfig::Kind;

constexpr std::array<KeyRule, 7> kTopKeys = {{{"model", ~0u, "[model]"},
                                               {"alignment", ~0u, "[alignment]"},
                                               {"calibration", ~0u, "[calibration]"},
                                               {"daemon", ~0u, "[daemon]"},
                                               {"viewer", ~0u, "[viewer]"},
                                               {"source", ~0u, "[[source]]"},
                                               {"publish", ~0u, "[[publish]]"}}};
constexpr std::array<KeyRule, 2> kModelKeys = {{{"name"}, {"embedding_cadence"}}};
constexpr std::array<KeyRule, 2> kAlignmentKeys = {{{"late_policy"}, {"max_extrapolation_ms"}}};
constexpr std::array<KeyRule, 1> kCalibrationKeys = {{{"file"}}};
constexpr std::array<KeyRule, 4> kViewerKeys = {{{"enabled"}, {"host"}, {"port"}, {"root"}}};
constexpr std::array<KeyRule, 3> kDaemonKeys = {{{"state_directory"}, {"status_socket"}, {"log_level"}}};
constexpr unsigned kNetwork = bit(PK::vmc) | bit(PK::vrchat) | bit(PK::osc);
constexpr unsigned kReplays = bit(SK::device_log) | bit(SK::bvh) | bit(SK::demo) | bit(SK::capture);
constexpr unsigned kTrackers = bit(SK::hydra) | bit(SK::polhemus) | bit(SK::capture);
constexpr std::array<KeyRule, 15> kSourceKeys = {{
    {"kind"},
    {"path", bit(SK::device_log) | bit(SK::bvh) | bit(SK::capture)},
    {"pace", kReplays},
    {"loop", kReplays},
    {"seed", bit(SK::bvh) | bit(SK::demo)},
    {"seconds", bit(SK::demo)},
    {"driver", bit(SK::capture)},
    {"roles", kTrackers | bit(SK::vmc)},
    {"serial", bit(SK::hydra) | bit(SK::polhemus)},
    {"host", bit(SK::vmc) | bit(SK::vrchat)},
    {"port", bit(SK::vmc) | bit(SK::vrchat)},
    {"http_port", bit(SK::vrchat)},
    {"advertise", bit(SK::vrchat)},
    {"base_position", kTrackers},
    {"base_rotation_degrees", kTrackers},
}};
constexpr std::array<KeyRule, 9> kPublishKeys = {{
    {"kind"},
    {"host", kNetwork},
    {"port", kNetwork},
    {"max_datagram_bytes", bit(PK::vmc) | bit(PK::osc)},
    {"optional_bones", bit(PK::vmc)},
    {"trackers", bit(PK::vrchat)},
    {"head_position", bit(PK::vrchat)},
    {"head_rotation", bit(PK::vrchat)},
    {"path", bit(PK::bvh) | bit(PK::json) | bit(PK::csv)},
}};

// A key of the root that must hold a table ([model]); null when absent or not a table.
const toml::table* sub_table(Mistakes& m, const toml::table& root, std::string_view k) {
  const toml::node* n = root.get(k);
  if (!n) return nullptr;
  if (const auto* t = n->as_table()) return t;
  m.add(line_of(n->source()), std::string(k),
        "expected a table, got " + type_name(*n) + "; write [" + std::string(k) + "] on its own line");
  return nullptr;
}

// The tables of [[source]] or [[publish]], paired with their 1-based KEY prefix.
std::vector<std::pair<const toml::table*, std::string>> table_array(Mistakes& m,
                                                                    const toml::table& root,
                                                                    std::string_view k) {
  std::vector<std::pair<const toml::table*, std::string>> out;
  const toml::node* n = root.get(k);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a) {
    m.add(line_of(n->source()), std::string(k),
          "expected an array of tables, got " + type_name(*n) + "; write [[" + std::string(k) +
              "]], with two brackets, once per " + std::string(k));
    return out;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    std::string key = std::string(k) + "[" + std::to_string(i + 1) + "]";
    if (const auto* t = e.as_table())
      out.emplace_back(t, std::move(key));
    else
      m.add(line_of(e.source()), std::move(key), "expected a table, got " + type_name(e));
  }
  return out;
}

void read_model(Reader& r, DaemonConfig& c) {
  r.check_keys(kModelKeys, 0, "in [model]", kNoKind);
  if (const auto name = r.string("name", "a shipped model name or a .safetensors path")) {
    const toml::node& at = *r.find("name");
    c.model_line = line_of(at.source());
    const bool shipped =
        std::find(kShippedModels.begin(), kShippedModels.end(), *name) != kShippedModels.end();
    const bool is_path = name->find('/') != std::string::npos || name->ends_with(".safetensors");
    if (shipped) {
      c.model = *name;
    } else if (name->empty()) {
      r.report(at, "name", "empty; give a shipped model name or a path, or remove the key for sparsebody");
    } else if (is_path) {
      if (auto p = r.checked_path(at, "name", *name)) c.model = std::move(*p);
    } else {
      std::string what = in_quotes(*name) + " is not a shipped model; ";
      if (const auto guess = closest(*name, kShippedModels)) what += "did you mean " + in_quotes(*guess) + "? ";
      r.report(at, "name", what + "use sparsebody, lstm, avatarposer or ik, or the path of a .safetensors file");
    }
  }
  if (const auto v = r.integer("embedding_cadence", 0, 60)) c.embedding_cadence = static_cast<int>(*v);
}

void read_alignment(Reader& r, DaemonConfig& c) {
  r.check_keys(kAlignmentKeys, 0, "in [alignment]", kNoKind);
  if (const auto p = r.choice("late_policy", kLatePolicies, "a late-device policy")) c.late_policy = *p;
  if (const auto ms = r.number("max_extrapolation_ms", 0, 100, false)) c.max_extrapolation_ms = *ms;
}

void read_calibration(Reader& r, DaemonConfig& c) {
  r.check_keys(kCalibrationKeys, 0, "in [calibration]", kNoKind);
  if (auto p = r.path("file")) c.calibration_file = std::move(*p);
}

void read_viewer(Reader& r, DaemonConfig& c) {
  r.check_keys(kViewerKeys, 0, "in [viewer]", kNoKind);
  if (const auto b = r.boolean("enabled")) c.viewer.enabled = *b;
  if (const auto host = r.string("host", "an IP address to listen on, e.g. \"127.0.0.1\"")) {
    // Browsers reach the page by address: the server refuses host names (docs/security.md).
    if (is_ip_address(*host))
      c.viewer.host = *host;
    else
      r.report(*r.find("host"), "host",
               in_quotes(*host) + " is not an IP address; give \"127.0.0.1\" (this machine only) or "
               "\"0.0.0.0\" (the LAN too, see docs/security.md)");
  }
  if (const auto port = r.integer("port", 0, 65535)) c.viewer.port = static_cast<std::uint16_t>(*port);
  if (auto p = r.path("root")) c.viewer.root = std::move(*p);
}

void read_daemon(Reader& r, DaemonConfig& c) {
  r.check_keys(kDaemonKeys, 0, "in [daemon]", kNoKind);
  if (auto p = r.path("state_directory")) c.state_directory = std::move(*p);
  if (auto p = r.path("status_socket")) {
    // bind() would fail at start-up; say so now, while the config is being checked.
    constexpr std::size_t kMax = sizeof(sockaddr_un{}.sun_path) - 1;
    if (p->size() > kMax)
      r.report(*r.find("status_socket"), "status_socket",
               "resolves to " + in_quotes(*p) + ", " + std::to_string(p->size()) +
                   " bytes; a Unix socket path has at most " + std::to_string(kMax) + ", use a shorter one");
    else
      c.status_socket = std::move(*p);
  }
  if (const auto level = r.choice("log_level", kLogLevels, "a log level"))
    c.log_level = std::string(spelling_of(kLogLevels, *level));
}

// The channels a driver's roles may name: a Hydra's wands, a Polhemus's stations; a VMC
// sender's serials are free text.
std::string channel_problem(SourceConfig::Kind driver, std::string_view channel) {
  if (driver == SK::hydra && channel != "left" && channel != "right")
    return "a Hydra has the wands \"left\" and \"right\"";
  if (driver == SK::polhemus) {
    int station = 0;
    const auto [end, ec] = std::from_chars(channel.data(), channel.data() + channel.size(), station);
    if (ec != std::errc() || end != channel.data() + channel.size() || station < 1 || station > 16)
      return "a Polhemus station is a number from 1 to 16";
  }
  if (driver == SK::vmc && channel.empty()) return "a VMC device is named by its serial";
  return {};
}

// roles = { CHANNEL = "head" | "left_hand" | "right_hand" | "none", ... }
void read_roles(Reader& r, SourceConfig& s, SourceConfig::Kind driver) {
  const toml::node* n = r.find("roles");
  if (!n) return;
  const auto* t = n->as_table();
  if (!t) {
    r.wrong_type(*n, "roles", "a table of channel = role",
                 "e.g. roles = { left = \"left_hand\", right = \"head\" }");
    return;
  }
  std::array<std::string, kDeviceCount> claimed;
  for (auto&& [k, v] : *t) {
    const std::string channel(k.str());
    if (const std::string problem = channel_problem(driver, channel); !problem.empty()) {
      r.report_sub(v, "roles", channel, in_quotes(channel) + " is not a channel: " + problem);
      continue;
    }
    const auto* text = v.as_string();
    std::vector<std::string> shown;
    for (const auto& role : kRoleNames) shown.push_back(in_quotes(role.text));
    const auto match = text ? std::find_if(kRoleNames.begin(), kRoleNames.end(),
                                           [&](const auto& role) { return role.text == text->get(); })
                            : kRoleNames.end();
    if (match == kRoleNames.end()) {
      r.report_sub(v, "roles", channel, (text ? in_quotes(text->get()) + " is not a role" : "expected a role, got " + type_name(v)) +
                           "; allowed: " + joined(shown, ", "));
      continue;
    }
    if (match->value) {
      std::string& first = claimed[index(*match->value)];
      if (!first.empty()) {
        r.report_sub(v, "roles", channel, "the " + std::string(match->text) + " is already " + in_quotes(first) +
                             "'s; give each role one channel");
        continue;
      }
      first = channel;
    }
    s.roles.emplace_back(channel, match->value);
  }
}

// base_position = [x, y, z] (metres), base_rotation_degrees = [about X, about Y, about Z].
std::optional<std::array<double, 3>> read_triple(Reader& r, std::string_view k, double limit) {
  const toml::node* n = r.find(k);
  if (!n) return std::nullopt;
  const auto* a = n->as_array();
  const std::string allowed = "three numbers in [-" + number_text(limit) + ", " + number_text(limit) + "]";
  if (!a || a->size() != 3) {
    r.wrong_type(*n, k, "an array of three numbers", allowed);
    return std::nullopt;
  }
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(i);
    double v = 0;
    if (const auto* f = e.as_floating_point())
      v = f->get();
    else if (const auto* integer = e.as_integer())
      v = static_cast<double>(integer->get());
    else {
      r.report_entry(e, k, i, "expected a number, got " + type_name(e));
      return std::nullopt;
    }
    if (!std::isfinite(v) || std::abs(v) > limit) {
      r.report_entry(e, k, i, number_text(v) + " is out of range; allowed: " + allowed);
      return std::nullopt;
    }
    out[i] = v;
  }
  return out;
}

SourceConfig read_source(Reader& r) {
  SourceConfig s;
  s.line = r.line();
  const auto kind = r.choice("kind", kSourceKinds, "a source kind");
  if (!r.has("kind"))
    r.report_missing("kind", "add kind = \"device-log\", \"bvh\", \"demo\", \"hydra\", "
                             "\"polhemus\", \"vmc\", \"vrchat\" or \"capture\"");
  if (kind) {
    s.kind = *kind;
    r.check_keys(kSourceKeys, bit(*kind), "for " + with_article(to_string(*kind)) + " source",
                 not_taken_by(kSourceKinds, *kind, "source"));
  } else {
    r.check_keys(kSourceKeys, 0, "in [[source]]", kNoKind);
  }
  const bool live = kind == SK::hydra || kind == SK::polhemus || kind == SK::vmc || kind == SK::vrchat;
  if (auto p = r.path("path")) s.path = std::move(*p);
  if (kind && (*kind == SK::device_log || *kind == SK::bvh || *kind == SK::capture) && !r.has("path"))
    r.report_missing("path", std::string("a ") +
                                 (*kind == SK::bvh       ? "bvh source needs the BVH file"
                                  : *kind == SK::capture ? "capture source needs the usbmon capture"
                                                         : "device-log source needs the log file") +
                                 "; add path = \"...\"");
  if (kind == SK::capture) {
    if (const auto driver = r.choice("driver", kCaptureDrivers, "a driver whose captures sparsebody reads"))
      s.driver = *driver;
    else if (!r.has("driver"))
      r.report_missing("driver", "say whose traffic the capture holds: driver = \"hydra\" or \"polhemus\"");
  }
  if (kind) read_roles(r, s, *kind == SK::capture ? s.driver : *kind);
  if (const auto serial = r.string("serial", "the device's serial number")) s.serial = *serial;
  if (const auto host = r.string("host", "an IPv4/IPv6 address to listen on, e.g. \"127.0.0.1\""))
    s.host = *host;
  // VRChat finds its app's ports through OSCQuery: any free one by default.
  if (kind == SK::vrchat) s.port = 0;
  if (const auto port = r.integer("port", kind == SK::vrchat ? 0 : 1, 65535))
    s.port = static_cast<std::uint16_t>(*port);
  if (const auto port = r.integer("http_port", 0, 65535)) s.http_port = static_cast<std::uint16_t>(*port);
  if (const auto b = r.boolean("advertise")) s.advertise = *b;
  s.base_position = read_triple(r, "base_position", 100.0);
  if (const auto rot = read_triple(r, "base_rotation_degrees", 360.0)) s.base_rotation_degrees = *rot;
  if (live) s.loop = false;  // a device does not loop; pace and loop are not its keys
  if (const auto pace = r.choice("pace", kPaces, "a pace")) s.pace = *pace;
  const bool flat_out = s.pace == SourceConfig::Pace::as_fast_as_possible;
  // Looping as fast as possible would spin a core and grow every recording forever.
  if (flat_out) s.loop = false;
  if (const auto loop = r.boolean("loop")) {
    if (flat_out && *loop)
      r.report(*r.find("loop"), "loop",
               "true would replay forever at full speed with pace = \"as-fast-as-possible\"; "
               "remove it, or set pace = \"real-time\"");
    else
      s.loop = *loop;
  }
  if (const auto seed = r.integer("seed", 0, std::numeric_limits<std::int64_t>::max()))
    s.seed = static_cast<std::uint64_t>(*seed);
  if (const auto seconds = r.number("seconds", 2, 600, false)) s.demo_seconds = *seconds;
  return s;
}

// The VRChat tracker list: 1 to 8 distinct joint names.
void read_trackers(Reader& r, PublisherConfig& p) {
  const toml::node* n = r.find("trackers");
  if (!n) {
    p.trackers = default_vrchat_trackers();
    return;
  }
  const auto* a = n->as_array();
  if (!a) {
    r.wrong_type(*n, "trackers", "an array of joint names", "e.g. [\"pelvis\", \"left_ankle\", \"right_ankle\"]");
    return;
  }
  if (a->empty() || a->size() > 8)
    r.report(*n, "trackers", std::to_string(a->size()) +
                                 " joints; VRChat takes 1 to 8 trackers (remove the key for SlimeVR's 8)");
  std::vector<std::string_view> names(kJointNames.begin(), kJointNames.end());
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const auto* s = e.as_string();
    if (!s) {
      r.report_entry(e, "trackers", i, "expected a joint name (a string), got " + type_name(e));
      continue;
    }
    const auto joint = joint_from_name(s->get());
    if (!joint) {
      std::string what = "unknown joint " + in_quotes(s->get()) + "; ";
      if (const auto guess = closest(s->get(), names)) what += "did you mean " + in_quotes(*guess) + "? ";
      std::vector<std::string> all(kJointNames.begin(), kJointNames.end());
      r.report_entry(e, "trackers", i, what + "allowed: " + joined(all, ", "));
      continue;
    }
    const auto seen = std::find(p.trackers.begin(), p.trackers.end(), *joint);
    if (seen != p.trackers.end()) {
      r.report_entry(e, "trackers", i, in_quotes(s->get()) + " repeats trackers[" +
                         std::to_string(seen - p.trackers.begin() + 1) + "]; list each joint once");
      continue;
    }
    p.trackers.push_back(*joint);
  }
}

// A publisher and whether its target (host:port or file) is valid, for the duplicate checks.
struct ReadPublisher {
  PublisherConfig config;
  bool target_ok = false;
  int path_line = 0;  // bvh: a shared file is reported on its path
};

ReadPublisher read_publisher(Reader& r) {
  ReadPublisher out;
  PublisherConfig& p = out.config;
  p.line = r.line();
  const auto kind = r.choice("kind", kPublisherKinds, "a publisher kind");
  if (!r.has("kind"))
    r.report_missing("kind", "add kind = \"vmc\", \"vrchat\", \"osc\", \"bvh\", \"json\" or \"csv\"");
  if (kind) {
    p.kind = *kind;
    r.check_keys(kPublishKeys, bit(*kind), "for " + with_article(to_string(*kind)) + " publisher",
                 not_taken_by(kPublisherKinds, *kind, "publisher"));
  } else {
    r.check_keys(kPublishKeys, 0, "in [[publish]]", kNoKind);
  }
  bool ok = kind.has_value();
  if (const auto host = r.string("host", "an IPv4/IPv6 address or a host name")) {
    if (host->empty() ||
        std::any_of(host->begin(), host->end(), [](char c) { return c == ' ' || c == '\t'; })) {
      r.report(*r.find("host"), "host", in_quotes(*host) + " is not a host; give an IPv4/IPv6 address or a host name, e.g. \"127.0.0.1\"");
      ok = false;
    } else {
      p.host = *host;
    }
  } else if (r.find("host")) {
    ok = false;
  }
  if (const auto port = r.integer("port", 1, 65535))
    p.port = static_cast<std::uint16_t>(*port);
  else if (r.find("port"))
    ok = false;
  else if (kind)
    p.port = default_port(*kind);
  if (const auto bytes = r.integer("max_datagram_bytes", 512, 65507))
    p.max_datagram_bytes = static_cast<std::size_t>(*bytes);
  if (kind == PK::vrchat) read_trackers(r, p);
  if (const auto b = r.boolean("head_position")) p.head_position = *b;
  if (const auto b = r.boolean("optional_bones")) p.optional_bones = *b;
  if (const auto b = r.boolean("head_rotation")) p.head_rotation = *b;
  if (auto path = r.path("path")) {
    p.path = std::move(*path);
    out.path_line = line_of(r.find("path")->source());
  } else if (r.find("path")) {
    ok = false;
  }
  if (kind && records_to_file(*kind) && !r.has("path")) {
    r.report_missing("path", "a " + std::string(to_string(*kind)) +
                                 " recorder needs the file to write; add path = \"...\"");
    ok = false;
  }
  out.target_ok = ok;
  return out;
}

// Two publishers must not feed the same receiver (reported on the second table), nor two
// recorders, or a recorder and a source, share a file (reported on the recorder's path).
void check_targets(Mistakes& m, const std::vector<ReadPublisher>& pubs,
                   const std::vector<SourceConfig>& sources) {
  const auto key = [](std::size_t i) { return "publish[" + std::to_string(i + 1) + "]"; };
  for (std::size_t i = 0; i < pubs.size(); ++i) {
    const PublisherConfig& b = pubs[i].config;
    if (!pubs[i].target_ok) continue;
    for (std::size_t j = 0; j < i; ++j) {
      const PublisherConfig& a = pubs[j].config;
      if (!pubs[j].target_ok) continue;
      if (a.kind == b.kind && !records_to_file(b.kind) && a.host == b.host && a.port == b.port) {
        m.add(b.line, key(i),
              "sends " + std::string(to_string(b.kind)) + " to " + b.host + ":" + std::to_string(b.port) +
                  " like " + key(j) + " (line " + std::to_string(a.line) +
                  "); change host or port, or remove one");
        break;
      }
      if (records_to_file(a.kind) && records_to_file(b.kind) && a.path == b.path) {
        m.add(pubs[i].path_line, key(i) + ".path",
              "records to " + in_quotes(b.path) + " like " + key(j) + " (line " +
                  std::to_string(a.line) + "); give each recorder its own file");
        break;
      }
    }
    if (!records_to_file(b.kind)) {
      // As fast as possible sends a whole recording's datagrams in a fraction of a second:
      // a receiver's socket buffer overflows and most of them are lost.
      for (std::size_t s = 0; s < sources.size(); ++s) {
        if (sources[s].pace != SourceConfig::Pace::as_fast_as_possible) continue;
        m.add(b.line, key(i),
              "a " + std::string(to_string(b.kind)) + " receiver cannot keep up with source[" +
                  std::to_string(s + 1) + "] (line " + std::to_string(sources[s].line) +
                  ") played as fast as possible; set its pace = \"real-time\", or record it with "
                  "kind = \"bvh\"");
        break;
      }
      continue;
    }
    for (std::size_t s = 0; s < sources.size(); ++s) {
      if (sources[s].kind == SK::demo || sources[s].path != b.path) continue;
      m.add(pubs[i].path_line, key(i) + ".path",
            "would overwrite the input of source[" + std::to_string(s + 1) + "] (line " +
                std::to_string(sources[s].line) + "), " + in_quotes(b.path) + "; record to another file");
    }
  }
}

fs::path config_folder(const std::string& file) {
  std::error_code ec;
  fs::path absolute = fs::absolute(fs::path(file), ec);
  if (ec) absolute = fs::path(file);
  return absolute.lexically_normal().parent_path();
}

Error syntax_error(const std::string& file, const toml::parse_error& e) {
  const auto& where = e.source().begin;
  return Error{file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
               ": TOML syntax: " + printable(e.description())};
}

}  // namespace

Result<std::vector<std::pair<std::string, std::optional<DeviceRole>>>> parse_role_assignments(
    SourceConfig::Kind driver, const std::vector<std::string>& entries) {
  std::vector<std::pair<std::string, std::optional<DeviceRole>>> out;
  for (const std::string& e : entries) {
    const auto eq = e.find('=');
    if (eq == std::string::npos)
      return Error{in_quotes(e) + ": expected CHANNEL=ROLE, e.g. left=head"};
    const std::string channel = e.substr(0, eq), role = e.substr(eq + 1);
    if (const std::string problem = channel_problem(driver, channel); !problem.empty())
      return Error{in_quotes(e) + ": " + in_quotes(channel) + " is not a channel: " + problem};
    const auto match = std::find_if(kRoleNames.begin(), kRoleNames.end(),
                                    [&](const auto& r) { return r.text == role; });
    if (match == kRoleNames.end())
      return Error{in_quotes(e) + ": " + in_quotes(role) +
                   " is not a role; allowed: head, left_hand, right_hand, none"};
    for (auto& [c, r] : out) {
      if (c == channel) return Error{in_quotes(e) + ": " + in_quotes(channel) + " is given twice"};
      if (r && match->value && *r == *match->value)
        return Error{in_quotes(e) + ": the " + role + " is already " + in_quotes(c) + "'s"};
    }
    out.emplace_back(channel, match->value);
  }
  return out;
}

std::string_view to_string(SourceConfig::Kind k) {
  return spelling_of(kSourceKinds, k);
}
std::string_view to_string(SourceConfig::Pace p) {
  return spelling_of(kPaces, p);
}
std::optional<PublisherConfig::Kind> publisher_kind_from_string(std::string_view text) {
  for (const auto& s : kPublisherKinds)
    if (s.text == text) return s.value;
  return std::nullopt;
}

std::string_view to_string(PublisherConfig::Kind k) {
  return spelling_of(kPublisherKinds, k);
}

std::uint16_t default_port(PublisherConfig::Kind k) {
  switch (k) {
    case PK::vmc: return kVmcDefaultPort;
    case PK::vrchat: return kVrchatDefaultPort;
    case PK::osc: return kOscDefaultPort;
    case PK::bvh:
    case PK::json:
    case PK::csv: return 0;
  }
  return 0;
}

Result<DaemonConfig> parse_daemon_config(std::string_view text, const std::string& file) {
  toml::table root;
  // Debian's toml++ is built with exceptions; without them parse() returns a parse_result.
#if TOML_EXCEPTIONS
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    return syntax_error(file, e);
  }
#else
  toml::parse_result parsed = toml::parse(text, file);
  if (!parsed) return syntax_error(file, parsed.error());
  root = std::move(parsed).table();
#endif

  const fs::path dir = config_folder(file);
  Mistakes m;
  DaemonConfig c;
  c.file = file;

  Reader top(m, root, "", dir);
  top.check_keys(kTopKeys, 0, "at the top level", kNoKind);
  if (const auto* t = sub_table(m, root, "model")) {
    Reader r(m, *t, "model", dir);
    read_model(r, c);
  }
  if (const auto* t = sub_table(m, root, "alignment")) {
    Reader r(m, *t, "alignment", dir);
    read_alignment(r, c);
  }
  if (const auto* t = sub_table(m, root, "calibration")) {
    Reader r(m, *t, "calibration", dir);
    read_calibration(r, c);
  }
  if (const auto* t = sub_table(m, root, "daemon")) {
    Reader r(m, *t, "daemon", dir);
    read_daemon(r, c);
  }
  if (const auto* t = sub_table(m, root, "viewer")) {
    Reader r(m, *t, "viewer", dir);
    read_viewer(r, c);
  }

  const auto sources = table_array(m, root, "source");
  for (const auto& [t, key] : sources) {
    Reader r(m, *t, key, dir);
    c.sources.push_back(read_source(r));
  }
  // Which source plays which role, and that each role has one, is the session's check
  // (daemon/session.cpp): it knows what each source reports once it is made.
  // Absent or `source = []`; other shapes were reported by table_array().
  const toml::node* source_node = root.get("source");
  if (!source_node || (source_node->is_array() && source_node->as_array()->empty()))
    m.add(source_node ? line_of(source_node->source()) : 1, "source",
          "no [[source]] table; the daemon needs one, e.g. [[source]] with kind = \"demo\"");

  std::vector<ReadPublisher> pubs;
  for (const auto& [t, key] : table_array(m, root, "publish")) {
    Reader r(m, *t, key, dir);
    pubs.push_back(read_publisher(r));
  }
  check_targets(m, pubs, c.sources);
  for (auto& p : pubs) c.publishers.push_back(std::move(p.config));

  if (!m.empty()) return m.to_error(file);
  return c;
}

Result<DaemonConfig> load_daemon_config(const std::string& file) {
  auto text = read_text_file(file);
  if (!text) return text.error();
  return parse_daemon_config(text.value(), file);
}

}  // namespace sparsebody
