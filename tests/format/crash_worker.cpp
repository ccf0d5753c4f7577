// Edits a document for the crash test until it is killed: each cycle opens the store, makes a
// few random changes, sometimes saves, and prints each change's id once its call returned
// (that is, once the change is journaled and must survive).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "format/document_store.hpp"
#include "tests/support/random_edits.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: crash_worker DOC SEED\n");
    return 2;
  }
  const std::string path = argv[1];
  const std::uint64_t seed = std::strtoull(argv[2], nullptr, 10);
  sm::testing::RandomEditor editor(seed, 16, 16);
  for (std::uint64_t cycle = 0;; ++cycle) {
    auto store = sm::format::DocumentStore::open(path, sm::format::OpenMode::write);
    if (!store) {
      std::fprintf(stderr, "crash_worker: %s\n", store.error().what().c_str());
      return 1;
    }
    for (int i = 0; i < 4; ++i) {
      auto done = store->edit({"crash", 0, "random", ""}, [&](sm::ops::ChangeBuilder& b) -> sm::Status {
        editor.edit(b);
        return {};
      });
      if (!done) {
        std::fprintf(stderr, "crash_worker: %s\n", done.error().what().c_str());
        return 1;
      }
      if (*done) {
        std::printf("%s\n", (*done)->id.to_string().c_str());
        std::fflush(stdout);
      }
    }
    if (editor.rng()() % 3 == 0) {
      sm::Status saved = store->save();
      if (!saved) {
        std::fprintf(stderr, "crash_worker: %s\n", saved.error().what().c_str());
        return 1;
      }
    }
  }
}
