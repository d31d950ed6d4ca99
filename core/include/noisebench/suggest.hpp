/// @file suggest.hpp
/// "Did you mean" for names users type: components, fields, parameters.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace noisebench {

/// Levenshtein distance between two strings.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The closest candidate to `name` if it is close enough to be a plausible
/// typo (distance <= max(2, |name| / 3), letter case ignored), else empty;
/// empty for an empty name.
std::string closest(std::string_view name, const std::vector<std::string>& candidates);

/// "; did you mean 'x'?" or "" when nothing is close.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace noisebench
