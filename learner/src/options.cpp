#include "goalbench/learner/options.hpp"

#include <cstdio>

namespace goalbench::learner {

std::string join_choices(const std::vector<std::string>& choices) {
  std::string s;
  for (std::size_t i = 0; i < choices.size(); ++i)
    s += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return s;
}

namespace detail {

std::string format_bound(double v) {
  char text[32];
  if (v == std::floor(v) && std::abs(v) < 1e15)
    std::snprintf(text, sizeof text, "%.0f", v);
  else
    std::snprintf(text, sizeof text, "%.15g", v);
  return text;
}

std::string kebab_flag(const std::string& name) {
  std::string flag = "--" + name.substr(name.rfind('.') + 1);
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

}  // namespace detail
}  // namespace goalbench::learner
