#include "app/main_frame.hpp"

#include <wx/app.h>
#include <wx/config.h>
#include <wx/sizer.h>
#include <wx/splitter.h>
#include <wx/statbox.h>
#include <wx/textentry.h>

#include <cstdio>

#include "app/ui_text.hpp"
#include "app/change_meta.hpp"
#include "app/coverage.hpp"
#include "app/error_dialog.hpp"
#include "app/refine_tools.hpp"
#include "ops/command_requests.hpp"

namespace sm::app {

namespace {
std::string hex(model::RegionId id) { return model::id_to_hex(raw(id)); }
}  // namespace

MainFrame::MainFrame(wxSize size) : wxFrame(nullptr, wxID_ANY, "scenemark", wxDefaultPosition, size), pulse_(this) {
  auto* split = new wxSplitterWindow(this, wxID_ANY, wxDefaultPosition, wxDefaultSize, wxSP_LIVE_UPDATE | wxSP_3D);
  SceneViewEvents events;
  events.stroke = [this](StrokeTool tool, std::vector<model::VertexIndex> v) { stroke(tool, std::move(v)); };
  events.pick = [this](std::optional<model::RegionId> r) { pick(r); };
  events.status = [this](const std::string& s) { status(s); };
  events.fatal = [this](const Error& e) { show_error(this, "The 3D view cannot start", e); };
  // The view with its bar of tools and label keys above it (APP-30, APP-34).
  auto* left = new wxPanel(split);
  ViewBarEvents bar_events;
  bar_events.tool = [this](std::optional<StrokeTool> t) { set_tool(t); };
  bar_events.key = [this](int n) { label_key(n); };
  bar_ = new ViewBar(left, std::move(bar_events));
  view_ = new SceneView(left, session_, std::move(events));
  auto* left_column = new wxBoxSizer(wxVERTICAL);
  left_column->Add(bar_, 0, wxEXPAND | wxALL, 2);
  left_column->Add(view_, 1, wxEXPAND);
  left->SetSizer(left_column);

  auto* side = new wxPanel(split);
  auto* column = new wxBoxSizer(wxVERTICAL);
  auto section = [&](const char* title, auto make, int proportion) {
    auto* box = new wxStaticBoxSizer(wxVERTICAL, side, title);
    auto* w = make(box->GetStaticBox());
    box->Add(w, 1, wxEXPAND);
    column->Add(box, proportion, wxEXPAND | wxALL, 3);
    return w;
  };
  labels_ = section("Labels", [&](wxWindow* p) {
    return new LabelPanel(p, session_, [this](model::LabelId l) { assign_label(l); },
                          [this](const std::string& what, const Error& e) { command_failed(what, e); },
                          [this](const std::string& said) { status(said); },
                          [this] { bar_->show_keys(labels_->keys(), session_.is_open() ? &session_.document() : nullptr); });
  }, 2);
  history_ = section("History (double-click a change to go back to it)", [&](wxWindow* p) {
    return new HistoryPanel(p, session_, [this](std::size_t row) { go_to_change(row); });
  }, 2);
  // The lists scroll: small minimum heights leave the tabs below room for the frame image.
  labels_->SetMinSize(wxSize(-1, 200));
  history_->SetMinSize(wxSize(-1, 90));
  // The 2D panel and the search panel share a notebook below the history.
  auto* tabs_box = new wxStaticBoxSizer(wxVERTICAL, side, "Frames and search");
  tabs_ = new wxNotebook(tabs_box->GetStaticBox(), wxID_ANY);
  FramePanelHooks frame_hooks;
  frame_hooks.frame_changed = [this](std::optional<std::size_t> f) { view_->set_frame(f); };
  frame_hooks.selected = [this] { return view_->selected(); };
  frame_hooks.status = [this](const std::string& s) { status(s); };
  frame_hooks.failed = [this](const std::string& what, const Error& e) { command_failed(what, e); };
  frame_hooks.document_busy = [this] { return busy(); };
  frames_ = new FramePanel(tabs_, session_, std::move(frame_hooks));
  SearchPanelHooks search_hooks;
  search_hooks.selected = [this] { return view_->selected(); };
  search_hooks.highlight = [this](std::vector<model::RegionId> r) { view_->set_highlighted(std::move(r)); };
  search_hooks.frame = [this](const std::vector<model::RegionId>& r) { view_->show_regions(r); };
  search_hooks.status = [this](const std::string& s) { status(s); };
  search_hooks.failed = [this](const std::string& what, const Error& e) { command_failed(what, e); };
  search_hooks.document_busy = [this] { return busy(); };
  search_ = new SearchPanel(tabs_, session_, std::move(search_hooks));
  tabs_->AddPage(frames_, "Frame");
  tabs_->AddPage(search_, "Search");
  warnings_ = new WarningsPanel(tabs_);
  tabs_->AddPage(warnings_, "Warnings");
  tabs_box->Add(tabs_, 1, wxEXPAND);
  column->Add(tabs_box, 3, wxEXPAND | wxALL, 3);
  side->SetSizer(column);
  split->SplitVertically(left, side, -380);
  split->SetSashGravity(1.0);
  split->SetMinimumPaneSize(200);

  CreateStatusBar(3);
  const int widths[3] = {-1, 260, 200};
  SetStatusWidths(3, widths);
  build_menus();
  session_.set_listener([this] { document_changed(); });
  Bind(wxEVT_MENU, &MainFrame::on_menu, this);
  Bind(wxEVT_CLOSE_WINDOW, &MainFrame::on_close, this);
  Bind(wxEVT_CHAR_HOOK, &MainFrame::on_char_hook, this);
  Bind(wxEVT_TIMER, &MainFrame::on_pulse, this, pulse_.GetId());
  document_changed();
  status("Left drag orbits · middle/right drag pans · wheel zooms · click picks · M/E/S or Shift/Alt/Ctrl+drag "
         "merge/extract/split · 1…9 label · Help ▸ Controls");
}

MainFrame::~MainFrame() {
  segment_.reset();  // joins the worker before the session goes
  // The panels' jobs are joined by the panels, which the window destroys after this body.
  session_.set_listener({});
}

bool MainFrame::busy() const { return segmenting() || frames_->projecting(); }

bool MainFrame::refused_while_busy() {
  if (!busy()) return false;
  status(std::string("Wait until the ") + (segmenting() ? "segmentation" : "projection") +
         " is done: its change follows the document as it was when it started");
  wxBell();
  return true;
}

void MainFrame::show_tab(Tab tab) { tabs_->SetSelection(tab == Tab::frame ? 0 : 1); }

void MainFrame::status(const std::string& text) {
  SetStatusText(wxString::FromUTF8(text), 0);
  if (echo_status_) std::fprintf(stderr, "status: %s\n", text.c_str());
}

bool MainFrame::open_path(const std::string& path) {
  if (refused_while_busy()) return false;
  wxBusyCursor busy;
  if (Status s = session_.open(path); !s) {
    show_error(this, "Cannot open " + path, s.error());
    return false;
  }
  opened();
  return true;
}

bool MainFrame::open_preloaded(PreloadedDocument loaded) {
  if (refused_while_busy()) return false;
  wxBusyCursor busy;
  if (loaded.store) view_->set_prepared_mesh(std::move(loaded.upload));
  if (Status s = session_.open_store(std::move(loaded.store)); !s) {
    show_error(this, "Cannot open " + loaded.path.string(), s.error());
    return false;
  }
  opened();
  return true;
}

void MainFrame::opened() {
  recent_.AddFileToHistory(wxString::FromUTF8(session_.path().string()));
  const auto& journal = session_.store().journal_report();
  if (journal.replayed > 0)
    status("Restored " + std::to_string(journal.replayed) + " unsaved changes from the journal");
  else
    status("Opened " + session_.path().filename().string());
  report_import_warnings();
  labels_->document_opened();
  view_->SetFocus();  // APP-30: the keys are the view's from the start, not the label search's
  // What was found beside the document (FMT-41, FMT-45 … FMT-47): a damaged journal (recovered
  // and set aside), temporaries of interrupted saves, a journal set aside by a new document.
  const auto notices = journal.notices();
  if (!notices.empty()) {
    std::string text;
    for (const auto& line : notices) text += (text.empty() ? "" : "\n") + line;
    show_error(this, "Found beside " + session_.path().filename().string(),
               Error(journal.problem.empty() ? ErrorCode::precondition : ErrorCode::corrupt_data, text));
  }
}

void MainFrame::report_import_warnings() {
  const auto& warnings = session_.import_warnings();
  warnings_->show(warnings);
  tabs_->SetPageText(2, wxString::Format("Warnings (%zu)", warnings.size()));
  if (warnings.empty()) return;
  tabs_->SetSelection(2);  // APP-42: shown, not only counted
  // Warnings are about the data, not failures: the status bar says how many, stderr lists them.
  for (const auto& w : warnings) std::fprintf(stderr, "scenemark-app: warning: %s\n", w.c_str());
  status("Imported " + session_.path().filename().string() + " with " + std::to_string(warnings.size()) +
         (warnings.size() == 1 ? " warning: " : " warnings, the first: ") + warnings.front());
}

bool MainFrame::save() {
  if (!session_.is_open()) return false;
  if (Status s = session_.save(); !s) {
    show_error(this, "Cannot save " + session_.path().string(), s.error());
    return false;
  }
  status("Saved " + session_.path().filename().string());
  return true;
}

void MainFrame::undo() {
  // Ctrl+Z in a text field undoes the typing (the menu's accelerator would take it first).
  if (auto* text = dynamic_cast<wxTextEntryBase*>(FindFocus())) {
    if (text->CanUndo()) text->Undo();
    return;
  }
  if (!session_.is_open() || !session_.history().can_undo() || refused_while_busy()) return;
  const std::string title = session_.history().undo_title();
  if (Status s = session_.undo(); !s) return command_failed("Cannot undo " + title, s.error());
  status("Undid " + title);
}

void MainFrame::redo() {
  if (auto* text = dynamic_cast<wxTextEntryBase*>(FindFocus())) {
    if (text->CanRedo()) text->Redo();
    return;
  }
  if (!session_.is_open() || !session_.history().can_redo() || refused_while_busy()) return;
  const std::string title = session_.history().redo_title();
  if (Status s = session_.redo(); !s) return command_failed("Cannot redo " + title, s.error());
  status("Redid " + title);
}

void MainFrame::go_to_change(std::size_t row) {
  if (!session_.is_open() || refused_while_busy() || row >= session_.history().changes().size()) return;
  const std::string title = session_.history().changes()[row].title;
  const std::string name = "#" + std::to_string(row) + " " + title;  // APP-36: numbered as `scenemark log` does
  const auto point = history_->point_of(row);
  if (!point) {
    // Undone, then replaced by a newer change: redo no longer reaches it, but it stays listed.
    status("Change " + name + " is not on the undo / redo path any more (a later change replaced it)");
    wxBell();
    return;
  }
  const bool back = *point < session_.history().current_point();
  auto steps = session_.go_to(*point);
  if (!steps) return command_failed("Cannot go to change " + name, steps.error());
  if (*steps == 0) return status("The document is already as it was after " + name);
  status(std::string(back ? "Went back" : "Went forward") + " to " + name + " (" + std::to_string(*steps) +
         (back ? " undo" : " redo") + (*steps == 1 ? " step" : " steps") + ", each in the history)");
}

void MainFrame::document_changed() {
  view_->document_changed();
  bar_->show_keys(labels_->keys(), session_.is_open() ? &session_.document() : nullptr);
  labels_->document_changed();
  history_->document_changed();
  frames_->document_changed();
  search_->document_changed();
  update_title();
  update_menus();
  update_coverage();
}

void MainFrame::update_title() {
  if (!session_.is_open()) {
    SetTitle("scenemark");
    return;
  }
  // "*" while the journal holds changes the file does not (they are safe, but not saved).
  SetTitle(wxString::FromUTF8((session_.dirty() ? "* " : "") + session_.path().filename().string() + " — scenemark"));
}

void MainFrame::update_coverage() {
  if (!session_.is_open()) {
    SetStatusText("", 1);
    SetStatusText("", 2);
    return;
  }
  const Coverage c = coverage(session_.document());
  SetStatusText(wxString::Format("labelled %.1f %% (%zu of %zu regions)", c.percent(), c.labelled_regions, c.regions), 1);
  SetStatusText(wxString::Format("%zu vertices, %zu changes", session_.document().mesh().vertex_count(),
                                 session_.history().changes().size()),
                2);
}

void MainFrame::command_failed(const std::string& what, const Error& error) {
  // A gesture that does not fit the document (a merge stroke inside one region) is a hint in
  // the status bar; anything else is a real error and gets a dialog.
  if (error.code == ErrorCode::precondition || error.code == ErrorCode::invalid_argument) {
    status(what + ": " + error.what());
    wxBell();
    return;
  }
  show_error(this, what, error);
}

void MainFrame::stroke(StrokeTool tool, std::vector<model::VertexIndex> vertices) {
  if (refused_while_busy()) return;
  auto done = apply_stroke(session_, tool, vertices);
  if (!done) return command_failed(std::string(ops::tool_name(tool)) + " failed", done.error());
  view_->set_selected(done->region);
  status(done->message);
}

void MainFrame::pick(std::optional<model::RegionId> region) {
  view_->set_selected(region);
  if (!region) {
    status("Nothing picked");
    return;
  }
  const auto* r = session_.document().region(*region);
  const auto* l = session_.document().label(r->annotation.label);
  status("Region " + hex(*region) + ": " + std::to_string(r->vertex_count) + " vertices, " +
         std::to_string(r->supervertices.size()) + " supervertices, " + (l ? "label " + l->name : "unlabelled") +
         " — keys 1…9 assign a label");
}

void MainFrame::assign_label(model::LabelId label) {
  if (refused_while_busy()) return;
  const auto region = view_->selected();
  if (!region) {
    status("Pick a region first (click it)");
    wxBell();
    return;
  }
  auto done = apply_label(session_, *region, label);
  if (!done) return command_failed("Cannot label the region", done.error());
  status(done->message);
}

void MainFrame::label_key(int n) {
  if (auto label = labels_->key(n)) return assign_label(*label);
  const std::string& name = labels_->keys().pinned(n);
  status(name.empty() ? "Key " + std::to_string(n) + " has no label: select one in Labels and press Key… to pin it"
                      : "Key " + std::to_string(n) + " is pinned to " + name + ", which this document has no label of");
  wxBell();
}

void MainFrame::set_tool(std::optional<StrokeTool> tool) {
  view_->set_tool(tool);
  bar_->show_tool(tool);
  status(tool ? std::string(ops::tool_name(*tool)) + " tool: drag across the scene (right drag orbits, Esc leaves the tool)"
              : std::string("Navigate: left drag orbits, click picks"));
}

void MainFrame::on_char_hook(wxKeyEvent& event) {
  // Typing goes to the text field (a label search, a dialog's field): never to the view. Esc
  // there hands the keyboard back to the view.
  if (dynamic_cast<wxTextEntryBase*>(FindFocus())) {
    if (event.GetKeyCode() == WXK_ESCAPE && !event.HasAnyModifiers()) return view_->SetFocus();
    return event.Skip();
  }
  const int key = event.GetKeyCode();
  if (key == WXK_ESCAPE && !event.HasAnyModifiers()) {
    if (view_->cancel_stroke()) return status("Stroke cancelled: nothing recorded");
    if (view_->tool()) return set_tool(std::nullopt);
    return event.Skip();
  }
  if (event.HasAnyModifiers()) return event.Skip();
  if (key >= '1' && key <= '9') return label_key(key - '0');
  if (key >= WXK_NUMPAD1 && key <= WXK_NUMPAD9) return label_key(key - WXK_NUMPAD0);
  const std::optional<StrokeTool> tool = key == 'M' ? std::optional(StrokeTool::merge)
                                         : key == 'E' ? std::optional(StrokeTool::extract)
                                         : key == 'S' ? std::optional(StrokeTool::split)
                                                      : std::nullopt;
  if (!tool) return event.Skip();
  set_tool(view_->tool() == tool ? std::nullopt : tool);  // the same key again: back to navigating
}

void MainFrame::start_segmentation(const ops::SegmentFlags& flags) {
  if (!session_.is_open() || refused_while_busy()) return;
  auto made = ops::segment_request(flags);  // the CLI's `segment` flags, checked the same way
  if (!made) return show_error(this, "Cannot segment", made.error());
  const ops::SegmentRequest request = *made;
  segment_cancelled_ = false;
  progress_ = new wxProgressDialog("Segmenting", ui("Graph segmentation and MRF grouping (" + request.describe() + ") …"),
                                   100, this, wxPD_APP_MODAL | wxPD_CAN_ABORT | wxPD_ELAPSED_TIME);
  pulse_.Start(100);
  segment_ = std::make_unique<SegmentTask>(
      session_.document(), session_.history().head(), change_meta(ops::segment_title(flags)), request,
      [this](Result<ops::Change> change) {
        // Worker thread: hand the result to the UI thread, which owns the store.
        CallAfter([this, change = std::move(change)]() mutable { segmentation_done(std::move(change)); });
      });
}

void MainFrame::on_pulse(wxTimerEvent&) {
  if (progress_ && !progress_->Pulse()) segment_cancelled_ = true;
  if (segment_cancelled_ && progress_) {
    // The algorithm cannot stop midway; cancelling drops its result when it arrives.
    progress_->Destroy();
    progress_ = nullptr;
    status("Segmentation cancelled: its result will be discarded");
  }
}

void MainFrame::segmentation_done(Result<ops::Change> change) {
  pulse_.Stop();
  if (progress_) progress_->Destroy();
  progress_ = nullptr;
  segment_.reset();
  if (segment_cancelled_) return;
  if (!change) return show_error(this, "Segmentation failed", change.error());
  const std::string title = change->title;
  if (Status s = session_.commit(std::move(*change)); !s) return show_error(this, "Cannot record the segmentation", s.error());
  status(title + ": " + std::to_string(session_.document().supervertex_count()) + " supervertices, " +
         std::to_string(session_.document().region_count()) + " regions");
}

void MainFrame::on_close(wxCloseEvent& event) {
  // An error dialog lives on the stack of the show_error call waiting in its modal loop, as a
  // child of this window: destroying the window now would free it from under that call (the
  // self-test's `free(): invalid pointer`). End the dialog, and close once its call has returned.
  if (error_dialog_open()) {
    dismiss_error_dialog();
    CallAfter([this] { Close(true); });
    return;
  }
  if (segmenting() && event.CanVeto()) {
    status("Waiting for the segmentation to finish …");
  }
  segment_.reset();
  if (progress_) progress_->Destroy();
  progress_ = nullptr;
  // No "save changes?" question: every change is already in the journal, and the next open
  // replays it. Save folds the journal into the file.
  recent_.Save(*wxConfigBase::Get());
  Destroy();
}

}  // namespace sm::app
