#include "app/label_panel.hpp"

#include <wx/bitmap.h>
#include <wx/button.h>
#include <wx/colordlg.h>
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

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

LabelPanel::LabelPanel(wxWindow* parent, DocumentSession& session, std::function<void(model::LabelId)> assign,
                       std::function<void(const std::string&, const Error&)> failed,
                       std::function<void(const std::string&)> said)
    : wxPanel(parent), session_(session), assign_(std::move(assign)), failed_(std::move(failed)), loaded_(std::move(said)) {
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
  sizer->Add(buttons, 0, wxEXPAND | wxALL, 4);
  SetSizer(sizer);
  search_->Bind(wxEVT_TEXT, [this](wxCommandEvent&) { refill(); });
  list_->Bind(wxEVT_LIST_ITEM_ACTIVATED, [this](wxListEvent& e) {
    if (static_cast<std::size_t>(e.GetIndex()) < shown_.size()) assign_(shown_[static_cast<std::size_t>(e.GetIndex())]);
  });
}

void LabelPanel::document_changed() { refill(); }

void LabelPanel::refill() {
  const auto keep = current();
  list_->DeleteAllItems();
  shown_.clear();
  auto* images = new wxImageList(kSwatch, kSwatch, false);
  if (session_.is_open()) {
    const std::string needle = lower(search_->GetValue().utf8_string());
    // Sorted by name: the order (and so the number keys) does not depend on label ids.
    std::vector<const model::Label*> labels;
    for (const auto& [id, l] : session_.document().labels())
      if (needle.empty() || lower(l.name).find(needle) != std::string::npos) labels.push_back(&l);
    std::sort(labels.begin(), labels.end(), [](auto* a, auto* b) { return a->name < b->name; });
    for (const model::Label* l : labels) {
      const long row = static_cast<long>(shown_.size());
      const int image = images->Add(swatch(l->color));
      list_->InsertItem(row, row < 9 ? wxString::Format("%ld", row + 1) : wxString(), image);
      list_->SetItem(row, 1, wxString::FromUTF8(l->name));
      shown_.push_back(l->id);
      if (keep && *keep == l->id) list_->SetItemState(row, wxLIST_STATE_SELECTED, wxLIST_STATE_SELECTED);
    }
  }
  list_->AssignImageList(images, wxIMAGE_LIST_SMALL);
}

std::optional<model::LabelId> LabelPanel::nth(int n) const {
  if (n < 1 || static_cast<std::size_t>(n) > shown_.size()) return std::nullopt;
  return shown_[static_cast<std::size_t>(n - 1)];
}

std::optional<model::LabelId> LabelPanel::current() const {
  const long row = list_->GetNextItem(-1, wxLIST_NEXT_ALL, wxLIST_STATE_SELECTED);
  if (row < 0 || static_cast<std::size_t>(row) >= shown_.size()) return std::nullopt;
  return shown_[static_cast<std::size_t>(row)];
}

void LabelPanel::run(const std::string& title, const std::function<Status(ops::ChangeBuilder&)>& edit) {
  if (Status s = session_.edit(title, edit); !s) failed_("Cannot " + lower(title.substr(0, 1)) + title.substr(1), s.error());
}

void LabelPanel::create_label() {
  if (!session_.is_open()) return;
  wxTextEntryDialog ask(this, "Name of the new label:", "New label");
  if (ask.ShowModal() != wxID_OK || ask.GetValue().empty()) return;
  const std::string name = ask.GetValue().utf8_string();
  run("Create label " + name, [&](ops::ChangeBuilder& b) -> Status {
    auto id = ops::create_label(b, ops::LabelSpec{name, std::nullopt, std::nullopt, std::nullopt});
    if (!id) return id.error();
    return {};
  });
}

void LabelPanel::rename_label() {
  const auto id = current();
  if (!id || !session_.is_open()) return;
  const model::Label* l = session_.document().label(*id);
  wxTextEntryDialog ask(this, "New name:", "Rename label", wxString::FromUTF8(l->name));
  if (ask.ShowModal() != wxID_OK || ask.GetValue().empty()) return;
  const std::string name = ask.GetValue().utf8_string();
  run("Rename label " + l->name + " to " + name, [&](ops::ChangeBuilder& b) { return b.rename_label(*id, name); });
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
