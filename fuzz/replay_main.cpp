// A fuzz target's entry point run on files, for builds without libFuzzer (GCC): every file
// given, or every file in a folder given, is fed to LLVMFuzzerTestOneInput once. That is
// how the dev build checks the seeds and every regression input (fuzz/regressions/).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::size_t inputs = 0;
  const auto run = [&](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++inputs;
  };
  for (int i = 1; i < argc; ++i) {
    const fs::path p = argv[i];
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) run(e.path());
    } else if (fs::exists(p, ec)) {
      run(p);
    } else {
      std::cerr << argv[0] << ": " << p << ": no such file or folder\n";
      return 2;
    }
  }
  std::cout << argv[0] << ": " << inputs << " inputs, none crashed\n";
  return inputs > 0 ? 0 : 1;
}
