#include "navbench/node/bad_input.hpp"

#include <iostream>

namespace navbench::node {

void BadInputReport::reject(const std::string& kind, const std::string& detail) {
  const std::int64_t count = ++counts_[kind];
  if (count == 1) {
    std::cerr << program_ << ": rejected input [" << kind << "]: " << detail
              << " (further rejections of this kind are counted, not printed)" << std::endl;
  }
}

std::int64_t BadInputReport::total() const {
  std::int64_t sum = 0;
  for (const auto& [kind, count] : counts_) sum += count;
  return sum;
}

std::string BadInputReport::summary() const {
  std::string out;
  for (const auto& [kind, count] : counts_) {
    out += "  rejected " + kind + ": " + std::to_string(count) + "\n";
  }
  return out;
}

}  // namespace navbench::node
