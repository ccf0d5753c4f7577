#pragma once
// JSON of a vote of several annotators and of their agreement (--json of `merge --strategy vote`
// and `eval agreement`, spec/cli.md CLI-107, CLI-108).

#include <string>

#include "ops/agreement.hpp"
#include "ops/vote.hpp"

namespace sm::format {

std::string to_json(const ops::HistoryVote& vote, const std::string& output);
std::string to_json(const ops::AgreementReport& report, const std::vector<std::string>& names);

}  // namespace sm::format
