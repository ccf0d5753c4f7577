#include "app/search_panel.hpp"

#include <wx/app.h>
#include <wx/sizer.h>

#include <algorithm>
#include <cstdio>

#include "app/ui_text.hpp"

namespace sm::app {

namespace {
constexpr int kTickMs = 100;

std::string hex(model::RegionId id) { return model::id_to_hex(raw(id)); }

std::string region_list(const std::vector<model::RegionId>& regions, std::size_t shown = 6) {
  std::string out;
  for (std::size_t i = 0; i < regions.size() && i < shown; ++i) out += (out.empty() ? "" : ",") + hex(regions[i]);
  if (regions.size() > shown) out += ui("…").utf8_string();
  return out;
}

const char* state_name(SearchPanel::Row::State s) {
  switch (s) {
    case SearchPanel::Row::State::accepted: return "accepted";
    case SearchPanel::Row::State::rejected: return "rejected";
    default: return "";
  }
}
}  // namespace

// What a job hands back to the UI thread.
struct SearchPanel::Outcome {
  bool guided = false, cancelled = false;
  std::optional<Error> error;
  ops::SearchReport search;
  ops::GuidedReport grown;
};

SearchPanel::SearchPanel(wxWindow* parent, DocumentSession& session, SearchPanelHooks hooks)
    : wxPanel(parent), session_(session), hooks_(std::move(hooks)), tick_(this) {
  auto* sizer = new wxBoxSizer(wxVERTICAL);
  template_text_ = new wxStaticText(this, wxID_ANY, "Template: none");
  sizer->Add(template_text_, 0, wxEXPAND | wxALL, 3);
  auto* row1 = new wxBoxSizer(wxHORIZONTAL);
  add_ = new wxButton(this, wxID_ANY, "Add selected", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  clear_ = new wxButton(this, wxID_ANY, "Clear", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  search_ = new wxButton(this, wxID_ANY, "Search", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  guided_ = new wxButton(this, wxID_ANY, "Guided merge", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  add_->SetToolTip("Add the region selected in the 3D view to the template");
  guided_->SetToolTip("Grow the region selected in the 3D view into an object like the template");
  for (auto* b : {add_, clear_, search_, guided_}) row1->Add(b, 0, wxRIGHT, 2);
  sizer->Add(row1, 0, wxALL, 2);
  auto* row2 = new wxBoxSizer(wxHORIZONTAL);
  gauge_ = new wxGauge(this, wxID_ANY, 1000, wxDefaultPosition, wxSize(-1, 14));
  cancel_ = new wxButton(this, wxID_ANY, "Cancel", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  row2->Add(gauge_, 1, wxALIGN_CENTER_VERTICAL | wxRIGHT, 3);
  row2->Add(cancel_, 0);
  sizer->Add(row2, 0, wxEXPAND | wxALL, 2);
  summary_ = new wxStaticText(this, wxID_ANY, "");
  sizer->Add(summary_, 0, wxEXPAND | wxALL, 3);
  list_ = new wxListCtrl(this, wxID_ANY, wxDefaultPosition, wxSize(-1, 90), wxLC_REPORT | wxLC_SINGLE_SEL);
  list_->AppendColumn("#", wxLIST_FORMAT_RIGHT, 30);
  list_->AppendColumn("C", wxLIST_FORMAT_RIGHT, 48);
  list_->AppendColumn("E (m)", wxLIST_FORMAT_RIGHT, 48);
  list_->AppendColumn("regions", wxLIST_FORMAT_LEFT, 110);
  list_->AppendColumn("", wxLIST_FORMAT_LEFT, 64);
  sizer->Add(list_, 1, wxEXPAND | wxALL, 2);
  auto* row3 = new wxBoxSizer(wxHORIZONTAL);
  previous_ = new wxButton(this, wxID_ANY, ui("◀"), wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  next_ = new wxButton(this, wxID_ANY, ui("▶"), wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  accept_ = new wxButton(this, wxID_ANY, "Accept", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  reject_ = new wxButton(this, wxID_ANY, "Reject", wxDefaultPosition, wxDefaultSize, wxBU_EXACTFIT);
  accept_->SetToolTip("Merge the proposal's regions into one and label it like the template (one change)");
  for (auto* b : {previous_, next_, accept_, reject_}) row3->Add(b, 0, wxRIGHT, 2);
  sizer->Add(row3, 0, wxALL, 2);
  SetSizer(sizer);

  add_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { add_selected_to_template(); });
  clear_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { set_template({}); });
  search_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { start_search(); });
  guided_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { start_guided_merge(); });
  cancel_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { cancel(); });
  previous_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { step(-1); });
  next_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { step(1); });
  accept_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { accept_current(); });
  reject_->Bind(wxEVT_BUTTON, [this](wxCommandEvent&) { reject_current(); });
  list_->Bind(wxEVT_LIST_ITEM_SELECTED, [this](wxListEvent& e) {
    const auto row = static_cast<std::size_t>(e.GetIndex());
    if (current_ != row) select(row);
  });
  Bind(wxEVT_TIMER, &SearchPanel::on_tick, this, tick_.GetId());
  refresh_template();
  refresh_buttons();
}

SearchPanel::~SearchPanel() {
  tick_.Stop();
  job_.reset();  // cancels and joins the worker before the panel goes
}

void SearchPanel::document_changed() {
  // Template regions merged or undone away leave the template; the proposals stay listed (an
  // accept of one whose regions are gone fails with the ops' error naming them).
  const std::filesystem::path now = session_.is_open() ? session_.path() : std::filesystem::path();
  if (now != document_) {
    // Another document: its region ids mean nothing here.
    document_ = now;
    template_.clear();
    rows_.clear();
    current_.reset();
    refresh_list();
  }
  if (session_.is_open()) {
    const model::Document& doc = session_.document();
    std::erase_if(template_, [&](model::RegionId r) { return !doc.has_region(r); });
  }
  refresh_template();
  refresh_buttons();
}

void SearchPanel::add_selected_to_template() {
  const auto region = hooks_.selected ? hooks_.selected() : std::nullopt;
  if (!region) {
    if (hooks_.status) hooks_.status("Pick a region in the 3D view first, then add it to the template");
    wxBell();
    return;
  }
  if (std::find(template_.begin(), template_.end(), *region) == template_.end()) template_.push_back(*region);
  refresh_template();
  refresh_buttons();
}

void SearchPanel::set_template(std::vector<model::RegionId> regions) {
  template_ = std::move(regions);
  refresh_template();
  refresh_buttons();
}

void SearchPanel::refresh_template() {
  if (template_.empty()) {
    template_text_->SetLabel("Template: none (pick a region, Add selected)");
    return;
  }
  std::uint64_t vertices = 0;
  std::string label;
  if (session_.is_open()) {
    const model::Document& doc = session_.document();
    for (const auto r : template_)
      if (const auto* region = doc.region(r)) vertices += region->vertex_count;
    if (const auto* l = doc.label(ops::template_label(doc, template_))) label = ", label " + l->name;
  }
  template_text_->SetLabel(ui("Template: " + std::to_string(template_.size()) + (template_.size() == 1 ? " region" : " regions") +
                              " (" + region_list(template_, 3) + "), " + std::to_string(vertices) + " vertices" + label));
}

void SearchPanel::refresh_buttons() {
  const bool open = session_.is_open(), busy = running();
  add_->Enable(open && !busy);
  clear_->Enable(!busy && !template_.empty());
  search_->Enable(open && !busy && !template_.empty());
  guided_->Enable(open && !busy && !template_.empty());
  cancel_->Enable(busy);
  const bool have = current_.has_value();
  previous_->Enable(have && *current_ > 0);
  next_->Enable(have && *current_ + 1 < rows_.size());
  const bool open_row = have && rows_[*current_].state == Row::State::open;
  accept_->Enable(open_row && !busy);
  reject_->Enable(open_row);
}

void SearchPanel::start_search() { start(false); }
void SearchPanel::start_guided_merge() { start(true); }

void SearchPanel::start(bool guided) {
  if (!session_.is_open() || running()) return;
  if (template_.empty()) {
    if (hooks_.status) hooks_.status("The template is empty: pick a region in the 3D view and press Add selected");
    wxBell();
    return;
  }
  std::optional<model::RegionId> seed;
  if (guided) {
    seed = hooks_.selected ? hooks_.selected() : std::nullopt;
    if (!seed) {
      if (hooks_.status) hooks_.status("Guided merge: pick the region to grow in the 3D view first");
      wxBell();
      return;
    }
  }
  ops::SearchRequest request;
  request.template_regions = template_;
  if (auto problem = request.validate(); !problem.empty())
    return hooks_.failed("Cannot search", Error(ErrorCode::invalid_argument, problem));
  // The worker searches a copy of the document as it is now (copies share the mesh).
  job_ = std::make_unique<BackgroundJob>(
      [this, doc = session_.document(), request, seed](BackgroundJob::Control& control) {
        auto outcome = std::make_shared<Outcome>();
        outcome->guided = seed.has_value();
        // Sampled densely enough for the template (SRC-50), as the CLI does.
        auto samples = ops::sample_for_template(doc, {}, [&request](const ops::RegionSamples& s) {
          return ops::samples_in(s, request.template_regions);
        });
        if (!samples) {
          outcome->error = samples.error();
        } else if (seed) {
          control.progress(0, 1);
          auto grown = ops::guided_merge(doc, *samples, request, *seed);
          if (grown) outcome->grown = std::move(*grown);
          else outcome->error = grown.error();
          control.progress(1, 1);
        } else {
          algo::SearchControl search_control;
          search_control.progress = [&control](std::size_t done, std::size_t total) { control.progress(done, total); };
          search_control.cancel = &control.cancel;
          auto found = ops::search_objects(doc, *samples, request, search_control);
          if (found) outcome->search = std::move(*found);
          else outcome->error = found.error();
        }
        outcome->cancelled = control.cancel.load();
        // Worker thread: the UI thread takes the result (it alone touches the panel and the store).
        CallAfter([this, outcome] { finished(outcome); });
      });
  gauge_->SetValue(0);
  summary_->SetLabel(guided ? ui("Growing region " + hex(*seed) + " …") : ui("Searching …"));
  if (hooks_.status) hooks_.status(guided ? "Guided merge from region " + hex(*seed) + " in the background"
                                          : "Searching for objects like the template in the background");
  tick_.Start(kTickMs);
  refresh_buttons();
}

void SearchPanel::cancel() {
  if (!job_) return;
  // The search stops at its next window and returns what it found so far (SRC-18).
  job_->cancel();
  summary_->SetLabel(ui("Cancelling …"));
}

void SearchPanel::on_tick(wxTimerEvent&) {
  if (job_) gauge_->SetValue(static_cast<int>(1000 * job_->fraction()));
}

void SearchPanel::finished(std::shared_ptr<Outcome> outcome) {
  tick_.Stop();
  job_.reset();
  ++finished_;
  gauge_->SetValue(0);
  if (outcome->error) {
    summary_->SetLabel("");
    refresh_buttons();
    return hooks_.failed(outcome->guided ? "Guided merge failed" : "Search failed", *outcome->error);
  }
  char line[200];
  if (outcome->guided) {
    const ops::Proposal& p = outcome->grown.proposal;
    if (p.regions.size() < 2) {
      summary_->SetLabel("Guided merge: no region improves the seed's match");
      if (hooks_.status) hooks_.status("Guided merge: no region improves the seed's match, nothing to merge");
    } else {
      std::snprintf(line, sizeof line, "Guided merge: %zu regions, C %.3f, E %.3f m%s", p.regions.size(), p.cost, p.error,
                    outcome->grown.matched ? "" : " (above the thresholds)");
      summary_->SetLabel(line);
      rows_.push_back({Row::State::open, p, true});
      refresh_list();
      select(rows_.size() - 1);
    }
  } else {
    const ops::SearchReport& found = outcome->search;
    std::snprintf(line, sizeof line, "%zu proposal%s, %zu of %zu windows%s", found.proposals.size(),
                  found.proposals.size() == 1 ? "" : "s", found.windows_examined, found.windows,
                  found.cancelled ? " (cancelled: what was found so far)" : "");
    summary_->SetLabel(line);
    // A new search replaces the proposals still open; decided rows stay as a record.
    std::erase_if(rows_, [](const Row& r) { return r.state == Row::State::open; });
    for (const auto& p : found.proposals) rows_.push_back({Row::State::open, p, false});
    current_.reset();
    refresh_list();
    const auto first_open = std::find_if(rows_.begin(), rows_.end(), [](const Row& r) { return r.state == Row::State::open; });
    if (first_open != rows_.end()) select(static_cast<std::size_t>(first_open - rows_.begin()));
    else if (hooks_.highlight) hooks_.highlight({});
    if (hooks_.status) hooks_.status(line);
  }
  refresh_buttons();
}

void SearchPanel::refresh_list() {
  list_->Freeze();
  list_->DeleteAllItems();
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const Row& row = rows_[i];
    char c[32], e[32];
    std::snprintf(c, sizeof c, "%.3f", row.proposal.cost);
    std::snprintf(e, sizeof e, "%.3f", row.proposal.error);
    const long item = list_->InsertItem(static_cast<long>(i), wxString::Format("%zu%s", i + 1, row.guided ? "g" : ""));
    list_->SetItem(item, 1, c);
    list_->SetItem(item, 2, e);
    list_->SetItem(item, 3, ui(std::to_string(row.proposal.regions.size()) + ": " + region_list(row.proposal.regions, 4)));
    list_->SetItem(item, 4, state_name(row.state));
    if (row.state != Row::State::open) list_->SetItemTextColour(item, wxColour(130, 130, 130));
  }
  if (current_ && *current_ < rows_.size()) list_->SetItemState(static_cast<long>(*current_), wxLIST_STATE_SELECTED, wxLIST_STATE_SELECTED);
  list_->Thaw();
}

