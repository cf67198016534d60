// A stand-in for libFuzzer's driver, so that CI (gcc, no sanitizers) gives every fuzz target a
// short run: each file named on the command line (a folder: each file in it) is fed as it is,
// then inputs made from them by random edits (bytes overwritten, inserted, erased, repeated, the
// end cut), from a fixed seed so that a failure repeats, until --seconds have passed. It has no
// coverage guidance; `./scripts/run fuzz` is the real search. A failing input is written to
// fuzz-failure-<target> in the working directory before the exception is rethrown.
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;
constexpr std::size_t kMaxLength = 1 << 16;

Bytes read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Bytes mutate(Bytes b, std::mt19937_64& rng) {
  const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % (n + 1)); };
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(b.size());
    switch (rng() % 6) {
      case 0:
        if (at < b.size()) b[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 1:
        if (at < b.size()) b[at] = static_cast<std::uint8_t>(rng());
        break;
      case 2:
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), 1 + pick(16), static_cast<std::uint8_t>(rng()));
        break;
      case 3:
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at),
                b.begin() + static_cast<std::ptrdiff_t>(std::min(b.size(), at + 1 + pick(16))));
        break;
      case 4: {
        // A stretch repeated: deep nesting and long lists grow from a few bytes.
        const std::size_t n = std::min(b.size() - at, 1 + pick(32));
        const Bytes piece(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
        for (std::size_t k = 1 + pick(64); k > 0; --k) b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), piece.begin(), piece.end());
        break;
      }
      default:
        b.resize(at);
        break;
    }
  }
  if (b.size() > kMaxLength) b.resize(kMaxLength);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3.0;
  std::vector<Bytes> pool;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (fs::is_directory(arg)) {
      for (const auto& entry : fs::directory_iterator(arg)) pool.push_back(read(entry.path()));
    } else {
      pool.push_back(read(arg));
    }
  }
  const std::string target = fs::path(argv[0]).filename().string();
  if (pool.empty()) pool.emplace_back();
  std::mt19937_64 rng(20261224);
  long runs = 0;
  const auto run = [&](const Bytes& input) {
    try {
      LLVMFuzzerTestOneInput(input.data(), input.size());
      ++runs;
    } catch (...) {
      std::ofstream("fuzz-failure-" + target, std::ios::binary)
          .write(reinterpret_cast<const char*>(input.data()), static_cast<std::streamsize>(input.size()));
      std::cerr << target << ": input " << runs << " (" << input.size() << " bytes) threw; written to fuzz-failure-"
                << target << "\n";
      throw;
    }
  };
  for (const Bytes& input : pool) run(input);
  const std::size_t seeds = pool.size();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    Bytes next = mutate(pool[rng() % pool.size()], rng);
    run(next);
    // Keep a few edited inputs as parents, so that edits pile up over the run.
    if (pool.size() < seeds + 256 && rng() % 16 == 0) pool.push_back(std::move(next));
  }
  std::cout << target << ": " << runs << " inputs (" << seeds << " seeds) in " << seconds << " s, none failed\n";
  return 0;
}
