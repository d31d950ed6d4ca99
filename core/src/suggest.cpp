#include <noisebench/suggest.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <numeric>

namespace noisebench {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

}  // namespace

std::string closest(std::string_view name, const std::vector<std::string>& candidates) {
  // Nothing is close to nothing; case does not count ("PSO" is 'pso').
  if (name.empty()) return {};
  const std::string key = lower(name);
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(key, lower(c));
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  if (!best.empty() || key.size() < 3) return best;
  // A part of a longer name ("gauss" for gaussian, "bobyqa" for
  // nlopt_bobyqa, "nelder_mead" for nlopt_neldermead): the one candidate
  // that starts with it, else the one that contains it, '_' and '-' aside.
  const auto bare = [](std::string s) {
    std::erase_if(s, [](char c) { return c == '_' || c == '-'; });
    return s;
  };
  const std::string part = bare(key);
  if (part.empty()) return {};
  for (const bool prefix : {true, false}) {
    std::string only;
    int found = 0;
    for (const auto& c : candidates) {
      const std::string b = bare(lower(c));
      if (prefix ? b.starts_with(part) : b.find(part) != std::string::npos) {
        only = c;
        ++found;
      }
    }
    if (found == 1) return only;
    if (found > 1) return {};
  }
  return {};
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string c = closest(name, candidates);
  return c.empty() ? std::string() : "; did you mean '" + c + "'?";
}

std::string show_name(std::string_view name) {
  constexpr std::size_t kKeep = 56;
  std::string s = nlohmann::json(std::string(name)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  s = s.substr(1, s.size() - 2);  // without the quotes; '"' and '\\' stay escaped
  if (s.size() <= kKeep + 3) return s;
  // Cut at a character boundary, and never inside an escape.
  std::size_t cut = kKeep;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  if (const auto esc = s.rfind('\\', cut); esc != std::string::npos && cut - esc < 6) cut = esc;
  return fmt::format("{}... ({} bytes)", s.substr(0, cut), name.size());
}

std::string pointer_token(std::string_view key) {
  std::string token;
  for (const char c : key) {
    if (c == '~')
      token += "~0";
    else if (c == '/')
      token += "~1";
    else
      token += c;
  }
  return show_name(token);
}

}  // namespace noisebench