void SearchPanel::select(std::size_t row) {
  if (row >= rows_.size()) return;
  current_ = row;
  list_->SetItemState(static_cast<long>(row), wxLIST_STATE_SELECTED | wxLIST_STATE_FOCUSED,
                      wxLIST_STATE_SELECTED | wxLIST_STATE_FOCUSED);
  list_->EnsureVisible(static_cast<long>(row));
  show_current();
  refresh_buttons();
}

void SearchPanel::step(int delta) {
  if (rows_.empty()) return;
  const long at = current_ ? static_cast<long>(*current_) + delta : 0;
  select(static_cast<std::size_t>(std::clamp(at, 0L, static_cast<long>(rows_.size()) - 1)));
}

void SearchPanel::show_current() {
  if (!current_) return;
  const Row& row = rows_[*current_];
  if (hooks_.highlight) hooks_.highlight(row.proposal.regions);
  if (hooks_.frame) hooks_.frame(row.proposal.regions);
  if (hooks_.status) {
    char line[200];
    std::snprintf(line, sizeof line, "Proposal %zu of %zu: %zu regions, %llu vertices, C %.3f, E %.3f m%s%s", *current_ + 1,
                  rows_.size(), row.proposal.regions.size(), static_cast<unsigned long long>(row.proposal.vertices),
                  row.proposal.cost, row.proposal.error, row.state == Row::State::open ? "" : ", ", state_name(row.state));
    hooks_.status(line);
  }
}

