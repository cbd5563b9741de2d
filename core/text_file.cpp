#include "core/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <system_error>

namespace sparsebody {

namespace {

template <class Bytes>
Result<Bytes> read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return Error{path + ": cannot open for reading: " + std::make_error_code(std::errc::is_a_directory).message() +
                 "; give a file"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open for reading: " + std::strerror(errno)};
  Bytes out;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0)
    out.insert(out.end(), buffer, buffer + in.gcount());
  if (in.bad()) return Error{path + ": read failed: " + std::strerror(errno)};
  return out;
}

}  // namespace

Result<std::string> read_text_file(const std::string& path) { return read_file<std::string>(path); }

Result<std::vector<std::uint8_t>> read_binary_file(const std::string& path) {
  return read_file<std::vector<std::uint8_t>>(path);
}

Status write_text_file(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{path + ": cannot open for writing: " + std::strerror(errno)};
  out << contents;
  // Closed here, not by the destructor, so that a full disk is an error and not a silently
  // short file.
  errno = 0;
  out.close();
  if (!out) return Error{path + ": write failed: " + std::strerror(errno != 0 ? errno : EIO) + " (disk full?)"};
  return Ok{};
}

std::optional<std::string> replacement_file(const std::string& path) {
  std::error_code ec;
  // A link is followed: the file it names is replaced, and the link stays.
  const std::filesystem::path target =
      std::filesystem::is_symlink(path, ec) ? std::filesystem::weakly_canonical(path, ec) : std::filesystem::path(path);
  const auto status = std::filesystem::status(target, ec);
  // A device (/dev/null, a terminal), a pipe or a folder is never renamed over.
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) return std::nullopt;
  return target.string();
}

Status replace_text_file(const std::string& path, const std::string& contents) {
  const auto target = replacement_file(path);
  if (!target) return write_text_file(path, contents);
  const std::string temp = *target + ".partial";
  if (Status written = write_text_file(temp, contents); !written) {
    std::remove(temp.c_str());
    return written;
  }
  return rename_replacement(temp, *target, path);
}

Status rename_replacement(const std::string& temp, const std::string& target, const std::string& shown) {
  if (std::rename(temp.c_str(), target.c_str()) == 0) return Ok{};
  const std::string why = std::strerror(errno);
  std::remove(temp.c_str());
  return Error{shown + ": cannot replace it with " + temp + ": " + why};
}

}  // namespace sparsebody
