#include "app/history_panel.hpp"

#include <wx/datetime.h>

namespace sm::app {

HistoryPanel::HistoryPanel(wxWindow* parent, const DocumentSession& session)
    : wxListCtrl(parent, wxID_ANY, wxDefaultPosition, wxDefaultSize, wxLC_REPORT | wxLC_VIRTUAL | wxLC_SINGLE_SEL),
      session_(session) {
  AppendColumn("#", wxLIST_FORMAT_RIGHT, 36);
  AppendColumn("Change", wxLIST_FORMAT_LEFT, 170);
  AppendColumn("Author", wxLIST_FORMAT_LEFT, 70);
  AppendColumn("Time", wxLIST_FORMAT_LEFT, 120);
}

void HistoryPanel::document_changed() {
  // Virtual: rows are read on demand, so a history of thousands of changes costs nothing here.
  const long n = session_.is_open() ? static_cast<long>(session_.history().changes().size()) : 0;
  SetItemCount(n);
  Refresh();
  if (n > 0) EnsureVisible(n - 1);
}

wxString HistoryPanel::OnGetItemText(long item, long column) const {
  if (!session_.is_open()) return {};
  const auto& changes = session_.history().changes();
  if (item < 0 || static_cast<std::size_t>(item) >= changes.size()) return {};
  const ops::Change& c = changes[static_cast<std::size_t>(item)];
  switch (column) {
    case 0: return wxString::Format("%ld", item + 1);
    case 1: return wxString::FromUTF8(c.title);
    case 2: return wxString::FromUTF8(c.author);
    case 3: return wxDateTime(static_cast<wxLongLong>(c.time_ms)).Format("%Y-%m-%d %H:%M:%S");
    default: return {};
  }
}

}  // namespace sm::app
