// Reading a system file's YAML nodes with their places: every value and expression read through it, and every
// failure named "<file>:<line>:<column>: <what>".
#pragma once

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ginac/ginac.h>
#include <yaml-cpp/yaml.h>

#include "lagrangian_sim/symbolic/expression_parser.h"
#include "lagrangian_sim/symbolic/system_file.h"

namespace lagrangian_sim
{
/// The one of `names` nearest `typed` by edit distance (Levenshtein's: insertions, deletions, substitutions), if it
/// is near enough to be a slip (at most a third of the longer name's letters, and at most 3), else empty.
inline std::string nearestName(const std::string& typed, const std::vector<std::string>& names)
{
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& name : names)
  {
    std::vector<std::size_t> row(name.size() + 1);
    for (std::size_t j = 0; j <= name.size(); ++j)
      row[j] = j;
    for (std::size_t i = 1; i <= typed.size(); ++i)
    {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= name.size(); ++j)
      {
        const std::size_t above = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (typed[i - 1] == name[j - 1] ? 0 : 1)});
        diagonal = above;
      }
    }
    const std::size_t d = row[name.size()];
    if (d < best_distance && d <= std::min<std::size_t>(3, std::max(typed.size(), name.size()) / 3))
    {
      best = name;
      best_distance = d;
    }
  }
  return best;
}

// Where a node is, and what went wrong there: "<source>:<line>:<column>: <what>" (1-based, as editors count).
class YamlReader
{
public:
  /// Every expression read is added to `expressions`, with its place.
  YamlReader(std::string source, std::vector<SystemFileExpression>& expressions)
      : source_(std::move(source)), expressions_(&expressions)
  {
  }

  /// "<source>:<line>:<column>" of a node.
  std::string place(const YAML::Node& at) const
  {
    const YAML::Mark m = at.Mark();
    std::ostringstream out;
    out << source_;
    if (m.line >= 0)
      out << ":" << m.line + 1 << ":" << m.column + 1;
    return out.str();
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const
  {
    throw std::invalid_argument(place(at) + ": " + what);
  }

  /// How a list's entry is named in messages: "<kind> '<its name>'" where it has a name, else "<kind> <number>"
  /// (from 1).
  static std::string entry(const YAML::Node& n, const std::string& kind, std::size_t index)
  {
    if (n.IsMap() && n["name"] && n["name"].IsScalar())
      return kind + " '" + n["name"].as<std::string>() + "'";
    return kind + " " + std::to_string(index + 1);
  }

  // The keys of a mapping, each one of `allowed`.
  void keys(const YAML::Node& map, const std::string& what, const std::vector<std::string>& allowed) const
  {
    if (!map.IsMap())
      fail(map, what + " must be a mapping");
    for (const auto& kv : map)
    {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      {
        std::string list;
        for (const auto& a : allowed)
          list += (list.empty() ? "" : ", ") + a;
        const std::string nearest = nearestName(key, allowed);
        fail(kv.first, "unknown key '" + key + "' in " + what +
                           (nearest.empty() ? "" : ": did you mean '" + nearest + "'?") + " (known: " + list + ")");
      }
    }
  }

  std::string text(const YAML::Node& n, const std::string& what) const
  {
    if (!n.IsScalar())
      fail(n, what + " must be a single value");
    return n.as<std::string>();
  }

  double number(const YAML::Node& n, const std::string& what) const
  {
    const std::string t = text(n, what);
    double v = 0.0;
    try
    {
      v = parseNumber(what, t);
    }
    catch (const std::invalid_argument& e)
    {
      fail(n, e.what());
    }
    if (!std::isfinite(v))
      fail(n, what + " must be finite, got '" + t + "'");
    return v;
  }

  std::string name(const YAML::Node& n, const std::string& what) const
  {
    static const std::regex identifier("[A-Za-z][A-Za-z0-9_]*");
    const std::string t = text(n, what);
    if (!std::regex_match(t, identifier))
      fail(n, what + " '" + t + "' must be a name: a letter, then letters, digits or '_'");
    return t;
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& what, std::size_t size) const
  {
    if (!n.IsSequence() || n.size() != size)
      fail(n, what + " must be a list of " + std::to_string(size) + " numbers (one per coordinate)");
    std::vector<double> v;
    for (std::size_t i = 0; i < size; ++i)
      v.push_back(number(n[i], what + "[" + std::to_string(i) + "]"));
    return v;
  }

  // An expression over the symbols in `known` (the ones its key may use), by GiNaC's parser.
  GiNaC::ex expression(const YAML::Node& n, const std::string& what, const GiNaC::symtab& known) const
  {
    const std::string t = text(n, what);
    GiNaC::ex e;
    try
    {
      GiNaC::parser reader(known, false);  // unknown names become new symbols, found and named below
      e = exactNumbers(parseExpression(reader, t));
    }
    catch (const std::invalid_argument& err)
    {
      fail(n, what + " '" + expressionExcerpt(t) + "' does not parse: " + err.what());
    }
    std::set<std::string> unknown;
    for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (GiNaC::is_a<GiNaC::symbol>(*it) && !known.count(GiNaC::ex_to<GiNaC::symbol>(*it).get_name()))
        unknown.insert(GiNaC::ex_to<GiNaC::symbol>(*it).get_name());
    if (!unknown.empty())
    {
      const std::string first = *unknown.begin();
      std::string list;
      for (const auto& [k, _] : known)
        list += (list.empty() ? "" : ", ") + k;
      fail(n,
           what + " '" + expressionExcerpt(t) + "' uses the unknown symbol '" + first + "' (known here: " + list + ")");
    }
    expressions_->push_back({place(n) + ": " + what, e});
    return e;
  }

private:
  std::string source_;
  std::vector<SystemFileExpression>* expressions_;
};

}  // namespace lagrangian_sim
