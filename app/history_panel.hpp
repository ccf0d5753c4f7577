#pragma once
// Every change of the document, oldest first, with its title, author and time. Undo and redo
// append changes too (nothing is ever lost), so they show here as ordinary rows. A double-click
// (or Enter) on a row goes back — or forward — to the document as it was right after that change,
// by undo or redo steps (ops::History::go_to, HIST-8); the row of the current document is marked
// ▶, rows that undo or redo no longer reach are grey.

#include <wx/listctrl.h>

#include <functional>
#include <optional>
#include <vector>

#include "app/document_session.hpp"

namespace sm::app {

class HistoryPanel : public wxListCtrl {
 public:
  // `jump` hears the row (change index) the annotator activated.
  HistoryPanel(wxWindow* parent, const DocumentSession& session, std::function<void(std::size_t)> jump);
  void document_changed();
  // The point (ops::History::change_points) a row leads to, if any.
  std::optional<std::size_t> point_of(std::size_t row) const {
    return row < points_.size() ? points_[row] : std::nullopt;
  }

 private:
  wxString OnGetItemText(long item, long column) const override;
  wxItemAttr* OnGetItemAttr(long item) const override;

  const DocumentSession& session_;
  std::vector<std::optional<std::size_t>> points_;  // per change, refreshed after every change
  std::size_t current_point_ = 0;
  mutable wxItemAttr unreachable_;
};

}  // namespace sm::app
