#include "model/model_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "model/networks.hpp"

namespace sparsebody {
namespace {

const std::string kFixture =
    std::string(SPARSEBODY_SOURCE_DIR) + "/model/testdata/parity_lstm.safetensors";

std::vector<std::uint8_t> bytes() {
  std::ifstream in(kFixture, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_of(std::vector<std::uint8_t> b) {
  auto f = SafetensorsFile::parse(std::move(b), "m.safetensors");
  if (!f) return f.error().message;
  auto m = parse_model_file(std::move(f.value()));
  if (!m) return m.error().message;
  auto net = make_network(m.value());
  return net ? "" : net.error().message;
}

std::uint64_t header_length(const std::vector<std::uint8_t>& b) {
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(b[i]) << (8 * i);
  return n;
}

void replace_in_header(std::vector<std::uint8_t>& b, const std::string& from,
                       const std::string& to) {
  ASSERT_EQ(from.size(), to.size());
  const std::string header(b.begin() + 8, b.begin() + 8 + static_cast<long>(header_length(b)));
  const auto at = header.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  std::copy(to.begin(), to.end(), b.begin() + 8 + static_cast<long>(at));
}

TEST(ModelFile, LoadsTheFixture) {
  EXPECT_EQ(error_of(bytes()), "");
}

TEST(ModelFile, AFolderIsRefusedByName) {
  // An ifstream opens a folder; reading it once threw out of the loader.
  const std::string dir = ::testing::TempDir();
  auto r = load_model_file(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(": cannot open for reading: Is a directory; give a file"), std::string::npos)
      << r.error().message;
}

TEST(ModelFile, RefusesTruncatedFiles) {
  auto b = bytes();
  EXPECT_NE(error_of({b.begin(), b.begin() + 4}).find("shorter than its 8-byte header"),
            std::string::npos);
  EXPECT_NE(error_of({b.begin(), b.begin() + 100}).find("exceeds the file size"),
            std::string::npos);
  ASSERT_GT(b.size(), 100u);
  b.erase(b.end() - 10, b.end());
  EXPECT_NE(error_of(b).find("outside"), std::string::npos);
}

TEST(ModelFile, RefusesCorruptHeaders) {
  auto b = bytes();
  b[8] = 'X';
  EXPECT_NE(error_of(b).find("not a JSON object"), std::string::npos);
  b = bytes();
  replace_in_header(b, "\"F32\"", "\"F16\"");
  EXPECT_NE(error_of(b).find("unsupported dtype F16"), std::string::npos);
  b = bytes();
  replace_in_header(b, "\"format_version\":\"1\"", "\"format_version\":\"9\"");
  EXPECT_NE(error_of(b).find("format_version"), std::string::npos);
  b = bytes();
  replace_in_header(b, "\"feature_version\":\"1\"", "\"feature_version\":\"7\"");
  EXPECT_NE(error_of(b).find("feature_version"), std::string::npos);
  b = bytes();
  replace_in_header(b, "sparsebody-model", "sparsebody-other");
  EXPECT_NE(error_of(b).find("'format'"), std::string::npos);
  // A rate is the whole text and one the tracker can run: once "30ab" read as 30, and a
  // tiny rate hung the replay.
  for (const char* rate : {"\"30ab\"", "\"1e-9\"", "\"-30.\"", "\"0.00\"", "\"nan0\""}) {
    b = bytes();
    replace_in_header(b, "\"30.0\"", rate);
    EXPECT_NE(error_of(b).find("is not a tick rate of 1 to 1000 Hz"), std::string::npos) << rate << ": " << error_of(b);
  }
}

TEST(ModelFile, RefusesAWeightThatIsNotFinite) {
  auto b = bytes();
  const std::size_t data = 8 + header_length(b);
  const std::uint32_t nan = 0x7fc00000u;  // a quiet NaN, little-endian
  for (int i = 0; i < 4; ++i) b[data + 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(nan >> (8 * i));
  const std::string e = error_of(b);
  EXPECT_NE(e.find("holds nan at element 1; the file is corrupt"), std::string::npos) << e;
}

TEST(ModelFile, RefusesWrongShapesAndMissingTensors) {
  auto b = bytes();
  // The architecture says 12 hidden units; claim 13 and every LSTM tensor mismatches.
  replace_in_header(b, "\\\"lstm_hidden\\\": 12", "\\\"lstm_hidden\\\": 13");
  const std::string e = error_of(b);
  EXPECT_NE(e.find("has shape"), std::string::npos) << e;
  EXPECT_NE(e.find("sequence.lstm.weight_ih_l0"), std::string::npos) << e;
  b = bytes();
  replace_in_header(b, "sequence.head.bias", "sequence.head.bia_");
  EXPECT_NE(error_of(b).find("'sequence.head.bias' is missing"), std::string::npos);
}

Result<ModelFile> parsed(std::vector<std::uint8_t> b) {
  auto f = SafetensorsFile::parse(std::move(b), "m.safetensors");
  if (!f) return f.error();
  return parse_model_file(std::move(f.value()));
}

TEST(ModelFile, ReadsTheLstmWarmUpAndDefaultsItForOlderFiles) {
  auto m = parsed(bytes());
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m.value().arch.lstm_warm_up, 15);
  auto b = bytes();  // a file written before the key existed
  replace_in_header(b, "lstm_warm_up", "lstm_warm_uq");
  m = parsed(b);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m.value().arch.lstm_warm_up, 0);
  b = bytes();
  replace_in_header(b, "\\\"lstm_warm_up\\\": 15", "\\\"lstm_warm_up\\\": -5");
  EXPECT_NE(error_of(b).find("'lstm_warm_up' = -5 is out of range"), std::string::npos);
}

}  // namespace
}  // namespace sparsebody