void SearchPanel::accept_current() {
  if (!current_ || !session_.is_open() || running()) return;
  if (hooks_.document_busy && hooks_.document_busy()) {
    if (hooks_.status) hooks_.status("Accept: wait until the background job is done");
    wxBell();
    return;
  }
  Row& row = rows_[*current_];
  if (row.state != Row::State::open) return;
  // The same command as `scenemark search --accept` / `guided-merge`, one proposal per change.
  const model::LabelId label = ops::template_label(session_.document(), template_);
  const std::string title = row.guided ? "Guided merge" : "Accept search proposal";
  std::optional<model::RegionId> merged;
  Status s = session_.edit(title, [&](ops::ChangeBuilder& b) -> Status {
    auto objects = ops::accept_proposals(b, {&row.proposal, 1}, label);
    if (!objects) return objects.error();
    merged = objects->front();
    return {};
  });
  if (!s) return hooks_.failed("Cannot accept proposal " + std::to_string(*current_ + 1), s.error());
  row.state = Row::State::accepted;
  row.proposal.regions = {*merged};  // what it is now: one region
  const std::size_t accepted = *current_;
  refresh_list();
  if (hooks_.status) {
    const auto* l = session_.document().label(label);
    hooks_.status("Accepted proposal " + std::to_string(accepted + 1) + ": region " + hex(*merged) +
                  (l ? " labelled " + l->name : " (the template has no label)"));
  }
  step(1);
  if (current_ == accepted) show_current();
}

void SearchPanel::reject_current() {
  if (!current_) return;
  Row& row = rows_[*current_];
  if (row.state != Row::State::open) return;
  row.state = Row::State::rejected;  // app state only: a rejection changes nothing in the document
  const std::size_t rejected = *current_;
  refresh_list();
  if (hooks_.status) hooks_.status("Rejected proposal " + std::to_string(rejected + 1));
  step(1);
  if (current_ == rejected) show_current();
  refresh_buttons();
}

}  // namespace sm::app
