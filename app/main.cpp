// scenemark-app: the desktop annotation tool (wxWidgets 3.2, OpenGL 3.3 core).
#include <wx/app.h>
#include <wx/cmdline.h>
#include <wx/config.h>
#include <wx/memconf.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <memory>
#include <cstdio>
#include <fstream>

#include "app/app_options.hpp"
#include "app/bench_mode.hpp"
#include "app/controls_help.hpp"
#include "app/document_preload.hpp"
#include "app/error_dialog.hpp"
#include "app/main_frame.hpp"
#include "app/self_test.hpp"

namespace sm::app {

namespace {
// Started by main() before wxWidgets is: the document opens while the window and GL start.
std::unique_ptr<DocumentPreload> preload;

bool is_document_file(const std::string& path) {
  std::error_code ec;
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".smk" && std::filesystem::is_regular_file(path, ec);
}
}  // namespace

class App : public wxApp {
 public:
  bool OnInit() override {
    // A wx assertion is a bug report, not a modal dialog that would hang an unattended run.
    wxSetAssertHandler([](const wxString& file, int line, const wxString& func, const wxString& cond, const wxString& msg) {
      std::fprintf(stderr, "scenemark-app: wx assertion %s failed in %s (%s:%d): %s\n", cond.utf8_str().data(),
                   func.utf8_str().data(), file.utf8_str().data(), line, msg.utf8_str().data());
    });
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i) args.push_back(argv[i].utf8_string());
    auto parsed = parse_app_options(args);
    if (!parsed) {
      std::fprintf(stderr, "scenemark-app: %s\n%s", parsed.error().what().c_str(), AppOptions::kUsage);
      exit_code_ = 2;
      return false;
    }
    options_ = *parsed;
    SetAppName("scenemark");
    // Tests and benches must not read or grow the user's recent-files list.
    // (An in-memory config: nothing is ever written anywhere.)
    const bool unattended = !options_.self_test.empty() || !options_.bench_out.empty();
    if (unattended) delete wxConfigBase::Set(new wxMemoryConfig());
    frame_ = new MainFrame(wxSize(options_.width, options_.height));
    frame_->echo_status(unattended);
    frame_->Show();
    if (!options_.self_test.empty()) {
      std::ifstream script(options_.self_test);
      if (!script) {
        std::fprintf(stderr, "scenemark-app: cannot read the script %s\n", options_.self_test.c_str());
        exit_code_ = 2;
        return false;
      }
      std::vector<std::string> lines;
      for (std::string line; std::getline(script, line);) lines.push_back(line);
      self_test_ = std::make_unique<SelfTest>(*frame_, std::move(lines));
    }
    // Open once the window is on screen, so that an error dialog has a parent to sit on.
    CallAfter([this] {
      double open_seconds = 0;
      if (!options_.document.empty()) {
        const auto start = std::chrono::steady_clock::now();
        bool opened = false;
        if (preload) {
          auto loaded = preload->take();  // waits for the worker, if it is still at it
          wait_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          opened = frame_->open_preloaded(std::move(loaded));
        } else {
          opened = frame_->open_path(options_.document);
        }
        preload.reset();
        open_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!opened && !options_.bench_out.empty()) {
          exit_code_ = 3;
          frame_->Close(true);
          return;
        }
      }
      if (!options_.bench_out.empty()) {
        const std::string out = options_.bench_out;
        const long long launch = options_.bench_launch_ns;
        // Let the window map and the first paint happen before measuring.
        CallAfter([this, out, launch, open_seconds] { run_bench(*frame_, out, launch, open_seconds, wait_seconds_); });
      }
    });
    return true;
  }

  // wxEntry returns what OnRun does: the main loop's code, unless a step or the bench failed.
  int OnRun() override {
    const int code = wxApp::OnRun();
    if (code != 0) return code;
    return exit_code_ != 0 ? exit_code_ : (self_test_ ? self_test_->exit_code() : 0);
  }

 private:
  AppOptions options_;
  MainFrame* frame_ = nullptr;
  std::unique_ptr<SelfTest> self_test_;
  int exit_code_ = 0;
  double wait_seconds_ = 0;  // of the open, spent waiting for the preloading worker
};

}  // namespace sm::app

wxIMPLEMENT_APP_NO_MAIN(sm::app::App);

int main(int argc, char** argv) {
  // The exit code says how it went: 0 fine, 1 a self-test step failed, 2 bad arguments,
  // 3 (bench) the document did not open. Arguments are checked before any window exists.
  std::vector<std::string> args(argv + 1, argv + argc);
  auto parsed = sm::app::parse_app_options(args);
  if (!parsed) {
    std::fprintf(stderr, "scenemark-app: %s\n%s", parsed.error().what().c_str(), sm::app::AppOptions::kUsage);
    return 2;
  }
  if (parsed->help) {  // APP-39: asked for, so not an error
    std::printf("%s\nOpens DOC.smk, or imports a mesh or a ScanNet scan folder into a new document beside it.\n\n%s\n",
                sm::app::AppOptions::kUsage, sm::app::controls_help());
    return 0;
  }
  if (sm::app::is_document_file(parsed->document))
    sm::app::preload = std::make_unique<sm::app::DocumentPreload>(parsed->document);
  const int code = wxEntry(argc, argv);
  sm::app::preload.reset();  // (when the app never came to open it) before static destruction
  return code;
}
