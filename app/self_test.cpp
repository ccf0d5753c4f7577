#include "app/self_test.hpp"

#include <wx/anybutton.h>
#include <wx/app.h>
#include <wx/menu.h>
#include <wx/settings.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/error_dialog.hpp"
#include "app/history_panel.hpp"
#include "app/search_panel.hpp"
#include "app/main_frame.hpp"
#include "ops/command_requests.hpp"
#include "format/image_io.hpp"

namespace sm::app {

namespace {
constexpr int kTickMs = 60;
constexpr double kExpectTimeout = 40;  // seconds an expect-* may wait (llvmpipe under load is slow)
constexpr int kStableTicks = 3;        // a view size unchanged this many ticks has settled

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The shown, enabled button under `root` whose label reads `label`; `seen` says what the
// buttons of that label are like when none is both.
wxAnyButton* find_button(wxWindow* root, const wxString& label, std::string& seen) {
  for (wxWindow* child : root->GetChildren()) {
    if (auto* b = dynamic_cast<wxAnyButton*>(child); b && b->GetLabel() == label) {
      if (b->IsShownOnScreen() && b->IsEnabled()) return b;
      seen += std::string(seen.empty() ? " (" : ", ") + (b->IsShownOnScreen() ? "shown" : "hidden") + " and " +
              (b->IsEnabled() ? "enabled" : "disabled");
    }
    if (auto* found = find_button(child, label, seen)) return found;
  }
  return nullptr;
}

std::optional<model::RegionId> parse_region(const std::string& text) {
  const auto id = model::id_from_hex(text);
  if (!id) return std::nullopt;
  return model::RegionId{*id};
}

bool parse_key(const std::string& spec, int& code, int& modifiers) {
  modifiers = wxMOD_NONE;
  std::string rest = spec;
  for (const auto& [prefix, mod] : {std::pair{"ctrl+", wxMOD_CONTROL}, std::pair{"shift+", wxMOD_SHIFT}, std::pair{"alt+", wxMOD_ALT}}) {
    for (std::size_t at; (at = rest.find(prefix)) != std::string::npos;) {
      rest.erase(at, std::string(prefix).size());
      modifiers |= mod;
    }
  }
  if (rest == "escape") {
    code = WXK_ESCAPE;
    return true;
  }
  if (rest.size() != 1) return false;
  code = static_cast<unsigned char>(rest[0]);
  return true;
}
}  // namespace

SelfTest::SelfTest(MainFrame& frame, std::vector<std::string> lines)
    : frame_(frame), lines_(std::move(lines)), started_(std::chrono::steady_clock::now()),
      step_started_(started_), timer_(this) {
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
  if (seconds_since(started_) > kTimeoutSeconds) return fail("the script took longer than its timeout");
  // The view's size, tick by tick: strokes wait until it has settled (window mapped, laid out).
  const wxSize size = frame_.view().GetClientSize();
  stable_ticks_ = size == last_view_size_ ? stable_ticks_ + 1 : 0;
  last_view_size_ = size;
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
    waited_ms_ = 0;
    step_started_ = std::chrono::steady_clock::now();
    return;  // one command per tick: let the events it caused be handled first
  }
  finished_ = true;
  timer_.Stop();
}

bool SelfTest::click_allowed() const {
  const int dclick_ms = std::max(wxSystemSettings::GetMetric(wxSYS_DCLICK_MSEC), 500);
  // GDK makes a press a triple click up to twice the double-click time after a double click.
  return seconds_since(last_click_) * 1000 > 2 * dclick_ms + 100;
}

