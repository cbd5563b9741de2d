#include "mocap/bvh_reader.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <unordered_set>
#include <vector>

#include "core/text_file.hpp"

namespace sparsebody {
namespace {

struct Token {
  std::string_view text;
  int line = 0;
};

// Splits on whitespace and braces, tracking line numbers. CR counts as whitespace so
// CRLF files parse like LF files.
std::vector<Token> tokenize(std::string_view text, std::size_t end) {
  std::vector<Token> tokens;
  int line = 1;
  std::size_t i = 0;
  while (i < end) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '{' || c == '}') {
      tokens.push_back({text.substr(i, 1), line});
      ++i;
    } else {
      const std::size_t start = i;
      while (i < end && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' && text[i] != '\n' &&
             text[i] != '{' && text[i] != '}')
        ++i;
      tokens.push_back({text.substr(start, i - start), line});
    }
  }
  return tokens;
}

std::optional<double> parse_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<BvhChannel> parse_channel(std::string_view s) {
  static constexpr std::pair<std::string_view, BvhChannel> kNames[] = {
      {"Xposition", BvhChannel::x_position}, {"Yposition", BvhChannel::y_position},
      {"Zposition", BvhChannel::z_position}, {"Xrotation", BvhChannel::x_rotation},
      {"Yrotation", BvhChannel::y_rotation}, {"Zrotation", BvhChannel::z_rotation}};
  for (const auto& [name, ch] : kNames) {
    if (s.size() == name.size()) {
      bool same = true;
      for (std::size_t i = 0; i < s.size(); ++i)
        same = same && std::tolower(static_cast<unsigned char>(s[i])) ==
                           std::tolower(static_cast<unsigned char>(name[i]));
      if (same) return ch;
    }
  }
  return std::nullopt;
}

constexpr int kMaxJointDepth = 256;

class HierarchyParser {
 public:
  HierarchyParser(std::vector<Token> tokens, std::string_view source)
      : tokens_(std::move(tokens)), source_(source) {}

  Result<BvhDocument> parse() {
    BvhDocument doc;
    doc.source = std::string(source_);
    if (!expect_keyword("HIERARCHY")) return error_;
    if (at_end() || peek().text != "ROOT") return fail("expected ROOT after HIERARCHY");
    while (!at_end() && peek().text == "ROOT") {
      if (!parse_joint(doc, -1)) return error_;
    }
    if (doc.joints.empty()) return fail("the hierarchy has no joints");
    for (const auto& j : doc.joints) doc.channel_count += j.channels.size();
    if (at_end()) return fail("missing MOTION section (file truncated?)");
    if (peek().text != "MOTION")
      return fail("expected MOTION or ROOT, found '" + std::string(peek().text) + "'");
    motion_line_ = peek().line;
    return doc;
  }

  int motion_line() const { return motion_line_; }

 private:
  bool at_end() const { return pos_ >= tokens_.size(); }
  const Token& peek() const { return tokens_[pos_]; }
  int line() const { return at_end() ? (tokens_.empty() ? 1 : tokens_.back().line) : peek().line; }

  Error fail(const std::string& what) {
    error_ = Error{std::string(source_) + ":" + std::to_string(line()) + ": " + what};
    return error_;
  }

  bool expect_keyword(std::string_view kw) {
    if (at_end()) {
      fail("expected '" + std::string(kw) + "' but the file ended (truncated?)");
      return false;
    }
    if (peek().text != kw) {
      fail("expected '" + std::string(kw) + "', found '" + std::string(peek().text) + "'");
      return false;
    }
    ++pos_;
    return true;
  }

  bool parse_vec3(Vec3& out, std::string_view what) {
    for (int k = 0; k < 3; ++k) {
      if (at_end()) {
        fail(std::string(what) + " needs 3 numbers but the file ended (truncated?)");
        return false;
      }
      const auto v = parse_number(peek().text);
      if (!v) {
        fail(std::string(what) + " needs 3 numbers, found '" + std::string(peek().text) + "'");
        return false;
      }
      if (!std::isfinite(*v)) {
        fail(std::string(what) + " value is not finite ('" + std::string(peek().text) + "')");
        return false;
      }
      out[k] = *v;
      ++pos_;
    }
    return true;
  }

