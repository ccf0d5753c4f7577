#pragma once
// The label set beside the 3D view: colour swatches, search as you type, and the label
// commands (create, rename, recolour, delete — ops::ChangeBuilder's label methods, one change
// each), and loading a ScanNet label table. Keys 1 … 9 assign the labels pinned to them
// (app/label_keys.hpp, APP-31): the Key column shows them, Key… pins the selected label.

#include <wx/listctrl.h>
#include <wx/panel.h>
#include <wx/srchctrl.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "app/document_session.hpp"
#include "app/label_keys.hpp"

namespace sm::app {

class LabelPanel : public wxPanel {
 public:
  // `assign` labels the selected region; `failed` reports an error of a label command; `said`
  // shows what a command did in the status bar.
  // `keys_changed` hears every change of the pins (the label bar shows them).
  LabelPanel(wxWindow* parent, DocumentSession& session, std::function<void(model::LabelId)> assign,
             std::function<void(const std::string&, const Error&)> failed, std::function<void(const std::string&)> said,
             std::function<void()> keys_changed);

  void document_changed();
  // A document was opened: a small label set takes the free keys (APP-31).
  void document_opened();
  // The labels as listed (ranked by the search, APP-32), in order.
  const std::vector<model::LabelId>& shown() const { return shown_; }
  // The label key `n` (1 … 9) assigns, if its pinned label is in the document.
  std::optional<model::LabelId> key(int n) const { return session_.is_open() ? keys_.label(session_.document(), n) : std::nullopt; }
  const LabelKeys& keys() const { return keys_; }
  // Pins `name` to key `slot` (1 … 9), and remembers it in the user's settings.
  void pin(int slot, const std::string& name);
  void pin_dialog();  // asks which key the selected label gets
  // The search box's text (tests; the user types it), and the keyboard focus in it.
  void set_search(const std::string& text);
  void focus_search();

  void create_label();                         // asks for the name
  void create_label(const std::string& name);  // one change; the label takes a free key (APP-31)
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
  bool run(const std::string& title, const std::function<Status(ops::ChangeBuilder&)>& edit);
  void keys_edited();  // saves the pins and tells the listeners

  DocumentSession& session_;
  std::function<void(model::LabelId)> assign_;
  std::function<void(const std::string&, const Error&)> failed_;
  std::function<void(const std::string&)> loaded_;
  std::function<void()> keys_changed_;
  LabelKeys keys_;
  wxSearchCtrl* search_ = nullptr;
  wxListCtrl* list_ = nullptr;
  std::vector<model::LabelId> shown_;
};

}  // namespace sm::app
