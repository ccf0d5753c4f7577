#include "app/label_panel.hpp"

#include <wx/bitmap.h>
#include <wx/button.h>
#include <wx/choicdlg.h>
#include <wx/colordlg.h>
#include <wx/config.h>
#include <wx/filedlg.h>
#include <wx/dcmemory.h>
#include <wx/imaglist.h>
#include <wx/sizer.h>
#include <wx/textdlg.h>

#include <algorithm>

#include "app/ui_text.hpp"
#include "format/label_specs.hpp"
#include "ops/label_set.hpp"

namespace sm::app {

namespace {
constexpr int kSwatch = 14;

wxBitmap swatch(const model::Rgb8& c) {
  wxBitmap bitmap(kSwatch, kSwatch);
  wxMemoryDC dc(bitmap);
  dc.SetBackground(wxBrush(wxColour(c[0], c[1], c[2])));
  dc.Clear();
  dc.SetPen(*wxBLACK_PEN);
  dc.SetBrush(*wxTRANSPARENT_BRUSH);
  dc.DrawRectangle(0, 0, kSwatch, kSwatch);
  return bitmap;
}

// The pins live in the user's settings (app state, never history): one entry per key.
constexpr const char* kKeysPath = "/LabelKeys/";

LabelKeys load_keys() {
  std::vector<std::string> lines;
  for (int s = 1; s <= LabelKeys::kSlots; ++s)
    lines.push_back(wxConfigBase::Get()->Read(wxString::Format("%s%d", kKeysPath, s), "").utf8_string());
  return LabelKeys::from_lines(lines);
}

void save_keys(const LabelKeys& keys) {
  const auto lines = keys.to_lines();
  for (int s = 1; s <= LabelKeys::kSlots; ++s)
    wxConfigBase::Get()->Write(wxString::Format("%s%d", kKeysPath, s), wxString::FromUTF8(lines[static_cast<std::size_t>(s - 1)]));
  wxConfigBase::Get()->Flush();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

LabelPanel::LabelPanel(wxWindow* parent, DocumentSession& session, std::function<void(model::LabelId)> assign,
                       std::function<void(const std::string&, const Error&)> failed,
                       std::function<void(const std::string&)> said, std::function<void()> keys_changed)
    : wxPanel(parent), session_(session), assign_(std::move(assign)), failed_(std::move(failed)), loaded_(std::move(said)),
      keys_changed_(std::move(keys_changed)), keys_(load_keys()) {
  auto* sizer = new wxBoxSizer(wxVERTICAL);
  search_ = new wxSearchCtrl(this, wxID_ANY);
  search_->SetDescriptiveText("Search labels");
  sizer->Add(search_, 0, wxEXPAND | wxALL, 4);
  list_ = new wxListCtrl(this, wxID_ANY, wxDefaultPosition, wxDefaultSize, wxLC_REPORT | wxLC_SINGLE_SEL);
  list_->AppendColumn("Key", wxLIST_FORMAT_LEFT, 40);
  list_->AppendColumn("Label", wxLIST_FORMAT_LEFT, 180);
  sizer->Add(list_, 1, wxEXPAND | wxLEFT | wxRIGHT, 4);
  auto* buttons = new wxGridSizer(0, 3, 2, 2);
  auto button = [&](const wxString& text, std::function<void()> action) {
    auto* b = new wxButton(this, wxID_ANY, text, wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
    b->Bind(wxEVT_BUTTON, [action](wxCommandEvent&) { action(); });
    buttons->Add(b, 0, wxEXPAND);
  };
  button(ui("Assign"), [this] {
    if (auto l = current()) assign_(*l);
  });
  button(ui("New…"), [this] { create_label(); });
  button(ui("Rename…"), [this] { rename_label(); });
  button(ui("Colour…"), [this] { recolor_label(); });
  button(ui("Delete"), [this] { delete_label(); });
  button(ui("Clear"), [this] { assign_(model::LabelId::none); });
  button(ui("Load TSV…"), [this] { load_labels(); });
  button(ui("Key…"), [this] { pin_dialog(); });
  sizer->Add(buttons, 0, wxEXPAND | wxALL, 4);
  SetSizer(sizer);
  search_->Bind(wxEVT_TEXT, [this](wxCommandEvent&) { refill(); });
  list_->Bind(wxEVT_LIST_ITEM_ACTIVATED, [this](wxListEvent& e) {
    if (static_cast<std::size_t>(e.GetIndex()) < shown_.size()) assign_(shown_[static_cast<std::size_t>(e.GetIndex())]);
  });
}

void LabelPanel::document_changed() { refill(); }

void LabelPanel::document_opened() {
  if (session_.is_open() && keys_.adopt_small_label_set(session_.document())) keys_edited();
}

void LabelPanel::refill() {
  const auto keep = current();
  list_->DeleteAllItems();
  shown_.clear();
  auto* images = new wxImageList(kSwatch, kSwatch, false);
  if (session_.is_open()) {
    // APP-32: exact matches first, then prefixes, word prefixes, substrings. The keys are the
    // pins (APP-31), whatever the order.
    for (const model::LabelId id : ranked_labels(session_.document(), search_->GetValue().utf8_string())) {
      const model::Label* l = session_.document().label(id);
      const long row = static_cast<long>(shown_.size());
      const int image = images->Add(swatch(l->color));
      const auto slot = keys_.slot_of(l->name);
      list_->InsertItem(row, slot ? wxString::Format("%d", *slot) : wxString(), image);
      list_->SetItem(row, 1, wxString::FromUTF8(l->name));
      shown_.push_back(l->id);
      if (keep && *keep == l->id) list_->SetItemState(row, wxLIST_STATE_SELECTED, wxLIST_STATE_SELECTED);
    }
  }
  list_->AssignImageList(images, wxIMAGE_LIST_SMALL);
}

void LabelPanel::set_search(const std::string& text) { search_->SetValue(wxString::FromUTF8(text)); }

void LabelPanel::focus_search() { search_->SetFocus(); }

void LabelPanel::keys_edited() {
  save_keys(keys_);
  refill();
  if (keys_changed_) keys_changed_();
}

void LabelPanel::pin(int slot, const std::string& name) {
  keys_.pin(slot, name);
  keys_edited();
}

void LabelPanel::pin_dialog() {
  const auto id = current();
  if (!id || !session_.is_open()) return;
  const std::string name = session_.document().label(*id)->name;
  wxArrayString choices;
  for (int s = 1; s <= LabelKeys::kSlots; ++s)
    choices.Add(wxString::FromUTF8(std::to_string(s) + "   " + (keys_.pinned(s).empty() ? "(free)" : keys_.pinned(s))));
  choices.Add("No key");
  wxSingleChoiceDialog ask(this, wxString::FromUTF8("Which key assigns “" + name + "”?"), "Label key", choices);
  if (const auto slot = keys_.slot_of(name)) ask.SetSelection(*slot - 1);
  if (ask.ShowModal() != wxID_OK) return;
  const int chosen = ask.GetSelection() + 1;
  if (chosen > LabelKeys::kSlots) {
    if (const auto slot = keys_.slot_of(name)) keys_.unpin(*slot);
    keys_edited();
    return;
  }
  pin(chosen, name);
}

std::optional<model::LabelId> LabelPanel::current() const {
  const long row = list_->GetNextItem(-1, wxLIST_NEXT_ALL, wxLIST_STATE_SELECTED);
  if (row < 0 || static_cast<std::size_t>(row) >= shown_.size()) return std::nullopt;
  return shown_[static_cast<std::size_t>(row)];
}

bool LabelPanel::run(const std::string& title, const std::function<Status(ops::ChangeBuilder&)>& edit) {
  Status s = session_.edit(title, edit);
  if (!s) failed_("Cannot " + lower(title.substr(0, 1)) + title.substr(1), s.error());
  return s.ok();
}

void LabelPanel::create_label() {
  if (!session_.is_open()) return;
  wxTextEntryDialog ask(this, "Name of the new label:", "New label");
  if (ask.ShowModal() != wxID_OK || ask.GetValue().empty()) return;
  create_label(ask.GetValue().utf8_string());
}

void LabelPanel::create_label(const std::string& name) {
  if (!session_.is_open()) return;
  if (!run("Create label " + name, [&](ops::ChangeBuilder& b) -> Status {
        auto id = ops::create_label(b, ops::LabelSpec{name, std::nullopt, std::nullopt, std::nullopt});
        if (!id) return id.error();
        return {};
      }))
    return;
  // APP-31: the first free key, so the new label is one key press away at once.
  const auto slot = keys_.pin_to_free_slot(name);
  keys_edited();
  loaded_("Created label " + name + (slot ? " — key " + std::to_string(*slot) : " — every key is taken (Key… pins it)"));
}

void LabelPanel::rename_label() {
  const auto id = current();
  if (!id || !session_.is_open()) return;
  const model::Label* l = session_.document().label(*id);
  wxTextEntryDialog ask(this, "New name:", "Rename label", wxString::FromUTF8(l->name));
  if (ask.ShowModal() != wxID_OK || ask.GetValue().empty()) return;
  const std::string name = ask.GetValue().utf8_string();
  const std::string old = l->name;
  if (!run("Rename label " + old + " to " + name, [&](ops::ChangeBuilder& b) { return b.rename_label(*id, name); })) return;
  if (const auto slot = keys_.slot_of(old)) pin(*slot, name);  // the key follows its label
}

void LabelPanel::recolor_label() {
  const auto id = current();
  if (!id || !session_.is_open()) return;
  const model::Label* l = session_.document().label(*id);
  wxColourData data;
  data.SetColour(wxColour(l->color[0], l->color[1], l->color[2]));
  wxColourDialog ask(this, &data);
  if (ask.ShowModal() != wxID_OK) return;
  const wxColour c = ask.GetColourData().GetColour();
  const model::Rgb8 rgb{c.Red(), c.Green(), c.Blue()};
  run("Recolour label " + l->name, [&](ops::ChangeBuilder& b) { return b.recolor_label(*id, rgb); });
}

void LabelPanel::delete_label() {
  const auto id = current();
  if (!id || !session_.is_open()) return;
  const std::string name = session_.document().label(*id)->name;
  run("Delete label " + name, [&](ops::ChangeBuilder& b) { return b.delete_label(*id); });
}

void LabelPanel::load_labels() {
  if (!session_.is_open()) return;
  wxFileDialog ask(this, "Load a label table", wxString::FromUTF8(session_.folder().string()), "",
                   "Label tables (*.tsv;*.txt)|*.tsv;*.txt|All files|*", wxFD_OPEN | wxFD_FILE_MUST_EXIST);
  if (ask.ShowModal() == wxID_OK) load_labels(ask.GetPath().utf8_string());
}

void LabelPanel::load_labels(const std::filesystem::path& path) {
  if (!session_.is_open()) return;
  auto table = format::read_label_table(path);
  if (!table) return failed_("Cannot load labels from " + path.filename().string(), table.error());
  const std::vector<ops::LabelSpec> specs = format::label_specs(*table);
  ops::LabelImport outcome;
  const std::string title = "Load labels from " + path.filename().string();
  if (Status s = session_.edit(title, [&](ops::ChangeBuilder& b) -> Status {
        auto r = ops::import_labels(b, specs);
        if (!r) return r.error();
        outcome = *r;
        return {};
      });
      !s)
    return failed_("Cannot load labels from " + path.filename().string(), s.error());
  loaded_(title + " (" + format::to_string(table->kind()) + "): " + std::to_string(outcome.created) + " created, " +
          std::to_string(outcome.updated) + " updated, " + std::to_string(outcome.unchanged) + " unchanged");
}

}  // namespace sm::app
