#pragma once
// The main window: the 3D view, the label / history / frame panels, menus and status bar. It
// wires gestures to commands (refine_tools) and refreshes every view after each change.

#include <wx/docview.h>
#include <wx/frame.h>
#include <wx/notebook.h>
#include <wx/progdlg.h>
#include <wx/timer.h>

#include <memory>

#include "app/document_preload.hpp"
#include "app/document_session.hpp"
#include "app/frame_panel.hpp"
#include "app/history_panel.hpp"
#include "app/label_panel.hpp"
#include "app/scene_view.hpp"
#include "app/search_panel.hpp"
#include "app/segment_task.hpp"
#include "app/view_bar.hpp"
#include "app/warnings_panel.hpp"
#include "ops/command_requests.hpp"

namespace sm::app {

class MainFrame : public wxFrame {
 public:
  explicit MainFrame(wxSize size);
  ~MainFrame() override;

  // Opens a document or imports a mesh; an error shows a dialog and leaves the current document.
  bool open_path(const std::string& path);
  // The same for a document a worker opened while the window started (app/document_preload.hpp).
  bool open_preloaded(PreloadedDocument loaded);
  bool save();
  void undo();
  void redo();
  // Goes back (or forward) to the document as it was right after change `row` (History panel).
  void go_to_change(std::size_t row);
  void assign_label(model::LabelId label);
  // Key `n` (1 … 9) of the label bar: assigns the label pinned to it (APP-31).
  void label_key(int n);
  // The tool a plain drag uses (APP-34): none navigates.
  void set_tool(std::optional<StrokeTool> tool);
  // The segment command with the CLI's flags (APP-40), in the background.
  void start_segmentation(const ops::SegmentFlags& flags = {});
  bool segmenting() const { return segment_ != nullptr; }
  // A background job will change the document (segmentation, projection): edits wait for it,
  // since the change it brings follows the head it started from.
  bool busy() const;
  bool refused_while_busy();  // busy: says so in the status bar
  // The tabs below the history: the 2D panel and the search panel.
  enum class Tab { frame, search };
  void show_tab(Tab tab);

  DocumentSession& session() { return session_; }
  SceneView& view() { return *view_; }
  LabelPanel& labels() { return *labels_; }
  FramePanel& frames() { return *frames_; }
  SearchPanel& search() { return *search_; }
  HistoryPanel& history() { return *history_; }
  ViewBar& view_bar() { return *bar_; }
  WarningsPanel& warnings() { return *warnings_; }
  void status(const std::string& text);
  // Unattended runs (self-test, bench) also print the status line to stderr, for their logs.
  void echo_status(bool on) { echo_status_ = on; }
  // Refreshes every view and panel from the document (the session's listener).
  void document_changed();

 private:
  void build_menus();
  void update_menus();
  void update_title();
  void update_coverage();
  void report_import_warnings();
  void opened();  // after any successful open: recent files, status, journal problems
  void import_dialog(bool scannet);
  void stroke(StrokeTool tool, std::vector<model::VertexIndex> vertices);
  void pick(std::optional<model::RegionId> region);
  void command_failed(const std::string& what, const Error& error);
  void segmentation_done(Result<ops::Change> change);
  void on_menu(wxCommandEvent& event);
  void on_close(wxCloseEvent& event);
  void on_pulse(wxTimerEvent&);
  // APP-30: the view's keys (1 … 9, M, E, S, Esc) work wherever the focus is, except in a text field.
  void on_char_hook(wxKeyEvent& event);

  DocumentSession session_;
  SceneView* view_ = nullptr;
  ViewBar* bar_ = nullptr;
  WarningsPanel* warnings_ = nullptr;
  LabelPanel* labels_ = nullptr;
  HistoryPanel* history_ = nullptr;
  FramePanel* frames_ = nullptr;
  SearchPanel* search_ = nullptr;
  wxNotebook* tabs_ = nullptr;
  wxFileHistory recent_;
  wxMenu* recent_menu_ = nullptr;
  std::unique_ptr<SegmentTask> segment_;
  wxProgressDialog* progress_ = nullptr;
  bool segment_cancelled_ = false;
  wxTimer pulse_;
  bool echo_status_ = false;
};

}  // namespace sm::app
