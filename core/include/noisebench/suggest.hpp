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
/// typo (distance <= max(2, |name| / 3), letter case ignored); else, for a
/// name of 3 or more characters, the one candidate that starts with it, or
/// the one that contains it ('_' and '-' aside: "nelder_mead" finds
/// nlopt_neldermead); else empty. Empty for an empty name.
std::string closest(std::string_view name, const std::vector<std::string>& candidates);

/// "; did you mean 'x'?" or "" when nothing is close.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

/// A name from the input (a key, a plugin name) for an error message, on
/// one line: control characters escaped as in JSON (a newline as \n, a NUL
/// as \u0000), invalid UTF-8 replaced, and a name of more than 59 bytes,
/// once escaped, cut to 56 with its length: "abc... (100000 bytes)".
std::string show_name(std::string_view name);

/// `key` as one reference token of a JSON pointer (RFC 6901: "~" as "~0",
/// "/" as "~1"), shown as show_name shows names.
std::string pointer_token(std::string_view key);

}  // namespace noisebench
