// The table of accepted NLopt algorithms, read from the linked library's own
// enum and names (see algorithms.hpp), and the messages for the refused ones.
#include "algorithms.hpp"

#include <noisebench/error.hpp>
#include <noisebench/suggest.hpp>

#include <algorithm>
#include <cctype>
#include <string_view>

namespace noisebench::nlopt_plugin {

namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The algorithms that call NLopt's random number generator. Praxis draws
// random search directions; the randomised DIRECT-L variants break ties at
// random; MLSL samples random points (its LDS variant uses a Sobol sequence,
// but its local searches may still be random, so it is seeded all the same).
bool uses_random_numbers(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_GN_DIRECT_L_RAND:
    case NLOPT_GN_DIRECT_L_RAND_NOSCAL:
    case NLOPT_LN_PRAXIS:
    case NLOPT_GN_CRS2_LM:
    case NLOPT_GN_MLSL:
    case NLOPT_GN_ISRES:
    case NLOPT_GN_ESCH:
      return true;
    default:
      return false;
  }
}

bool takes_local_optimizer(nlopt_algorithm a) {
  return a == NLOPT_GN_MLSL || a == NLOPT_GN_MLSL_LDS || a == NLOPT_LN_AUGLAG || a == NLOPT_LN_AUGLAG_EQ;
}

bool compiled(nlopt_algorithm a) {
  return std::string_view(nlopt_algorithm_name(a)).find("NOT COMPILED") == std::string_view::npos;
}

std::vector<Algorithm> build_table() {
  std::vector<Algorithm> out;
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i) {
    const auto a = static_cast<nlopt_algorithm>(i);
    const std::string name = nlopt_algorithm_to_string(a);
    if (!(starts_with(name, "GN_") || starts_with(name, "LN_")) || !compiled(a)) continue;
    Algorithm alg{static_cast<nlopt::algorithm>(a), name, nlopt_algorithm_name(a)};
    alg.global = starts_with(name, "GN_");
    alg.needs_local = takes_local_optimizer(a);
    alg.stochastic = uses_random_numbers(a);
    out.push_back(std::move(alg));
  }
  return out;
}

// Every name NLopt knows, accepted or not, for the refusal messages.
std::vector<std::string> every_nlopt_name() {
  std::vector<std::string> out;
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i)
    out.emplace_back(nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(i)));
  return out;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string one_of(const std::vector<std::string>& names) {
  std::string s = "be one of ";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

}  // namespace

const std::vector<Algorithm>& algorithms() {
  static const std::vector<Algorithm> table = build_table();
  return table;
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> out;
  for (const auto& a : algorithms()) out.push_back(a.name);
  return out;
}

const Algorithm& find_algorithm(const std::string& name, const std::string& subject, const std::string& field) {
  for (const auto& a : algorithms()) {
    if (a.name == name) return a;
  }
  const std::string head = subject + ": " + field + " must ";
  const std::string got = ", got " + quoted(name);
  // Accept NLopt's C spelling in the hint: NLOPT_LN_SBPLX, ln_sbplx.
  std::string key = upper(name);
  if (starts_with(key, "NLOPT_")) key = key.substr(6);
  const auto all = every_nlopt_name();
  if (std::find(all.begin(), all.end(), key) != all.end()) {
    const auto a = static_cast<nlopt_algorithm>(nlopt_algorithm_from_string(key.c_str()));
    const std::string title = nlopt_algorithm_name(a);
    if (starts_with(key, "GD_") || starts_with(key, "LD_")) {
      throw ParameterError(head + "be derivative-free (GN_* or LN_*)" + got + " (" + title +
                           "): it needs gradients, which noisy objectives do not have");
    }
    if (!compiled(a)) {
      throw ParameterError(head + "be compiled into the installed NLopt " + nlopt_version_text() + got +
                           " (NLopt lists it as " + title + ")");
    }
    if (key == "G_MLSL" || key == "G_MLSL_LDS") {
      throw ParameterError(head + "name the derivative-free variant" + got + "; use GN_" + key.substr(2) +
                           " with local_algorithm");
    }
    if (key == "AUGLAG" || key == "AUGLAG_EQ") {
      throw ParameterError(head + "name the derivative-free variant" + got + "; use LN_" + key +
                           " with local_algorithm");
    }
    // Accepted under its exact spelling: the names are case-sensitive.
    throw ParameterError(head + one_of(algorithm_names()) + got + "; did you mean '" + key + "'?");
  }
  throw ParameterError(head + one_of(algorithm_names()) + got + did_you_mean(key, algorithm_names()));
}

const Algorithm& find_local_algorithm(const std::string& name, const std::string& subject) {
  const Algorithm& a = find_algorithm(name, subject, "local_algorithm");
  if (a.global || a.needs_local) {
    std::vector<std::string> locals;
    for (const auto& b : algorithms()) {
      if (!b.global && !b.needs_local) locals.push_back(b.name);
    }
    throw ParameterError(subject +
                         ": local_algorithm must be a local algorithm that needs no local optimizer itself (" +
                         one_of(locals).substr(3) + "), got " + quoted(name));
  }
  return a;
}

std::string algorithm_table(const std::string& indent) {
  std::string s;
  for (const auto& a : algorithms()) {
    s += "\n" + indent + a.name + std::string(a.name.size() < 24 ? 24 - a.name.size() : 1, ' ') + a.title;
    if (a.stochastic) s += " [random, seeded per run]";
  }
  return s;
}

std::string nlopt_version_text() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
}

}  // namespace noisebench::nlopt_plugin
