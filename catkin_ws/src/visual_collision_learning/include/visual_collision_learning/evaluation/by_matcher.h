#pragma once

#include "visual_collision_learning/common/json.h"

#include <initializer_list>
#include <set>
#include <string>
#include <utility>

namespace visual_collision_learning {
namespace evaluation {

/// The `by_matcher` object of a metrics.json block: {<matcher>: rates_of(<matcher>)} for `primary_matcher` and
/// every matcher keyed in `per_matcher` (a map by matcher name), in name order; the primary matcher is always
/// among them, with or without data.
template <typename PerMatcher, typename RatesOf>
Json byMatcher(const std::string& primary_matcher, const PerMatcher& per_matcher, RatesOf rates_of) {
  std::set<std::string> matchers{primary_matcher};
  for (const auto& kv : per_matcher) matchers.insert(kv.first);
  Json by = Json::object();
  for (const std::string& m : matchers) by[m] = rates_of(m);
  return by;
}

/// A per-matcher block of metrics.json, its keys in this order: those of rates_of(primary_matcher), `matcher`
/// (the primary matcher's name), the `extra` members, then `by_matcher` (see byMatcher()).
template <typename PerMatcher, typename RatesOf>
Json matcherBlock(const std::string& primary_matcher, const PerMatcher& per_matcher, RatesOf rates_of,
                  std::initializer_list<std::pair<const char*, Json>> extra = {}) {
  Json block = rates_of(primary_matcher);
  block["matcher"] = primary_matcher;
  for (const auto& kv : extra) block[kv.first] = kv.second;
  block["by_matcher"] = byMatcher(primary_matcher, per_matcher, rates_of);
  return block;
}

}  // namespace evaluation
}  // namespace visual_collision_learning
