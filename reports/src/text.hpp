// Small text helpers shared by the report writers (internal header). The
// writers write each file with noisebench::write_file_atomically (results.hpp).
#pragma once

#include <noisebench/results.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace noisebench::reports::detail {

/// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string html_escape(const std::string& s);

/// Escapes LaTeX's special characters (# $ % & _ { } ~ ^ \).
std::string latex_escape(const std::string& s);

/// Escapes the pipe of a Markdown table cell.
std::string md_escape(const std::string& s);

/// Quotes a CSV field when it holds a comma, quote or line break.
std::string csv_field(const std::string& s);

/// A file-name-safe form of a label: [A-Za-z0-9._-] kept, runs of others ->
/// '_', and never a name that starts with '.' (so never "." or "..", which
/// would write into or above the output directory, nor a hidden file): the
/// leading dots become '_'. At most 120 bytes: a longer one is cut to 111
/// and ends in '_' and 8 hex digits of a hash of `s`.
std::string slug(const std::string& s);

/// Calls fn(0) ... fn(n - 1) on `threads` threads (this one among them),
/// each index once. A failure stops the handing out of indices; once every
/// thread has ended, the exception of the lowest index that failed is
/// rethrown here (the one a single thread would meet first).
void for_each_index(unsigned threads, std::size_t n, const std::function<void(std::size_t)>& fn);

/// A number with `digits` significant digits; "-" for NaN.
std::string num(double v, int digits = 4);

/// Full precision for data files ("nan" for NaN, as gnuplot reads it).
std::string full(double v);

}  // namespace noisebench::reports::detail
