#include "core/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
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
  out.close();
  if (!out) return Error{path + ": write failed: " + std::strerror(errno) + " (disk full?)"};
  return Ok{};
}

Status replace_text_file(const std::string& path, const std::string& contents) {
  const std::string temp = path + ".partial";
  if (Status written = write_text_file(temp, contents); !written) {
    std::remove(temp.c_str());
    return written;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    return Error{path + ": cannot replace it with " + temp + ": " + why};
  }
  return Ok{};
}

}  // namespace sparsebody
