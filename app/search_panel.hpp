#pragma once
// The object search panel (issue 10 item 5, paper §7; spec/app.md APP-10 … APP-12): a template
// of regions (added from the 3D view's selection), the search run in the background with a
// progress bar and cancel, the proposals listed (regions, C, E) and stepped through with the
// current one highlighted and framed in the 3D view, each accepted (merged into one region and
// labelled like the template: ops::accept_proposals, one change per accept) or rejected. Guided
// merge grows the selected region into an object like the template, in the background too; its
// result joins the list as a proposal to accept.

#include <wx/button.h>
#include <wx/gauge.h>
#include <wx/listctrl.h>
#include <wx/panel.h>
#include <wx/stattext.h>
#include <wx/timer.h>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "app/background_job.hpp"
#include "app/document_session.hpp"
#include "ops/object_search.hpp"

namespace sm::app {

struct SearchPanelHooks {
  std::function<std::optional<model::RegionId>()> selected;       // the 3D view's selection
  std::function<void(std::vector<model::RegionId>)> highlight;    // tint these in the 3D view
  std::function<void(const std::vector<model::RegionId>&)> frame;  // and frame them
  std::function<void(const std::string&)> status;
  std::function<void(const std::string&, const Error&)> failed;
  std::function<bool()> document_busy;  // another job is about to change the document
};

class SearchPanel : public wxPanel {
 public:
  struct Row {
    enum class State { open, accepted, rejected } state = State::open;
    ops::Proposal proposal;
    bool guided = false;  // from guided merge
  };

  SearchPanel(wxWindow* parent, DocumentSession& session, SearchPanelHooks hooks);
  ~SearchPanel() override;
  void document_changed();

  void add_selected_to_template();
  void set_template(std::vector<model::RegionId> regions);
  const std::vector<model::RegionId>& template_regions() const { return template_; }
  void start_search();
  void start_guided_merge();
  void cancel();
  bool running() const { return job_ != nullptr; }
  // The current proposal moves by `delta` rows (stepping through the list).
  void step(int delta);
  void select(std::size_t row);
  void accept_current();
  void reject_current();
  const std::vector<Row>& rows() const { return rows_; }
  std::optional<std::size_t> current() const { return current_; }
  std::size_t searches_finished() const { return finished_; }

 private:
  struct Outcome;
  void start(bool guided);
  void finished(std::shared_ptr<Outcome> outcome);
  void refresh_template();
  void refresh_list();
  void refresh_buttons();
  void show_current();
  void on_tick(wxTimerEvent&);

  DocumentSession& session_;
  SearchPanelHooks hooks_;
  std::filesystem::path document_;  // whose regions the template and the proposals name
  std::vector<model::RegionId> template_;
  std::vector<Row> rows_;
  std::optional<std::size_t> current_;
  std::unique_ptr<BackgroundJob> job_;
  std::size_t finished_ = 0;

  wxStaticText* template_text_ = nullptr;
  wxButton *add_ = nullptr, *clear_ = nullptr, *search_ = nullptr, *guided_ = nullptr, *cancel_ = nullptr;
  wxButton *previous_ = nullptr, *next_ = nullptr, *accept_ = nullptr, *reject_ = nullptr;
  wxGauge* gauge_ = nullptr;
  wxStaticText* summary_ = nullptr;
  wxListCtrl* list_ = nullptr;
  wxTimer tick_;
};

}  // namespace sm::app
