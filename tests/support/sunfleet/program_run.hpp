#pragma once
// A sunfleet program run to its end as an operator runs it: its exit code and its output.

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <sunfleet/process/child.hpp>

#include "sunfleet/test_files.hpp"
#include "sunfleet/test_support.hpp"

namespace sunfleet::test {

struct ProgramRun {
  int code = -1;  ///< -1 when it did not end within the time
  std::string output;
};

/// `program` (next to the test) with `args` and `env` on top of this environment, its output
/// into `log`; waits up to `timeout` (scaled()) for it to end.
inline ProgramRun run_program(const std::string& program, const std::vector<std::string>& args,
                              const std::filesystem::path& log, std::map<std::string, std::string> env = {},
                              std::chrono::seconds timeout = std::chrono::seconds(30)) {
  process::Child c(process::sibling_program(program), {.args = args, .env = std::move(env), .log_file = log});
  const auto status = c.wait_for(scaled(timeout));
  return {status ? status->value : -1, read_all(log)};
}

}  // namespace sunfleet::test