  bool parse_joint(BvhDocument& doc, int parent, int depth = 0) {
    const int keyword_line = peek().line;
    // Real skeletons nest about 10 deep; each level is a stack frame here.
    if (depth >= kMaxJointDepth) {
      fail("joints nested more than " + std::to_string(kMaxJointDepth) + " deep; not a skeleton");
      return false;
    }
    ++pos_;  // ROOT or JOINT
    if (at_end() || peek().text == "{") {
      fail("joint has no name");
      return false;
    }
    // Names may contain spaces in some exporters; join tokens up to the brace.
    std::string name(peek().text);
    ++pos_;
    while (!at_end() && peek().text != "{" && peek().line == keyword_line) {
      name += " ";
      name += peek().text;
      ++pos_;
    }
    if (!names_.insert(name).second) {
      fail("duplicate joint name '" + name + "'");
      return false;
    }
    const int index = static_cast<int>(doc.joints.size());
    doc.joints.push_back({});
    doc.joints[index].name = name;
    doc.joints[index].parent = parent;
    doc.joints[index].line = keyword_line;
    if (!expect_keyword("{")) return false;
    bool have_offset = false;
    bool have_channels = false;
    while (true) {
      if (at_end()) {
        fail("joint '" + name + "' is not closed with '}' (file truncated?)");
        return false;
      }
      const std::string_view t = peek().text;
      if (t == "}") {
        ++pos_;
        break;
      }
      if (t == "OFFSET") {
        ++pos_;
        if (!parse_vec3(doc.joints[index].offset, "OFFSET")) return false;
        have_offset = true;
      } else if (t == "CHANNELS") {
        if (have_channels) {
          fail("joint '" + name + "' has two CHANNELS lines");
          return false;
        }
        if (!parse_channels(doc.joints[index])) return false;
        have_channels = true;
      } else if (t == "JOINT") {
        if (!parse_joint(doc, index, depth + 1)) return false;
      } else if (t == "End") {
        if (!parse_end_site(doc.joints[index])) return false;
      } else {
        fail("unexpected '" + std::string(t) + "' in joint '" + name + "'");
        return false;
      }
    }
    if (!have_offset) {
      error_ = Error{std::string(source_) + ":" + std::to_string(keyword_line) + ": joint '" +
                     name + "' has no OFFSET"};
      return false;
    }
    return true;
  }

  bool parse_channels(BvhJoint& joint) {
    const int channels_line = peek().line;
    ++pos_;
    if (at_end()) {
      fail("CHANNELS needs a count (file truncated?)");
      return false;
    }
    const auto n = parse_number(peek().text);
    if (!n || *n != std::floor(*n) || *n < 0 || *n > 6) {
      fail("CHANNELS count must be 0 to 6, found '" + std::string(peek().text) + "'");
      return false;
    }
    ++pos_;
    const int count = static_cast<int>(*n);
    bool seen[6] = {};
    for (int k = 0; k < count; ++k) {
      const auto ch =
          at_end() || peek().line != channels_line ? std::nullopt : parse_channel(peek().text);
      if (!ch) {
        error_ = Error{std::string(source_) + ":" + std::to_string(channels_line) +
                       ": CHANNELS declares " + std::to_string(count) + " channels for joint '" +
                       joint.name + "' but lists " + std::to_string(k) + " valid channel names"};
        return false;
      }
      if (seen[static_cast<int>(*ch)]) {
        fail("channel '" + std::string(peek().text) + "' listed twice");
        return false;
      }
      seen[static_cast<int>(*ch)] = true;
      joint.channels.push_back(*ch);
      ++pos_;
    }
    if (!at_end() && peek().line == channels_line && parse_channel(peek().text)) {
      fail("CHANNELS declares " + std::to_string(count) + " channels for joint '" + joint.name +
           "' but lists more");
      return false;
    }
    return true;
  }

  bool parse_end_site(BvhJoint& joint) {
    ++pos_;
    if (!expect_keyword("Site")) return false;
    if (!expect_keyword("{")) return false;
    if (!expect_keyword("OFFSET")) return false;
    if (!parse_vec3(joint.end_site, "End Site OFFSET")) return false;
    if (!expect_keyword("}")) return false;
    joint.has_end_site = true;
    return true;
  }

  std::vector<Token> tokens_;
  std::string_view source_;
  std::size_t pos_ = 0;
  int motion_line_ = 0;
  Error error_;
  std::unordered_set<std::string> names_;
};

