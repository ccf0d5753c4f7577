#pragma once
// The label set beside the 3D view: colour swatches, search as you type, and the label
// commands (create, rename, recolour, delete — ops::ChangeBuilder's label methods, one change
// each), and loading a ScanNet label table. Keys 1 … 9 in the 3D view assign the n-th label shown here.

#include <wx/listctrl.h>
#include <wx/panel.h>
#include <wx/srchctrl.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "app/document_session.hpp"

namespace sm::app {

class LabelPanel : public wxPanel {
 public:
  // `assign` labels the selected region; `failed` reports an error of a label command; `said`
  // shows what a command did in the status bar.
  LabelPanel(wxWindow* parent, DocumentSession& session, std::function<void(model::LabelId)> assign,
             std::function<void(const std::string&, const Error&)> failed, std::function<void(const std::string&)> said);

  void document_changed();
  // The labels as listed (after the search filter), in order.
  const std::vector<model::LabelId>& shown() const { return shown_; }
  std::optional<model::LabelId> nth(int n) const;  // 1-based

  void create_label();
  void rename_label();
  void recolor_label();
  void delete_label();
  // A ScanNet label TSV or a plain list (format/label_table.hpp) loaded into the label set as one
  // change (ops::import_labels, like `scenemark labels load`); the dialog form asks for the file.
  void load_labels();
  void load_labels(const std::filesystem::path& table);

 private:
  std::optional<model::LabelId> current() const;
  void refill();
  void run(const std::string& title, const std::function<Status(ops::ChangeBuilder&)>& edit);

  DocumentSession& session_;
  std::function<void(model::LabelId)> assign_;
  std::function<void(const std::string&, const Error&)> failed_;
  std::function<void(const std::string&)> loaded_;
  wxSearchCtrl* search_ = nullptr;
  wxListCtrl* list_ = nullptr;
  std::vector<model::LabelId> shown_;
};

}  // namespace sm::app
