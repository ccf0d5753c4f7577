#include "format/merge_progress.hpp"

#include <capnp/message.h>
#include <capnp/serialize.h>
#include <kj/exception.h>

#include "format/atomic_file.hpp"
#include "format/capnp_codec.hpp"
#include "format/container.hpp"
#include "format/document_file.hpp"

namespace sm::format {

namespace {

kj::StringPtr text(const std::string& s) { return kj::StringPtr(s.c_str(), s.size()); }
std::string str(capnp::Text::Reader t) { return std::string(t.begin(), t.size()); }

using Image = std::shared_ptr<const std::vector<std::byte>>;

Result<Image> image_of(const ops::History& history, const Image& kept) {
  if (kept) return kept;
  auto bytes = encode_document(history);
  if (!bytes) return bytes.error();
  return std::make_shared<const std::vector<std::byte>>(std::move(*bytes));
}

std::vector<std::byte> record_bytes(const MergeProgress& p) {
  capnp::MallocMessageBuilder message;
  auto r = message.initRoot<schema::MergeProgress>();
  r.setOutput(text(p.output));
  r.setTheirsName(text(p.theirs_name));
  r.setPrefer(p.prefer ? ops::choice_name(ops::choice_of(*p.prefer)) : "");
  r.setStartedBy(text(p.started_by));
  r.setStartedMs(p.started_ms);
  r.setBaseGiven(p.base.has_value());
  auto choices = r.initChoices(static_cast<unsigned>(p.choices.size()));
  unsigned i = 0;
  for (const auto& [name, c] : p.choices) {
    auto w = choices[i++];
    w.setConflict(text(name));
    w.setChoice(ops::choice_name(c.choice));
    w.setAuthor(text(c.author));
    w.setTimeMs(c.time_ms);
  }
  auto conflicts = r.initConflicts(static_cast<unsigned>(p.conflicts.size()));
  for (std::size_t k = 0; k < p.conflicts.size(); ++k) {
    const ops::Conflict& c = p.conflicts[k];
    auto w = conflicts[static_cast<unsigned>(k)];
    w.setId(text(c.id));
    w.setKind(text(c.kind));
    w.setEntity(text(c.entity));
    w.setBase(text(c.base));
    w.setOurs(text(c.ours));
    w.setTheirs(text(c.theirs));
    auto svs = w.initSupervertices(static_cast<unsigned>(c.elements.size()));
    for (std::size_t s = 0; s < c.elements.size(); ++s) svs.set(static_cast<unsigned>(s), c.elements[s]);
    w.setChoice(c.choice ? ops::choice_name(*c.choice) : "");
  }
  kj::Array<capnp::word> words = capnp::messageToFlatArray(message);
  auto bytes = words.asBytes();
  return {reinterpret_cast<const std::byte*>(bytes.begin()), reinterpret_cast<const std::byte*>(bytes.end())};
}

Error damaged(const std::string& what, const std::string& where = "section merge record") {
  return Error(ErrorCode::corrupt_data, what, where);
}

// FMT-103: every text as a change's (no NUL), every choice one of the three, every id hex.
Status check_record_text(const std::string& s, const char* field) {
  Status ok = ops::check_text(s, field);
  if (!ok) return damaged(ok.error().message);
  return {};
}

Result<ops::Choice> choice_named(const std::string& s, const std::string& where) {
  const auto c = ops::parse_choice(s);
  if (!c) return damaged("the choice \"" + s.substr(0, 40) + "\" is none of ours, theirs, base", where);
  return *c;
}

Status decode_record(schema::MergeProgress::Reader r, MergeProgress& p, DecodeBudget& budget) {
  p.output = str(r.getOutput());
  p.theirs_name = str(r.getTheirsName());
  p.started_by = str(r.getStartedBy());
  p.started_ms = r.getStartedMs();
  SM_TRY(check_record_text(p.output, "output"));
  SM_TRY(check_record_text(p.theirs_name, "theirs name"));
  SM_TRY(check_record_text(p.started_by, "started by"));
  if (p.output.empty()) return damaged("no output path");
  const std::string prefer = str(r.getPrefer());
  if (!prefer.empty()) {
    auto c = choice_named(prefer, "prefer");
    if (!c) return c.error();
    if (*c == ops::Choice::base) return damaged("prefer is base; only ours or theirs can be preferred");
    p.prefer = *c == ops::Choice::ours ? ops::Side::ours : ops::Side::theirs;
  }
  SM_TRY(budget.take(r.getChoices().size() + r.getConflicts().size(), "choices and conflicts"));
  unsigned i = 0;
  for (auto c : r.getChoices()) {
    const std::string where = "choice " + std::to_string(i++);
    const std::string name = str(c.getConflict());
    if (!ops::is_conflict_name(name)) return damaged("\"" + name.substr(0, 40) + "\" is not a conflict id (4 to 16 hex digits)", where);
    auto choice = choice_named(str(c.getChoice()), where);
    if (!choice) return choice.error();
    MergeChoice m{*choice, str(c.getAuthor()), c.getTimeMs()};
    SM_TRY(check_record_text(m.author, "author"));
    if (!p.choices.emplace(name, std::move(m)).second) return damaged("conflict " + name + " chosen twice", where);
  }
  i = 0;
  for (auto c : r.getConflicts()) {
    const std::string where = "conflict " + std::to_string(i++);
    ops::Conflict k;
    k.id = str(c.getId());
    if (!ops::is_conflict_name(k.id) || k.id.size() != 16) return damaged("\"" + k.id.substr(0, 40) + "\" is not a conflict id", where);
    k.kind = str(c.getKind());
    k.entity = str(c.getEntity());
    k.base = str(c.getBase());
    k.ours = str(c.getOurs());
    k.theirs = str(c.getTheirs());
    for (const std::string* s : {&k.kind, &k.entity, &k.base, &k.ours, &k.theirs}) SM_TRY(check_record_text(*s, "conflict text"));
    SM_TRY(budget.take(c.getSupervertices().size(), "supervertices of a conflict"));
    for (const auto s : c.getSupervertices()) k.elements.push_back(s);
    const std::string choice = str(c.getChoice());
    if (!choice.empty()) {
      auto ch = choice_named(choice, where);
      if (!ch) return ch.error();
      k.choice = *ch;
    }
    p.conflicts.push_back(std::move(k));
  }
  return {};
}

Result<Image> section_image(std::span<const std::byte> file, const SectionTable& table, SectionKind kind) {
  const SectionEntry* entry = table.find(kind);
  if (!entry) return Image{};
  auto s = read_section(file, *entry);
  if (!s) return s.error();
  const auto* data = reinterpret_cast<const std::byte*>(s->words.data());
  return std::make_shared<const std::vector<std::byte>>(data, data + s->size);
}

Result<ops::History> document_in(const Image& image, const char* which) {
  auto h = decode_document(*image);
  if (!h) return h.error().within(std::string("the ") + which + " document inside the merge in progress");
  return h;
}

}  // namespace

Status save_merge_progress(const std::filesystem::path& path, const MergeProgress& progress) {
  auto ours = image_of(*progress.ours, progress.ours_image);
  if (!ours) return ours.error();
  auto theirs = image_of(*progress.theirs, progress.theirs_image);
  if (!theirs) return theirs.error();
  Image base;
  if (progress.base) {
    auto b = image_of(*progress.base, progress.base_image);
    if (!b) return b.error();
    base = *b;
  }
  std::vector<std::byte> state;
  if (progress.merged_so_far) {
    auto s = encode_document(*progress.merged_so_far);
    if (!s) return s.error();
    state = std::move(*s);
  }
  const auto record = record_bytes(progress);
  std::vector<SectionInput> sections{{SectionKind::merge_record, record},
                                     {SectionKind::merge_ours, **ours},
                                     {SectionKind::merge_theirs, **theirs}};
  if (base) sections.push_back({SectionKind::merge_base, *base});
  if (!state.empty()) sections.push_back({SectionKind::merge_state, state});
  // The nested documents are compressed already: the fastest level costs little and finds little.
  auto image = write_container(sections, {1, 2});
  if (!image) return image.error();
  return write_atomically(path, [&](int fd) { return write_all(fd, *image, path.string()); });
}

bool is_merge_progress(const std::filesystem::path& path) {
  auto data = read_file(path);
  if (!data) return false;
  auto table = read_section_table(std::as_bytes(std::span(data->data(), data->size())));
  return table && table->find(SectionKind::merge_record) != nullptr;
}

Result<MergeProgress> load_merge_progress(const std::filesystem::path& path) {
  auto data = read_file(path);
  if (!data) return data.error();
  const auto file = std::as_bytes(std::span(data->data(), data->size()));
  auto table = read_section_table(file);
  if (!table) return table.error().within(path.string());
  if (!table->find(SectionKind::merge_record))
    return Error(ErrorCode::invalid_argument, "not a merge in progress (it has no merge record)", path.string());
  for (auto kind : {SectionKind::merge_ours, SectionKind::merge_theirs})
    if (!table->find(kind))
      return Error(ErrorCode::corrupt_data, std::string("the ") + section_name(std::uint32_t(kind)) + " section is missing",
                   path.string());
  MergeProgress p;
  DecodeBudget budget(file.size());
  {
    auto s = read_section(file, *table->find(SectionKind::merge_record));
    if (!s) return s.error().within(path.string());
    try {
      if (s->size % 8 != 0) return damaged("message is not whole words").within(path.string());
      kj::ArrayPtr<const capnp::word> words(reinterpret_cast<const capnp::word*>(s->words.data()), s->size / 8);
      capnp::FlatArrayMessageReader reader(words, reader_options(words.size()));
      Status ok = decode_record(reader.getRoot<schema::MergeProgress>(), p, budget);
      if (!ok) return ok.error().within(path.string());
    } catch (const kj::Exception& e) {
      return damaged(std::string("malformed message: ") + e.getDescription().cStr()).within(path.string());
    }
  }
  const bool base_given = table->find(SectionKind::merge_base) != nullptr;
  auto ours = section_image(file, *table, SectionKind::merge_ours);
  if (!ours) return ours.error().within(path.string());
  auto theirs = section_image(file, *table, SectionKind::merge_theirs);
  if (!theirs) return theirs.error().within(path.string());
  auto o = document_in(*ours, "ours");
  if (!o) return o.error().within(path.string());
  auto t = document_in(*theirs, "theirs");
  if (!t) return t.error().within(path.string());
  p.ours = std::move(*o);
  p.theirs = std::move(*t);
  p.ours_image = *ours;
  p.theirs_image = *theirs;
  if (base_given) {
    auto base = section_image(file, *table, SectionKind::merge_base);
    if (!base) return base.error().within(path.string());
    auto b = document_in(*base, "base");
    if (!b) return b.error().within(path.string());
    p.base = std::move(*b);
    p.base_image = *base;
  }
  return p;
}

}  // namespace sm::format
