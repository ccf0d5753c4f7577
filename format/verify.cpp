#include "format/verify.hpp"

#include "format/document_store.hpp"

namespace sm::format {

std::vector<VerifyCheck> verify_document(const std::filesystem::path& path) {
  std::vector<VerifyCheck> checks;
  auto file = load_document(path);
  if (!file) {
    checks.push_back({"file", false, file.error().what()});
    return checks;
  }
  checks.push_back({"file", true, "checksums, structure and recorded content hash agree"});

  auto store = DocumentStore::open(path, OpenMode::read);
  if (!store) {
    checks.push_back({"journal", false, store.error().what()});
    return checks;
  }
  const auto& report = store->journal_report();
  checks.push_back({"journal", report.problem.empty(),
                    report.problem.empty() ? std::to_string(report.replayed) + " journaled changes apply"
                                           : report.problem});

  const ops::History& h = store->history();
  Status base = h.base().check_invariants();
  Status current = h.current().check_invariants();
  checks.push_back({"invariants", base.ok() && current.ok(),
                    !base.ok()      ? "base: " + base.error().what()
                    : !current.ok() ? "current: " + current.error().what()
                                    : "base and current states satisfy every invariant"});

  auto replayed = h.replay();
  if (!replayed) {
    checks.push_back({"replay", false, replayed.error().what()});
  } else {
    const bool same = replayed->content_hash() == h.current().content_hash();
    checks.push_back({"replay", same,
                      same ? "replaying " + std::to_string(h.version()) + " changes from the base reproduces content hash " +
                                 model::id_to_hex(h.current().content_hash())
                           : "replay gives content hash " + model::id_to_hex(replayed->content_hash()) +
                                 ", the document holds " + model::id_to_hex(h.current().content_hash())});
  }
  return checks;
}

}  // namespace sm::format