// Line-oriented motion section: "MOTION", "Frames: N", "Frame Time: T", N value lines.
class MotionParser {
 public:
  MotionParser(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  Status parse(std::size_t start, int first_line, BvhDocument& doc) {
    pos_ = start;
    line_ = first_line;
    std::string_view l;
    if (!next_nonblank(l) || trim(l) != "MOTION") return fail(line_, "expected MOTION");
    if (!next_nonblank(l)) return fail(line_, "missing 'Frames:' line (file truncated?)");
    const auto frames = value_after(l, "Frames:");
    if (!frames || *frames < 0 || *frames != std::floor(*frames) || *frames > 1e8)
      return fail(line_, "expected 'Frames: <count>', found '" + std::string(trim(l)) + "'");
    if (!next_nonblank(l)) return fail(line_, "missing 'Frame Time:' line (file truncated?)");
    const auto ft = value_after(l, "Frame Time:");
    // 10 kHz to 0.1 Hz: beyond either, a take is a mistake (1e-300 once gave an empty log).
    if (!ft || !std::isfinite(*ft) || *ft < 1e-4 || *ft > 10.0)
      return fail(line_, "expected 'Frame Time: <seconds>' with a positive value of 0.0001 to 10, found '" +
                             std::string(trim(l)) + "'");
    doc.frame_time = *ft;
    const auto n = static_cast<std::size_t>(*frames);
    const std::size_t width = doc.channel_count;
    // The count is the file's word: reserve no more than the rest of the file can hold (a
    // value takes at least two bytes, a digit and a separator).
    doc.values.reserve(std::min(n * width, (text_.size() - std::min(pos_, text_.size())) / 2));
    for (std::size_t f = 0; f < n; ++f) {
      if (!next_nonblank(l))
        return fail(line_, "Frames: declares " + std::to_string(n) + " frames but the file has " +
                               std::to_string(f) + " (file truncated?)");
      std::size_t count = 0;
      std::size_t i = 0;
      while (i < l.size()) {
        while (i < l.size() && is_space(l[i])) ++i;
        if (i >= l.size()) break;
        const std::size_t s = i;
        while (i < l.size() && !is_space(l[i])) ++i;
        const std::string_view tok = l.substr(s, i - s);
        const auto v = parse_number(tok);
        if (!v)
          return fail(
              line_, "frame " + std::to_string(f) + ": '" + std::string(tok) + "' is not a number");
        if (!std::isfinite(*v))
          return fail(line_, "frame " + std::to_string(f) + ": value " + std::to_string(count + 1) +
                                 " is not finite ('" + std::string(tok) + "')");
        if (count < width) doc.values.push_back(*v);
        ++count;
      }
      if (count != width)
        return fail(line_, "frame " + std::to_string(f) + " has " + std::to_string(count) +
                               " values but the hierarchy declares " + std::to_string(width) +
                               " channels");
    }
    if (next_nonblank(l))
      return fail(line_, "more frame lines than 'Frames: " + std::to_string(n) + "' declares");
    return Ok{};
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }
  static std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
  }
  static std::optional<double> value_after(std::string_view l, std::string_view key) {
    l = trim(l);
    if (l.substr(0, key.size()) != key) return std::nullopt;
    return parse_number(trim(l.substr(key.size())));
  }
  bool next_line(std::string_view& out) {
    if (pos_ >= text_.size()) return false;
    if (started_) ++line_;
    started_ = true;
    const std::size_t e = text_.find('\n', pos_);
    const std::size_t end = e == std::string_view::npos ? text_.size() : e;
    out = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return true;
  }
  bool next_nonblank(std::string_view& out) {
    while (next_line(out)) {
      if (!trim(out).empty()) return true;
    }
    return false;
  }
  Status fail(int line, const std::string& what) const {
    return Error{std::string(source_) + ":" + std::to_string(line) + ": " + what};
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  int line_ = 1;
  bool started_ = false;
};

}  // namespace

Result<BvhDocument> parse_bvh(std::string_view text, std::string_view source_name) {
  const std::string src(source_name);
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    return Error{src + ": the file is empty; expected a BVH file starting with HIERARCHY"};
  // The hierarchy ends at the line holding MOTION; find it textually so the motion
  // section (most of the file) is parsed line by line without tokenising it all.
  std::size_t motion = std::string_view::npos;
  for (std::size_t p = text.find("MOTION"); p != std::string_view::npos;
       p = text.find("MOTION", p + 1)) {
    const bool starts_line = p == 0 || text[p - 1] == '\n' || text[p - 1] == ' ' ||
                             text[p - 1] == '\t' || text[p - 1] == '\r';
    if (starts_line) {
      motion = p;
      break;
    }
  }
  const std::size_t hierarchy_end = motion == std::string_view::npos ? text.size() : motion;
  std::vector<Token> tokens = tokenize(text, hierarchy_end);
  if (motion != std::string_view::npos) {
    int line = 1;
    for (std::size_t i = 0; i < motion; ++i) line += text[i] == '\n';
    tokens.push_back({text.substr(motion, 6), line});
  }
  HierarchyParser parser(std::move(tokens), source_name);
  auto doc = parser.parse();
  if (!doc) return doc.error();
  // A MOTION the tokeniser found where the line scan did not (after another separator).
  if (motion == std::string_view::npos)
    return Error{src + ":" + std::to_string(parser.motion_line()) +
                 ": MOTION must start its own line"};
  BvhDocument out = std::move(doc.value());
  std::size_t column = 0;
  for (auto& j : out.joints) {
    j.first_channel = column;
    column += j.channels.size();
  }
  std::size_t line_start = motion;
  while (line_start > 0 && text[line_start - 1] != '\n') --line_start;
  MotionParser mp(text, source_name);
  const Status st = mp.parse(line_start, parser.motion_line(), out);
  if (!st) return st.error();
  return out;
}

Result<BvhDocument> read_bvh_file(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return parse_bvh(text.value(), path);
}

}  // namespace sparsebody
