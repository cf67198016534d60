#include "sunfleet/bounded_json/parse.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace sunfleet::bounded_json {

std::string limit_problem(std::string_view text, const Limits& limits) {
  if (text.size() > limits.max_bytes) {
    return std::to_string(text.size()) + " bytes, more than the limit of " + std::to_string(limits.max_bytes);
  }
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limits.max_depth) {
        return "nested deeper than " + std::to_string(limits.max_depth) + " levels at byte " + std::to_string(i);
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {};
}

nlohmann::json parse(std::string_view text, const std::string& source, const Limits& limits) {
  if (const std::string problem = limit_problem(text, limits); !problem.empty()) {
    throw std::invalid_argument(source + ": refused: " + problem);
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const bool at_end = e.byte >= text.size();
    throw std::invalid_argument(source + ": not valid JSON" + (at_end ? " (the file ends early: truncated?)" : "") +
                                ": at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double is reported by nlohmann as out_of_range.
    throw std::invalid_argument(source + ": not valid JSON: " + e.what());
  }
}

nlohmann::json read_file(const std::filesystem::path& file, const Limits& limits) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) throw std::invalid_argument(file.string() + ": cannot be read: " + error.message());
  if (size > limits.max_bytes) {
    throw std::invalid_argument(file.string() + ": refused: " + std::to_string(size) +
                                " bytes, more than the limit of " + std::to_string(limits.max_bytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be opened");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw std::invalid_argument(file.string() + ": cannot be read");
  return parse(text, file.string(), limits);
}

}  // namespace sunfleet::bounded_json
