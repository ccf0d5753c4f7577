#pragma once
// --self-test SCRIPT: plays a script of real input events (wxUIActionSimulator: X11 XTest
// under Xvfb) against the running app, for the ctest suite and for the docs' screenshots.
// One command a line; '#' starts a comment:
// Every expect-* waits for its condition (llvmpipe under load can be slow), never a fixed time.
//   wait MS                      pause (docs screenshots only; tests wait for conditions)
//   open PATH                    open a document (as File ▸ Open does, without the file dialog)
//   expect-view-ready            wait until the 3D view is up, shows the document, and its size has
//                                stopped changing (where strokes and screenshots go depends on it)
//   stroke shift                 drag across one region boundary near the view's centre (merge)
//   stroke alt|ctrl              drag inside one region, over some of its supervertices (extract,
//                                split)
//   stroke tool                  the same with no modifier, for the tool on (key m, e or s)
//   stroke HOW hold              the same, stopping before the button is released
//   release                      release a held stroke
//   print-preview                print what the held stroke's preview shows (regions, supervertices)
//   create-label NAME            as New… in the Labels panel (the label takes a free key)
//   pin-label N NAME             pin the label NAME to key N (as Key… does)
//   expect-key N NAME            the label bar's key N reads "N NAME"
//   segment mode=M k=K min=N gamma=G  segment with these fields of Tools ▸ Segment automatically…
//                                (any subset; the rest keep the mode's defaults)
//   focus-label-search           the keyboard focus in the label search box
//   search-labels TEXT           type TEXT into the label search (as the user would)
//   expect-first-label NAME      the label list starts with NAME
//   expect-tool merge|extract|split|navigate
//   click-stroke-start           click where the last stroke started (picks that region)
//   key SPEC                     a key press: "1", "m", "escape", "ctrl+z", "ctrl+shift+z", "ctrl+y", "ctrl+s"
//   history-activate N           double-click row N (from 0, as the "#" column and `scenemark log` show) of the
//                                History panel
//   load-labels PATH             load a label table (as Labels ▸ Load label table does, without
//                                the file dialog)
//   expect-labels N              wait until the label set holds N labels
//   expect-changes N             wait until the history holds N changes
//   expect-selected              wait until a region is selected
//   expect-title-dirty yes|no    the window title shows (or not) unsaved changes
//   expect-undo TEXT             the Edit menu's undo item reads "Undo TEXT…"
//   expect-error TEXT            wait for an error dialog containing TEXT, press Enter on it once it
//                                has the keyboard, and wait until it has closed
//   expect-warnings N            the Warnings tab lists N import warnings
//   expect-dialog                wait until an error dialog is open (and leave it open)
//   expect-no-dialog             wait until no error dialog is open
//   color-by rgb|supervertex|region|label
//   tab frame|search             show that tab of the side panel's notebook
//   click-button LABEL           a real click on the shown, enabled button (or toggle) reading
//                                LABEL (waits until there is one)
//   select-region ID             select a region in the 3D view (as a click on it does)
//   select-point X,Y,Z           select the region of the vertex nearest to a 3D point
//   search-template ID,ID…       the search panel's template (as Add selected on each does)
//   expect-searches N            wait until the search panel has finished N runs (search or guided)
//   expect-proposals N           wait until the search panel lists at least N proposals
//   expect-accepted N            wait until N proposals of the search panel are accepted
//   projection projected|aligned the 2D panel's Projected / Aligned choice (as a click on it)
//   expect-masks N               wait until the document holds masks of N frames
//   brush-stroke                 with the 2D panel's brush on: a real drag across the middle of
//                                the frame image, from a quarter to three quarters of its width
//   screenshot PATH              the 3D view's pixels as PNG
//   ready PATH                   write PATH (tells a test the edits are done)
//   wait-file PATH               wait until PATH exists (another program is done with the window)
//   hold                         idle until killed
//   quit                         close the window (exit code 0 when every step passed)

#include <wx/timer.h>
#include <wx/uiaction.h>

#include <chrono>
#include <string>
#include <vector>

namespace sm::app {

class MainFrame;

class SelfTest : public wxEvtHandler {
 public:
  SelfTest(MainFrame& frame, std::vector<std::string> lines);
  // Measured on the clock, not in ticks: under load ticks come late.
  static constexpr double kTimeoutSeconds = 100;
  int exit_code() const { return exit_code_; }

 private:
  enum class Step { next, again, failed };
  void on_tick(wxTimerEvent&);
  void tick();
  Step run(const std::string& line);
  void fail(const std::string& why);
  bool click_allowed() const;  // long enough after the last click that a new one is not a double

  MainFrame& frame_;
  std::vector<std::string> lines_;
  std::size_t line_ = 0;
  int phase_ = 0;              // sub-step of a multi-tick command (a drag)
  std::chrono::steady_clock::time_point started_, step_started_, enter_sent_, last_click_;
  double waited_ms_ = 0;  // of a `wait` step
  wxSize last_view_size_;
  int stable_ticks_ = 0;  // ticks the view's size has stayed the same
  wxPoint stroke_from_, stroke_to_;
  int held_modifier_ = 0;  // of a held stroke (stroke … hold), released by `release`
  std::vector<std::string> errors_seen_;
  int exit_code_ = 0;
  bool finished_ = false, in_tick_ = false;
  wxTimer timer_;
  wxUIActionSimulator sim_;
};

}  // namespace sm::app
