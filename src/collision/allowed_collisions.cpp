// The allowed-collision matrix by sampling (contract in allowed_collisions.hpp).
#include "telegrasp/collision/allowed_collisions.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {

bool AllowedCollisions::allowed(int a, int b) const {
  if (a > b) std::swap(a, b);
  for (const Entry& e : entries)
    if (e.link_a == a && e.link_b == b) return true;
  return false;
}

const char* AllowedCollisions::to_string(Reason r) {
  switch (r) {
    case Reason::kAdjacent: return "adjacent";
    case Reason::kDefault: return "default";
    case Reason::kAlways: return "always";
  }
  return "?";
}

AllowedCollisions compute_allowed_collisions(const HandModel& model, const AllowedCollisionOptions& options) {
  AllowedCollisions acm;
  const int nl = static_cast<int>(model.links.size());
  // Rigid groups: links joined through fixed joints.
  std::vector<int> group(static_cast<size_t>(nl));
  for (int l = 0; l < nl; ++l) {
    int g = l;
    while (g > 0) {
      const Joint& j = model.joints[static_cast<size_t>(model.links[static_cast<size_t>(g)].parent_joint)];
      if (j.movable()) break;
      g = j.parent_link;
    }
    group[static_cast<size_t>(l)] = g;
  }
  auto parent_group = [&](int g) {
    if (g == 0) return -1;
    const Joint& j = model.joints[static_cast<size_t>(model.links[static_cast<size_t>(g)].parent_joint)];
    return group[static_cast<size_t>(j.parent_link)];
  };
  std::set<std::pair<int, int>> done;
  auto add = [&](int a, int b, AllowedCollisions::Reason r) {
    if (a > b) std::swap(a, b);
    if (a == b || done.count({a, b})) return;
    done.insert({a, b});
    acm.entries.push_back({a, b, r});
  };
  for (int a = 0; a < nl; ++a)
    for (int b = a + 1; b < nl; ++b) {
      const int ga = group[static_cast<size_t>(a)], gb = group[static_cast<size_t>(b)];
      if (ga == gb || parent_group(ga) == gb || parent_group(gb) == ga) add(a, b, AllowedCollisions::Reason::kAdjacent);
    }
  // Contacts by the checker with only the adjacent pairs allowed.
  CollisionChecker cc(model, acm);
  std::vector<std::pair<int, int>> pairs;
  std::map<std::pair<int, int>, int> at_home, sampled;
  cc.set_configuration(model.home_actuators());
  cc.colliding_pairs(pairs, options.default_margin_m);
  for (const auto& pr : pairs) ++at_home[pr];
  for (const auto& [pr, c] : at_home) add(pr.first, pr.second, AllowedCollisions::Reason::kDefault);
  std::mt19937_64 rng(options.seed);
  for (int n = 0; n < options.samples; ++n) {
    cc.set_configuration(random_actuators(model, rng));
    cc.colliding_pairs(pairs, 0.0);
    for (const auto& pr : pairs) ++sampled[pr];
  }
  for (const auto& [pr, c] : sampled)
    if (c >= options.always_fraction * options.samples) add(pr.first, pr.second, AllowedCollisions::Reason::kAlways);
  std::sort(acm.entries.begin(), acm.entries.end(),
            [](const auto& x, const auto& y) { return std::tie(x.link_a, x.link_b) < std::tie(y.link_a, y.link_b); });
  return acm;
}

}  // namespace telegrasp
