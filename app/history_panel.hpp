#pragma once
// Every change of the document, oldest first, with its title, author and time. Undo and redo
// append changes too (nothing is ever lost), so they show here as ordinary rows.

#include <wx/listctrl.h>

#include "app/document_session.hpp"

namespace sm::app {

class HistoryPanel : public wxListCtrl {
 public:
  HistoryPanel(wxWindow* parent, const DocumentSession& session);
  void document_changed();

 private:
  wxString OnGetItemText(long item, long column) const override;
  const DocumentSession& session_;
};

}  // namespace sm::app
