#include "app/self_test.hpp"

#include <wx/app.h>
#include <wx/menu.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "app/error_dialog.hpp"
#include "app/main_frame.hpp"
#include "format/image_io.hpp"

namespace sm::app {

namespace {
constexpr int kTickMs = 60;
constexpr double kExpectTimeout = 20;  // seconds an expect-* may wait (llvmpipe can be slow)

bool parse_key(const std::string& spec, int& code, int& modifiers) {
  modifiers = wxMOD_NONE;
  std::string rest = spec;
  for (const auto& [prefix, mod] : {std::pair{"ctrl+", wxMOD_CONTROL}, std::pair{"shift+", wxMOD_SHIFT}, std::pair{"alt+", wxMOD_ALT}}) {
    for (std::size_t at; (at = rest.find(prefix)) != std::string::npos;) {
      rest.erase(at, std::string(prefix).size());
      modifiers |= mod;
    }
  }
  if (rest.size() != 1) return false;
  code = static_cast<unsigned char>(rest[0]);
  return true;
}
}  // namespace

SelfTest::SelfTest(MainFrame& frame, std::vector<std::string> lines)
    : frame_(frame), lines_(std::move(lines)), timer_(this) {
  set_error_observer([this](const std::string& text) { errors_seen_.push_back(text); });
  Bind(wxEVT_TIMER, &SelfTest::on_tick, this);
  timer_.Start(kTickMs);
}

void SelfTest::fail(const std::string& why) {
  std::fprintf(stderr, "self-test: FAILED at line %zu (%s): %s\n", line_ + 1,
               line_ < lines_.size() ? lines_[line_].c_str() : "end", why.c_str());
  exit_code_ = 1;
  finished_ = true;
  timer_.Stop();
  frame_.Close(true);
  wxTheApp->ExitMainLoop();
}

void SelfTest::on_tick(wxTimerEvent&) {
  // Ticks keep coming inside modal loops (a dialog a step opened): never run two steps at once.
  if (finished_ || in_tick_) return;
  in_tick_ = true;
  tick();
  in_tick_ = false;
}

void SelfTest::tick() {
  elapsed_ += kTickMs / 1000.0;
  if (elapsed_ > kTimeoutSeconds) return fail("the script took longer than its timeout");
  while (line_ < lines_.size()) {
    std::string line = lines_[line_];
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      ++line_;
      continue;
    }
    const Step step = run(line);
    if (step == Step::failed || finished_) return;
    if (step == Step::again) return;  // come back next tick
    std::fprintf(stderr, "self-test: ok: %s\n", line.c_str());
    ++line_;
    phase_ = 0;
    waited_ = 0;
    return;  // one command per tick: let the events it caused be handled first
  }
  finished_ = true;
  timer_.Stop();
}

SelfTest::Step SelfTest::run(const std::string& line) {
  std::istringstream in(line);
  std::string command, arg;
  in >> command;
  std::getline(in >> std::ws, arg);
  SceneView& view = frame_.view();
  const auto waiting = [&](bool done, const std::string& what) {
    if (done) return Step::next;
    waited_ += kTickMs / 1000.0;
    if (waited_ > kExpectTimeout) {
      fail("timed out waiting for " + what);
      return Step::failed;
    }
    return Step::again;
  };

  if (command == "wait") {
    waited_ += kTickMs;
    return waited_ >= std::atof(arg.c_str()) ? Step::next : Step::again;
  }
  if (command == "open") {
    // After this tick returns: an error dialog's modal loop must not run inside the tick.
    frame_.CallAfter([this, arg] { frame_.open_path(arg); });
    return Step::next;
  }
  if (command == "stroke") {
    const int modifier = arg == "shift" ? WXK_SHIFT : arg == "alt" ? WXK_ALT : arg == "ctrl" ? WXK_CONTROL : 0;
    if (!modifier) return fail("stroke wants shift, alt or ctrl"), Step::failed;
    switch (phase_++) {
      case 0: {
        if (!view.gl_ready()) return waiting(false, "the 3D view");
        auto ends = view.boundary_stroke();
        if (!ends) return fail("no region boundary near the centre of the view"), Step::failed;
        stroke_from_ = view.ClientToScreen(ends->first);
        stroke_to_ = view.ClientToScreen(ends->second);
        sim_.MouseMove(stroke_from_);
        return Step::again;
      }
      case 1: sim_.KeyDown(modifier); return Step::again;
      case 2: sim_.MouseDown(); return Step::again;
      case 3: sim_.MouseMove((stroke_from_ + stroke_to_) / 2); return Step::again;
      case 4: sim_.MouseMove(stroke_to_); return Step::again;
      case 5: sim_.MouseUp(); return Step::again;
      default: sim_.KeyUp(modifier); return Step::next;
    }
  }
  if (command == "click-stroke-start") {
    switch (phase_++) {
      case 0: sim_.MouseMove(stroke_from_); return Step::again;
      default: sim_.MouseClick(); return Step::next;
    }
  }
  if (command == "key") {
    int code = 0, modifiers = 0;
    if (!parse_key(arg, code, modifiers)) return fail("cannot read key " + arg), Step::failed;
    sim_.Char(code, modifiers);
    return Step::next;
  }
  if (command == "expect-changes") {
    const std::size_t n = static_cast<std::size_t>(std::atol(arg.c_str()));
    const std::size_t have = frame_.session().is_open() ? frame_.session().history().changes().size() : 0;
    return waiting(have == n, std::to_string(n) + " changes (have " + std::to_string(have) + ")");
  }
  if (command == "expect-selected") return waiting(view.selected().has_value(), "a selected region");
  if (command == "expect-title-dirty") {
    const bool dirty = frame_.GetTitle().StartsWith("* ");
    return waiting(dirty == (arg == "yes"), std::string("the title to ") + (arg == "yes" ? "" : "not ") + "show unsaved changes");
  }
  if (command == "expect-undo") {
    const wxString label = frame_.GetMenuBar()->GetLabel(wxID_UNDO);
    return waiting(label.utf8_string().find("Undo " + arg) != std::string::npos, "the undo item to read Undo " + arg);
  }
  if (command == "expect-error") {
    if (phase_ == 0) {
      bool seen = false;
      for (const auto& e : errors_seen_) seen = seen || e.find(arg) != std::string::npos;
      if (!seen) return waiting(false, "an error dialog saying " + arg);
      phase_ = 1;
      return Step::again;
    }
    // Enter on the dialog's default OK button, as a user would.
    sim_.Char(WXK_RETURN);
    return Step::next;
  }
  if (command == "color-by") {
    auto by = ops::parse_color_by(arg);
    if (!by) return fail("unknown colouring " + arg), Step::failed;
    view.set_color_by(*by);
    return Step::next;
  }
  if (command == "screenshot") {
    int w = 0, h = 0;
    auto pixels = view.screenshot(w, h);
    if (pixels.empty()) return fail("the 3D view has nothing to read"), Step::failed;
    algo::RgbImage image;
    image.width = w;
    image.height = h;
    image.pixels = std::move(pixels);
    if (Status s = format::write_image(arg, image); !s) return fail(s.error().what()), Step::failed;
    return Step::next;
  }
  if (command == "ready") {
    std::ofstream(arg) << "ready\n";
    return Step::next;
  }
  if (command == "hold") return Step::again;
  if (command == "quit") {
    finished_ = true;
    timer_.Stop();
    frame_.Close(true);
    return Step::next;
  }
  fail("unknown command " + command);
  return Step::failed;
}

}  // namespace sm::app
