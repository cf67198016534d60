#pragma once
// For the fuzz targets of files the station writes itself (recordings, the station database):
// arbitrary bytes rarely make a file SQLite opens at all, so each input is instead a list of
// damages done to a copy of one well-formed file made at start-up: bytes overwritten, 8-byte
// doubles (NaN, ±inf, huge) written over values, the file cut short.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

namespace sunfleet::fuzz {

/// A folder of this process's own for the files the target writes.
inline std::filesystem::path scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("sunfleet-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes `original` to `file` with the damages `data` describes.
inline void write_damaged(FuzzedDataProvider& data, std::vector<std::uint8_t> bytes, const std::filesystem::path& file) {
  static constexpr double odd_values[] = {std::numeric_limits<double>::quiet_NaN(),
                                          std::numeric_limits<double>::infinity(),
                                          -std::numeric_limits<double>::infinity(), 1e300, -1.0};
  const int damages = data.ConsumeIntegralInRange(0, 16);
  for (int i = 0; i < damages && !bytes.empty(); ++i) {
    const std::size_t at = data.ConsumeIntegralInRange<std::size_t>(0, bytes.size() - 1);
    if (data.ConsumeBool() || at + 8 > bytes.size()) {
      bytes[at] = data.ConsumeIntegral<std::uint8_t>();
    } else {
      // SQLite stores a REAL as a big-endian IEEE 754 double.
      const double v = odd_values[data.ConsumeIntegralInRange<std::size_t>(0, std::size(odd_values) - 1)];
      std::uint64_t u = 0;
      std::memcpy(&u, &v, sizeof u);
      for (int b = 0; b < 8; ++b) bytes[at + b] = static_cast<std::uint8_t>(u >> (56 - 8 * b));
    }
  }
  if (data.ConsumeBool()) bytes.resize(data.ConsumeIntegralInRange<std::size_t>(0, bytes.size()));
  std::filesystem::remove(file);
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
}

}  // namespace sunfleet::fuzz