SelfTest::Step SelfTest::run(const std::string& line) {
  std::istringstream in(line);
  std::string command, arg;
  in >> command;
  std::getline(in >> std::ws, arg);
  SceneView& view = frame_.view();
  const auto waiting = [&](bool done, const std::string& what) {
    if (done) return Step::next;
    if (seconds_since(step_started_) > kExpectTimeout) {
      fail("timed out waiting for " + what);
      return Step::failed;
    }
    return Step::again;
  };

  if (command == "wait") {
    return seconds_since(step_started_) * 1000 >= std::atof(arg.c_str()) ? Step::next : Step::again;
  }
  if (command == "open") {
    // After this tick returns: an error dialog's modal loop must not run inside the tick.
    frame_.CallAfter([this, arg] { frame_.open_path(arg); });
    return Step::next;
  }
  // Up, showing the open document, laid out: what any gesture on the view needs first.
  const auto view_ready = [&] {
    return view.gl_ready() && view.IsShownOnScreen() && frame_.session().is_open() && stable_ticks_ >= kStableTicks;
  };
  if (command == "expect-view-ready") return waiting(view_ready(), "the 3D view to show the document");
  if (command == "stroke") {
    // "stroke shift|alt|ctrl|tool [hold]": with a modifier, or with the tool the view has on
    // (keys M / E / S); "hold" stops before the release (see release, print-preview, key escape).
    std::istringstream words(arg);
    std::string how, hold;
    words >> how >> hold;
    const int modifier = how == "shift" ? WXK_SHIFT : how == "alt" ? WXK_ALT : how == "ctrl" ? WXK_CONTROL : 0;
    if (!modifier && how != "tool") return fail("stroke wants shift, alt, ctrl or tool"), Step::failed;
    if (how == "tool" && !view.tool()) return fail("stroke tool: no tool is on (key m, e or s first)"), Step::failed;
    const bool merge = modifier == WXK_SHIFT || (how == "tool" && view.tool() == StrokeTool::merge);
    switch (phase_++) {
      case 0: {
        if (!view_ready()) {
          phase_ = 0;
          return waiting(false, "the 3D view");
        }
        auto ends = merge ? view.boundary_stroke() : view.region_stroke();
        if (!ends)
          return fail(merge ? "no region boundary near the centre of the view"
                            : "no region with several supervertices near the centre of the view"),
                 Step::failed;
        stroke_from_ = view.ClientToScreen(ends->first);
        stroke_to_ = view.ClientToScreen(ends->second);
        held_modifier_ = modifier;
        sim_.MouseMove(stroke_from_);
        return Step::again;
      }
      case 1: if (modifier) sim_.KeyDown(modifier); return Step::again;
      case 2: sim_.MouseDown(); return Step::again;
      case 3: sim_.MouseMove((stroke_from_ + stroke_to_) / 2); return Step::again;
      case 4: sim_.MouseMove(stroke_to_); return hold == "hold" ? Step::next : Step::again;
      case 5: sim_.MouseUp(); return Step::again;
      default: if (modifier) sim_.KeyUp(modifier); return Step::next;
    }
  }
  if (command == "release") {  // ends a held stroke
    switch (phase_++) {
      case 0: sim_.MouseUp(); return Step::again;
      default: if (held_modifier_) sim_.KeyUp(held_modifier_); held_modifier_ = 0; return Step::next;
    }
  }
  if (command == "print-preview") {
    // The held stroke's preview, for the test to compare with the change it records (APP-35).
    if (!view.stroking()) return waiting(false, "a stroke being drawn");
    std::string line;
    for (const auto r : view.preview().regions) line += (line.empty() ? "" : ",") + model::id_to_hex(raw(r));
    std::string supervertices;
    for (const auto sv : view.preview().supervertices) supervertices += (supervertices.empty() ? "" : ",") + std::to_string(sv);
    std::fprintf(stderr, "self-test: preview regions [%s] supervertices [%s]\n", line.c_str(), supervertices.c_str());
    return Step::next;
  }
  if (command == "create-label") {  // as New… in the Labels panel, without the name dialog
    frame_.CallAfter([this, arg] { frame_.labels().create_label(arg); });
    return Step::next;
  }
  if (command == "pin-label") {  // "pin-label N NAME", as Key… does
    const int slot = std::atoi(arg.c_str());
    const auto space = arg.find(' ');
    if (slot < 1 || slot > 9 || space == std::string::npos) return fail("pin-label wants N NAME"), Step::failed;
    frame_.labels().pin(slot, arg.substr(space + 1));
    return Step::next;
  }
  if (command == "expect-key") {  // "expect-key N NAME": the label bar's key N reads "N NAME"
    const int slot = std::atoi(arg.c_str());
    const std::string have = frame_.view_bar().key_text(slot);
    return waiting(have == arg, "key " + std::to_string(slot) + " to read \"" + arg + "\" (it reads \"" + have + "\")");
  }
  if (command == "segment") {
    // "segment mode=paper k=100 min=30 gamma=0.3": what OK in Tools ▸ Segment automatically… starts
    // with those fields (the dialog hands over the CLI's segment flags, APP-40).
    ops::SegmentFlags flags;
    std::istringstream words(arg);
    for (std::string w; words >> w;) {
      const auto eq = w.find('=');
      if (eq == std::string::npos) return fail("segment wants key=value words, not " + w), Step::failed;
      const std::string key = w.substr(0, eq), value = w.substr(eq + 1);
      if (key == "mode") flags.mode = value;
      else if (key == "k") flags.k = std::atof(value.c_str());
      else if (key == "min") flags.min_size = static_cast<std::uint32_t>(std::atol(value.c_str()));
      else if (key == "gamma") flags.gamma = std::atof(value.c_str());
      else return fail("segment: unknown field " + key), Step::failed;
    }
    frame_.CallAfter([this, flags] { frame_.start_segmentation(flags); });
    return Step::next;
  }
  if (command == "focus-label-search") {
    frame_.labels().focus_search();
    return Step::next;
  }
  if (command == "search-labels") {
    frame_.labels().set_search(arg);
    return Step::next;
  }
  if (command == "expect-first-label") {
    const auto& shown = frame_.labels().shown();
    const model::Label* first = shown.empty() ? nullptr : frame_.session().document().label(shown.front());
    return waiting(first && first->name == arg, "the label list to start with " + arg);
  }
  if (command == "expect-tool") {  // merge|extract|split|navigate
    const auto tool = view.tool();
    const std::string have = tool ? ops::tool_name(*tool) : "Navigate";
    std::string want = arg;
    if (!want.empty()) want[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(want[0])));
    return waiting(have == want, "the " + arg + " tool (have " + have + ")");
  }
  if (command == "click-stroke-start") {
    switch (phase_++) {
      case 0: sim_.MouseMove(stroke_from_); return Step::again;
      default:
        if (!click_allowed()) return Step::again;
        sim_.MouseClick();
        last_click_ = std::chrono::steady_clock::now();
        return Step::next;
    }
  }
  if (command == "key") {
    int code = 0, modifiers = 0;
    if (!parse_key(arg, code, modifiers)) return fail("cannot read key " + arg), Step::failed;
    sim_.Char(code, modifiers);
    return Step::next;
  }
  if (command == "history-activate") {
    HistoryPanel& history = frame_.history();
    const long row = std::atol(arg.c_str());
    if (row < 0 || row >= history.GetItemCount()) return waiting(false, "history row " + arg);
    switch (phase_++) {
      case 0: history.EnsureVisible(row); return Step::again;  // scrolls: positions next tick
      case 1: {
        wxRect rect;
        if (!history.GetItemRect(row, rect)) return fail("history row " + arg + " has no place on screen"), Step::failed;
        const wxPoint at = history.ClientToScreen(wxPoint(rect.x + rect.width / 2, rect.y + rect.height / 2));
        std::fprintf(stderr, "self-test: history row %ld at (%d, %d) of a %dx%d list\n", row, at.x, at.y,
                     history.GetClientSize().x, history.GetClientSize().y);
        sim_.MouseMove(at);
        return Step::again;
      }
      default:
        // Two double-clicks on one spot closer than the double-click time are a triple click,
        // which GTK reports as such (and wx ignores): wait as long as a user's hand would.
        if (!click_allowed()) return Step::again;
        sim_.MouseDblClick();
        last_click_ = std::chrono::steady_clock::now();
        return Step::next;
    }
  }
  if (command == "load-labels") {
    frame_.CallAfter([this, arg] { frame_.labels().load_labels(arg); });
    return Step::next;
  }
  if (command == "expect-labels") {
    const std::size_t n = static_cast<std::size_t>(std::atol(arg.c_str()));
    const std::size_t have = frame_.session().is_open() ? frame_.session().document().labels().size() : 0;
    return waiting(have == n, std::to_string(n) + " labels (have " + std::to_string(have) + ")");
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
    if (phase_ == 1) {
      // Enter on the dialog's default OK button, as a user would — once the dialog has the
      // keyboard (before that the key would go to the window behind it).
      if (!error_dialog_has_focus()) return waiting(false, "the error dialog to take the keyboard");
      sim_.Char(WXK_RETURN);
      phase_ = 2;
      enter_sent_ = std::chrono::steady_clock::now();
      return Step::again;
    }
    if (!error_dialog_open()) return Step::next;
    if (seconds_since(enter_sent_) > 3) phase_ = 1;  // the key went astray: press it again
    return waiting(false, "the error dialog to close");
  }
  if (command == "expect-warnings") {  // the Warnings tab lists N lines
    const unsigned n = static_cast<unsigned>(std::atol(arg.c_str()));
    const unsigned have = frame_.warnings().GetCount();
    return waiting(have == n, std::to_string(n) + " lines in the Warnings tab (have " + std::to_string(have) + ")");
  }
  if (command == "expect-dialog") return waiting(error_dialog_open(), "an error dialog");
  if (command == "expect-no-dialog") return waiting(!error_dialog_open(), "the error dialog to close");
  if (command == "color-by") {
    auto by = ops::parse_color_by(arg);
    if (!by) return fail("unknown colouring " + arg), Step::failed;
    view.set_color_by(*by);
    return Step::next;
  }
  if (command == "tab") {
    if (arg != "frame" && arg != "search") return fail("tab wants frame or search"), Step::failed;
    frame_.show_tab(arg == "frame" ? MainFrame::Tab::frame : MainFrame::Tab::search);
    return Step::next;
  }
  if (command == "click-button") {
    std::string seen;
    wxAnyButton* button = find_button(&frame_, wxString::FromUTF8(arg), seen);
    if (!button) {
      phase_ = 0;
      return waiting(false, "a shown, enabled button " + arg + (seen.empty() ? " (none of that label)" : seen + ")"));
    }
    switch (phase_++) {
      case 0: sim_.MouseMove(button->ClientToScreen(wxPoint(button->GetClientSize().x / 2, button->GetClientSize().y / 2))); return Step::again;
      default:
        if (!click_allowed()) return Step::again;
        sim_.MouseClick();
        last_click_ = std::chrono::steady_clock::now();
        return Step::next;
    }
  }
  if (command == "select-region") {
    const auto region = parse_region(arg);
    if (!region || !frame_.session().is_open() || !frame_.session().document().has_region(*region))
      return fail("no region " + arg), Step::failed;
    view.set_selected(*region);
    return Step::next;
  }
  if (command == "select-point") {
    // The region of the vertex nearest to a 3D point (the docs script's chair, as the CLI's --points).
    float xyz[3];
    if (std::sscanf(arg.c_str(), "%f,%f,%f", &xyz[0], &xyz[1], &xyz[2]) != 3) return fail("select-point wants X,Y,Z"), Step::failed;
    if (!frame_.session().is_open()) return waiting(false, "a document");
    const model::Document& doc = frame_.session().document();
    const Eigen::Vector3f p(xyz[0], xyz[1], xyz[2]);
    const auto& positions = doc.mesh().positions();
    if (positions.empty() || !doc.is_segmented()) return fail("the document has no regions"), Step::failed;
    std::size_t best = 0;
    for (std::size_t v = 1; v < positions.size(); ++v)
      if ((positions[v] - p).squaredNorm() < (positions[best] - p).squaredNorm()) best = v;
    view.set_selected(doc.region_of_vertex(static_cast<model::VertexIndex>(best)));
    return Step::next;
  }
  if (command == "search-template") {
    std::vector<model::RegionId> regions;
    std::istringstream ids(arg);
    for (std::string id; std::getline(ids, id, ',');) {
      const auto region = parse_region(id);
      if (!region) return fail("cannot read region " + id), Step::failed;
      regions.push_back(*region);
    }
    frame_.search().set_template(std::move(regions));
    return Step::next;
  }
  if (command == "expect-searches") {
    const std::size_t n = static_cast<std::size_t>(std::atol(arg.c_str()));
    const SearchPanel& search = frame_.search();
    return waiting(search.searches_finished() >= n && !search.running(),
                   std::to_string(n) + " finished searches (have " + std::to_string(search.searches_finished()) + ")");
  }
  if (command == "expect-proposals" || command == "expect-accepted") {
    const std::size_t n = static_cast<std::size_t>(std::atol(arg.c_str()));
    const bool accepted = command == "expect-accepted";
    std::size_t have = 0;
    for (const auto& row : frame_.search().rows())
      have += !accepted || row.state == SearchPanel::Row::State::accepted;
    return waiting(accepted ? have == n : have >= n,
                   std::to_string(n) + (accepted ? " accepted proposals" : " proposals") + " (have " + std::to_string(have) + ")");
  }
  if (command == "relink-images") {
    // After this step returns: a refused relink opens a modal error dialog, which the next
    // step (expect-error) closes as a user would.
    frame_.frames().CallAfter([this, images = arg] { frame_.frames().relink_images(images); });
    return Step::next;
  }
  if (command == "projection") {
    if (arg != "projected" && arg != "aligned") return fail("projection wants projected or aligned"), Step::failed;
    frame_.frames().set_aligned(arg == "aligned");
    return Step::next;
  }
  if (command == "expect-masks") {
    const std::size_t n = static_cast<std::size_t>(std::atol(arg.c_str()));
    const std::size_t have = frame_.session().is_open() ? frame_.session().document().masks().size() : 0;
    return waiting(have == n, std::to_string(n) + " frame masks (have " + std::to_string(have) + ")");
  }
  if (command == "brush-stroke") {
    FramePanel& frames = frame_.frames();
    if (!frames.brush()) return fail("the brush is off (click-button Brush first)"), Step::failed;
    const auto& doc = frame_.session().document();
    if (!frames.current()) return fail("no frame is shown"), Step::failed;
    const auto& k = doc.frames()[*frames.current()].intrinsics;
    const auto a = frames.canvas_point({static_cast<int>(k.width / 4), static_cast<int>(k.height / 2)});
    const auto b = frames.canvas_point({static_cast<int>(3 * k.width / 4), static_cast<int>(k.height / 2)});
    if (!a || !b) {
      phase_ = 0;
      return waiting(false, "the frame image to show");
    }
    const wxPoint from = frames.canvas().ClientToScreen(*a), to = frames.canvas().ClientToScreen(*b);
    switch (phase_++) {
      case 0: sim_.MouseMove(from); return Step::again;
      case 1: sim_.MouseDown(); return Step::again;
      case 2: sim_.MouseMove(wxPoint((2 * from.x + to.x) / 3, (2 * from.y + to.y) / 3)); return Step::again;
      case 3: sim_.MouseMove(wxPoint((from.x + 2 * to.x) / 3, (from.y + 2 * to.y) / 3)); return Step::again;
      case 4: sim_.MouseMove(to); return Step::again;
      default: sim_.MouseUp(); return Step::next;
    }
  }
  if (command == "screenshot") {
    if (!view_ready()) return waiting(false, "the 3D view to show the document");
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
  if (command == "wait-file") {
    // Another program (scripts/docs-images.sh taking a screenshot) says it is done.
    if (std::filesystem::exists(arg)) return Step::next;
    return waiting(false, "the file " + arg);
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
