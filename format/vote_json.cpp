#include "format/vote_json.hpp"

#include <nlohmann/json.hpp>

namespace sm::format {

using nlohmann::json;

std::string to_json(const ops::HistoryVote& v, const std::string& output) {
  json ties = json::array();
  for (const auto& t : v.vote.ties) {
    json row{{"id", t.id},         {"kind", t.kind},     {"entity", t.entity},
             {"base", t.base},     {"values", t.values},
             {"choice", t.choice ? json(ops::vote_choice_name(*t.choice)) : json(nullptr)}};
    if (!t.elements.empty()) row["supervertices"] = t.elements;
    ties.push_back(std::move(row));
  }
  json agreement = json::array();
  for (const auto& a : v.vote.agreement)
    agreement.push_back({{"region", model::id_to_hex(raw(a.region))}, {"agreed", a.agreed}, {"supervertices", a.supervertices}});
  return json{{"merged", v.history.has_value()},
              {"output", v.history ? json(output) : json(nullptr)},
              {"annotators", v.vote.annotators},
              {"ties", ties},
              {"unresolved", v.vote.unresolved},
              {"agreement", agreement}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string to_json(const ops::AgreementReport& r, const std::vector<std::string>& names) {
  json pairs = json::array();
  for (const auto& p : r.pairs) pairs.push_back({{"a", names.at(p.a)}, {"b", names.at(p.b)}, {"oce", p.oce}});
  json classes = json::array();
  for (const auto& c : r.classes) classes.push_back({{"label", c.label}, {"annotators", c.annotators}, {"agreement", c.agreement}});
  return json{{"pairs", pairs},
              {"mean_oce", r.mean_oce},
              {"classes", classes},
              {"fleiss_kappa", r.fleiss_kappa ? json(*r.fleiss_kappa) : json(nullptr)},
              {"observed", r.observed},
              {"expected", r.expected},
              {"items", r.items}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace sm::format
