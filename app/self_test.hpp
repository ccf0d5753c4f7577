#pragma once
// --self-test SCRIPT: plays a script of real input events (wxUIActionSimulator: X11 XTest
// under Xvfb) against the running app, for the ctest suite and for the docs' screenshots.
// One command a line; '#' starts a comment:
//   wait MS                      pause
//   open PATH                    open a document (as File ▸ Open does, without the file dialog)
//   stroke shift|alt|ctrl        drag across one region boundary near the view's centre
//   click-stroke-start           click where the last stroke started (picks that region)
//   key SPEC                     a key press: "1", "ctrl+z", "ctrl+shift+z", "ctrl+y", "ctrl+s"
//   expect-changes N             wait until the history holds N changes
//   expect-selected              wait until a region is selected
//   expect-title-dirty yes|no    the window title shows (or not) unsaved changes
//   expect-undo TEXT             the Edit menu's undo item reads "Undo TEXT…"
//   expect-error TEXT            wait for an error dialog containing TEXT, then press Enter on it
//   color-by rgb|supervertex|region|label
//   screenshot PATH              the 3D view's pixels as PNG
//   ready PATH                   write PATH (tells a test the edits are done)
//   hold                         idle until killed
//   quit                         close the window (exit code 0 when every step passed)

#include <wx/timer.h>
#include <wx/uiaction.h>

#include <string>
#include <vector>

namespace sm::app {

class MainFrame;

class SelfTest : public wxEvtHandler {
 public:
  SelfTest(MainFrame& frame, std::vector<std::string> lines);
  static constexpr double kTimeoutSeconds = 50;
  int exit_code() const { return exit_code_; }

 private:
  enum class Step { next, again, failed };
  void on_tick(wxTimerEvent&);
  void tick();
  Step run(const std::string& line);
  void fail(const std::string& why);

  MainFrame& frame_;
  std::vector<std::string> lines_;
  std::size_t line_ = 0;
  int phase_ = 0;              // sub-step of a multi-tick command (a drag)
  double waited_ = 0, elapsed_ = 0;
  wxPoint stroke_from_, stroke_to_;
  std::vector<std::string> errors_seen_;
  int exit_code_ = 0;
  bool finished_ = false, in_tick_ = false;
  wxTimer timer_;
  wxUIActionSimulator sim_;
};

}  // namespace sm::app
